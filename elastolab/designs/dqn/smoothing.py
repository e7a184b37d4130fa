"""From the agent's corrections to TCP profiles: the raw step profile and its degree-19 smoothing.

The agent's profile p(t) = y_ref(t) + a_k (eq. 16) jumps at every control
step.  The paper fits "a polynomial of degree 19" to it.  An unconstrained
fit does not start or stop at rest, so the fit here is constrained:

    P(s) = p_0 + (p_T - p_0) beta(s) + s^(q+1) (1 - s)^(q+1) r(s),    s = t / T,

with beta the degree-(2q + 1) rest-to-rest shape and r any polynomial of
degree 19 - 2 (q + 1).  Every such P starts and ends at rest with its
derivatives 1..q zero (``pinned`` = q, 2 by default: position, velocity and
acceleration), whatever r is.  r minimises

    int_0^T (P - p)^2 dt  +  jerk_weight * int_0^T (P''')^2 dt,

the exact L2 error (Gauss-Legendre quadrature on every piece, exact for these
polynomials) plus an optional penalty on the TCP jerk (``jerk_weight`` in
s^6; ``(1 / jerk_weight)^(1/6)`` is the angular frequency above which the
penalty outweighs the fit).  It is a linear least-squares problem, solved
once for a whole batch of profiles.

Why not pin derivatives 3 and 4 as the paper's references are pinned?  The
course measured it (``tests/test_dqn_physics.py``): even
the exact FBC damping correction, fitted with pins up to order 4, leaves
0.33 m/s^2 at T = 0.4 s and 2.6 m/s^2 at 0.6 s (solid: 0.13), because the
ideal correction (m/c) y_ref'' has a jerk at both ends that such a fit must
remove.  The jerk penalty keeps derivatives 0..2 pinned and damps the
high-frequency content instead.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.polynomial import legendre, polynomial

from ... import _validation as check
from ...model.simulator import ExactSolution
from ...model.trajectory import Trajectory, rest_to_rest_shape
from ...model.scenario import PAPER

__all__ = ["raw_profile", "deployed", "raw_residual", "smooth", "smooth_corrections",
           "CorrectionFit", "DEGREE"]

DEGREE = 19
"""The paper's degree of the smoothing polynomial."""


def raw_profile(reference: Trajectory, corrections, control_step: float) -> Trajectory:
    """The step profile p(t) = y_ref(t) + a_k on [t_k, t_k + h), one piece per control step.

    After T the deployed TCP steps to the goal; the returned trajectory covers
    [0, T] only (use :func:`raw_residual` for its residual swing).

    Examples
    --------
    >>> from elastolab import rest_to_rest
    >>> p = raw_profile(rest_to_rest(0.55, 0.4), np.full(40, 0.01), 0.01)
    >>> len(p.piece_lengths), round(float(p(0.0)), 6)
    (40, 0.01)
    """
    corrections = np.asarray(corrections, dtype=float)
    breakpoints = _step_breakpoints(reference, corrections.shape, control_step)
    fine = reference.refined(breakpoints)
    coefficients = fine.coefficients.copy()
    coefficients[:, 0] += corrections
    return Trajectory(fine.breakpoints, coefficients, name="dqn raw")


def _step_breakpoints(reference: Trajectory, shape, control_step: float) -> np.ndarray:
    h = check.positive("control_step", control_step, "s")
    steps = shape[-1] if len(shape) else 0
    breakpoints = reference.start_time + h * np.arange(steps + 1)
    if len(shape) not in (1, 2) or not np.isclose(breakpoints[-1], reference.duration):
        raise ValueError(
            f"corrections must hold one value per control step "
            f"({(reference.duration - reference.start_time) / h:g}); got shape {tuple(shape)}"
        )
    breakpoints[-1] = reference.duration
    return breakpoints


def raw_residual(profiles, reference: Trajectory, plant, window: float = PAPER.window) -> np.ndarray:
    """max |y''| over [T, T + window] of raw profiles as deployed (see :func:`deployed`), m/s^2."""
    profiles = [profiles] if isinstance(profiles, Trajectory) else list(profiles)
    window = check.positive("window", window, "s")
    solution = ExactSolution([deployed(p, reference, hold=window) for p in profiles], plant)
    start = np.full(len(profiles), reference.duration)
    return solution.peak_acceleration(start, start + window)


def deployed(profile: Trajectory, reference: Trajectory, hold: float = PAPER.window) -> Trajectory:
    """The raw ``profile`` as the TCP runs it, with a piece of ``hold`` s on either side.

    Before t = 0 the TCP rests at the reference's start (the raw profile
    jumps from there to y_ref(0) + a_0), and at T it steps to the
    reference's goal and holds it.  The leading piece makes the exact
    simulator start the object at rest at the start, as the environment does.
    """
    hold = check.positive("hold", hold, "s")
    coefficients = np.zeros((profile.coefficients.shape[0] + 2, profile.degree + 1))
    coefficients[0, 0], coefficients[-1, 0] = reference.start, reference.goal
    coefficients[1:-1] = profile.coefficients
    b = profile.breakpoints
    breakpoints = np.concatenate([[b[0] - hold], b, [b[-1] + hold]])
    return Trajectory(breakpoints, coefficients, profile.name)


def smooth(profile: Trajectory, start: float, goal: float, degree: int = DEGREE,
           pinned: int = 2, jerk_weight: float = 0.0) -> Trajectory:
    """The degree-``degree`` polynomial closest to ``profile`` that starts and ends at rest.

    Parameters
    ----------
    profile : Trajectory
        The raw profile p(t) on [0, T] (any piecewise polynomial).
    start, goal : float
        TCP position in m at t = 0 and at T (the reference's start and goal).
    degree : int, optional
        Polynomial degree, >= 2 ``pinned`` + 1 (the paper: 19).
    pinned : int, optional
        Derivatives 1..``pinned`` are zero at both ends (default 2).
    jerk_weight : float, optional
        Weight in s^6 of int (P''')^2 dt added to the L2 error (default 0).

    Returns
    -------
    Trajectory
        The polynomial on [0, T] (stored as 8 Taylor pieces of the same
        polynomial) with P = start, goal at 0, T and the pinned derivatives 0.

    Examples
    --------
    >>> from elastolab import rest_to_rest
    >>> ref = rest_to_rest(0.55, 0.4)
    >>> p = smooth(raw_profile(ref, np.zeros(40), 0.01), 0.0, 0.55)
    >>> t = np.linspace(0.0, 0.4, 9)
    >>> float(np.abs(p(t) - ref(t)).max()) < 1e-12   # the reference is already such a polynomial
    True
    """
    fit = _Fit(profile.start_time, profile.duration, profile.breakpoints, profile.degree,
               degree, pinned, jerk_weight, start, goal)
    samples = profile(np.minimum(fit.t, np.nextafter(profile.duration, -np.inf)))
    return fit.trajectories(fit.coefficients(samples[:, None]))[0]


def smooth_corrections(reference: Trajectory, corrections, control_step: float,
                       degree: int = DEGREE, pinned: int = 2,
                       jerk_weight: float = 0.0) -> list[Trajectory]:
    """``smooth(raw_profile(reference, a, control_step), ...)`` for every row a of ``corrections``.

    One least-squares solve for the whole batch (``corrections`` (N, K) or (K,), in m).

    Examples
    --------
    >>> from elastolab import rest_to_rest
    >>> ref = rest_to_rest(0.55, 0.4)
    >>> a = np.random.default_rng(0).choice([-0.003, 0.003], (2, 40))
    >>> one = smooth(raw_profile(ref, a[1], 0.01), 0.0, 0.55)
    >>> both = smooth_corrections(ref, a, 0.01)
    >>> t = np.linspace(0.0, 0.4, 5)
    >>> bool(np.allclose(both[1](t), one(t), atol=1e-12))
    True
    """
    fit = CorrectionFit(reference, control_step, degree, pinned, jerk_weight)
    return fit.trajectories(fit.correction_coefficients(corrections))


class _Fit:
    """The constrained least-squares fit for profiles sampled on one quadrature grid.

    The fit is P = rest + sum_j r_j basis_j (see the module docstring), with
    every series a shifted Legendre series in x = 2 s - 1 held as its
    coefficient array (power-basis coefficients of a degree-19 fit reach 1e9
    and lose the end conditions to round-off).  The basis is orthonormal on
    [0, T] (:func:`_basis`), so the normal equations are exact and well
    conditioned without a QR of the tall sample matrix:

        (T I + jerk_weight (2/T)^6 T K) r = int basis (p - rest) dt - jerk term of rest,

    with K the basis' Gram matrix of third derivatives in x.  The integral of
    the profile p is Gauss-Legendre quadrature on every piece, exact for
    polynomial pieces; the others are closed forms.  :meth:`coefficients`
    gives r for sampled profiles, :meth:`trajectories` turns r into trajectories.
    """

    def __init__(self, t0, t1, breakpoints, profile_degree, degree, pinned, jerk_weight, start,
                 goal):
        self.pinned = check.integer_at_least("pinned", pinned, 0)
        self.degree = check.integer_at_least("degree", degree, 2 * self.pinned + 1)
        jerk_weight = check.non_negative("jerk_weight", jerk_weight, "s^6")
        start, goal = check.finite("start", start, "m"), check.finite("goal", goal, "m")
        self.t0, self.duration = t0, t1 - t0
        beta, self.basis, jerk_gram = _basis(self.degree, self.pinned)
        self.rest = start * np.eye(1, self.degree + 1)[0] + (goal - start) * beta
        nodes, weights = _gauss((self.degree + profile_degree) // 2 + 1)
        b = np.asarray(breakpoints, dtype=float)
        self.t = (b[:-1, None] + 0.5 * (nodes[None, :] + 1.0) * np.diff(b)[:, None]).ravel()
        xi = 2.0 * (self.t - t0) / self.duration - 1.0
        dt = (0.5 * weights[None, :] * np.diff(b)[:, None]).ravel()  # int f dt = sum f(t) dt
        jerk = jerk_weight * (2.0 / self.duration) ** 6 * self.duration  # int (P''')^2 dt per x unit
        normal = self.duration * np.eye(len(self.basis)) + jerk * jerk_gram[1:, 1:]
        inverse = np.linalg.inv(normal)  # 14 x 14: condition 1 unpenalised, <= ~1e6 with a jerk penalty
        self.solve = inverse @ (legendre.legvander(xi, self.degree) * dt[:, None] @ self.basis.T).T
        rest_projection = self.duration * (self.basis * _legendre_norms(self.degree)) @ self.rest
        self.offset = -inverse @ (rest_projection + jerk * (goal - start) * jerk_gram[1:, 0])

    def coefficients(self, samples: np.ndarray) -> np.ndarray:
        """r (N, basis) of the fits of sampled profiles ``samples`` (len(t), N)."""
        return (self.solve @ samples).T + self.offset

    def trajectories(self, coefficients: np.ndarray) -> list[Trajectory]:
        """The fits with coefficients r (N, basis) as N trajectories."""
        series = self.rest + np.asarray(coefficients) @ self.basis
        return [_as_trajectory(row, self.t0, self.duration) for row in series]


@functools.lru_cache(maxsize=None)
def _gauss(nodes: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on [-1, 1] (cached: the fit of every motion time uses
    the same few)."""
    arrays = legendre.leggauss(nodes)
    for array in arrays:
        array.setflags(write=False)
    return arrays


def _legendre_norms(degree: int) -> np.ndarray:
    """int_0^1 L_k(2 s - 1)^2 ds = 1 / (2 k + 1), k = 0 .. degree."""
    return 1.0 / (2.0 * np.arange(degree + 1) + 1.0)


@functools.lru_cache(maxsize=None)
def _basis(degree: int, pinned: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The Legendre coefficients (length ``degree`` + 1) of the fit's series, for one (degree,
    pinned): the rest-to-rest shape beta; by rows, a basis of the free part orthonormal on
    s in [0, 1]; and the Gram matrix int_0^1 f''' g''' ds of [beta, basis...] (derivatives in x).

    The free part is (s (1 - s))^(pinned + 1) r(s) with r of degree
    ``degree`` - 2 (``pinned`` + 1), spanned by that window times L_j and
    orthonormalised here once (Cholesky of the exact Gram matrix).
    """
    s = legendre.Legendre([0.5, 0.5])  # s = (x + 1) / 2 on the Legendre interval x in [-1, 1]
    window = (s * (1 - s)) ** (pinned + 1)
    beta = polynomial.Polynomial(rest_to_rest_shape(2 * pinned + 1))(s)
    free = degree - 2 * (pinned + 1)
    rows = [beta] + [window * legendre.Legendre.basis(j) for j in range(free + 1)]
    series = np.zeros((len(rows), degree + 1))
    for row, polynomial_ in zip(series, rows):
        row[:polynomial_.coef.size] = polynomial_.coef
    gram = (series[1:] * _legendre_norms(degree)) @ series[1:].T
    basis = np.linalg.solve(np.linalg.cholesky(gram), series[1:])  # basis N basis^T = I
    series = np.vstack([series[0], basis])
    third = legendre.legder(series.T, 3).T
    jerk_gram = (third * _legendre_norms(degree - 3)) @ third.T
    for array in (series, jerk_gram):
        array.setflags(write=False)
    return series[0], series[1:], jerk_gram


class CorrectionFit(_Fit):
    """The smoothing of step profiles p = y_ref + a_k on one reference, as a linear map.

    ``correction_coefficients(a)`` is affine in the corrections a (N, K):
    what :class:`~elastolab.designs.dqn.validation.ResidualMap` exploits.

    Examples
    --------
    >>> from elastolab import rest_to_rest
    >>> fit = CorrectionFit(rest_to_rest(0.55, 0.4), 0.01)
    >>> fit.correction_coefficients(np.zeros((3, 40))).shape    # 14 free coefficients
    (3, 14)
    """

    def __init__(self, reference: Trajectory, control_step: float, degree: int = DEGREE,
                 pinned: int = 2, jerk_weight: float = 0.0):
        steps = round((reference.duration - reference.start_time) / control_step)
        self.breakpoints = _step_breakpoints(reference, (steps,), control_step)
        super().__init__(reference.start_time, reference.duration, self.breakpoints,
                         reference.degree, degree, pinned, jerk_weight, reference.start,
                         reference.goal)
        self.steps = steps
        # r = solve @ (y_ref + a_k at the samples) + offset is affine in the K step values:
        step_of_sample = np.searchsorted(self.breakpoints, self.t, side="right") - 1
        self.step_offset = self.offset + self.solve @ reference(self.t)  # the fit of a = 0
        self.step_solve = np.stack([np.bincount(step_of_sample, row, steps) for row in self.solve])

    def correction_coefficients(self, corrections) -> np.ndarray:
        """r (N, basis) of the smoothed profiles of corrections (N, K) or (K,), in m."""
        corrections = np.atleast_2d(np.asarray(corrections, dtype=float))
        _step_breakpoints_match(corrections, self.steps)
        return corrections @ self.step_solve.T + self.step_offset

    def basis_trajectories(self) -> list[Trajectory]:
        """[rest, basis_0, basis_1, ...] as trajectories: every fit is rest + sum_j r_j basis_j."""
        return [_as_trajectory(f, self.t0, self.duration) for f in [self.rest, *self.basis]]


def _step_breakpoints_match(corrections: np.ndarray, steps: int) -> None:
    if corrections.ndim != 2 or corrections.shape[1] != steps:
        raise ValueError(f"corrections must hold one value per control step ({steps}); "
                         f"got shape {corrections.shape}")


def _as_trajectory(series: np.ndarray, t0: float, duration: float, pieces: int = 8) -> Trajectory:
    """The Legendre series ``series`` (in x = 2 (t - t0) / duration - 1) as ``pieces``
    Taylor-expanded pieces.

    Short pieces keep the local power-basis coefficients of order one, so the
    pinned end values survive round-off (to ~1e-15 m).
    """
    breakpoints = t0 + duration * np.linspace(0.0, 1.0, pieces + 1)
    return Trajectory(breakpoints, np.einsum("i,ipj->pj", series, _taylor(series.size - 1, pieces)),
                      name="dqn")


@functools.lru_cache(maxsize=None)
def _taylor(degree: int, pieces: int) -> np.ndarray:
    """(degree + 1, pieces, degree + 1): row i holds the Taylor coefficients
    L_i^(j)(left) step^j / j! of the Legendre polynomial L_i at the left end of every piece."""
    left = np.linspace(-1.0, 1.0, pieces + 1)[:-1]
    step = 2.0 / pieces
    series = np.eye(degree + 1)  # column i: L_i
    columns = []
    for j in range(degree + 1):
        columns.append(legendre.legval(left, series) * step**j / math.factorial(j))
        series = legendre.legder(series)
    table = np.stack(columns, axis=-1)
    table.setflags(write=False)
    return table
