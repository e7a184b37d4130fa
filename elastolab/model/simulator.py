"""Exact solution of the base-excited mass (paper eq. 7) for piecewise-polynomial TCP motion.

The model is written in the controllable canonical form of eqs. (8)-(9): with
the flat output y_f,

    y_f'' + (d/m) y_f' + (c/m) y_f = u,        y = (c/m) y_f + (d/m) y_f'.

The state x = (y_f, y_f') is continuous even where u jumps (the Double DQN's
raw step profile), so each polynomial piece of u is solved in closed form:

* a polynomial particular solution P (same degree as u, found by
  back-substitution, since c > 0), plus
* the free response exp(A tau) z_0 = C(tau) z_0 + S(tau) (A - sigma I) z_0 of
  the 2x2 system, with C = exp(sigma tau) cos(omega tau) and
  S = exp(sigma tau) sin(omega tau) / omega when under-damped (cosh/sinh
  otherwise), sigma = -d / (2 m).

So on every piece each output -- u, u'', y, y', y'' -- is a polynomial in the
piece's local time s plus a C(tau) and an S(tau) term; these weights are
computed once per piece, and evaluating is one matrix product per piece of
the weights with the features s^0..s^n, C, S, written straight into the
preallocated output.  On an evenly spaced time grid C and S come from
exp(lambda (Theta_q + phi_r)) = exp(lambda Theta_q) exp(lambda phi_r) over
blocks of samples (lambda = sigma + i omega), so no sample needs a cosine and
a sine of its own.

Nothing is integrated numerically: the result is exact up to round-off, at any
time, and vectorised over many (load, trajectory) pairs at once.

When the load is slow or heavily damped compared with a piece's length, the
polynomial particular solution grows far larger than the response itself and
the sum P + exp(A tau) z_0 cancels digits.  Such pieces are detected and
solved instead with the matrix exponential of the state augmented by the
polynomial's derivatives (Van Loan's construction): slower, equally exact,
and well conditioned.

Valid inputs
------------
* every time involved (breakpoints, sample times, the ends of an interval)
  satisfies omega_n |t| <= :data:`PHASE_LIMIT` = 1e-6 / eps (4.5e9 rad): a
  float64 time carries a relative error of eps, i.e. a phase error of
  eps omega_n |t|, which must stay below 1e-6 rad;
* every piece of u is evaluated to 1e-6 of its size: 2 n eps sum_k |c_k| <=
  1e-6 max |u at the piece ends| (Horner's bound; this refuses, e.g., a
  flatness design of a move far shorter than the load's period, whose
  coefficients cancel to many digits);
* at most :data:`~elastolab._validation.SAMPLE_BUDGET` samples per request.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from .. import _validation as check
from .load import ElasticLoad
from .polynomials import derivative_coefficients, horner
from .trajectory import Trajectory

__all__ = ["Response", "ExactSolution", "simulate", "PHASE_LIMIT", "CONDITION_LIMIT"]

_EPS = float(np.finfo(float).eps)
PHASE_LIMIT = 1e-6 / _EPS
"""Largest omega_n |t| (rad) for which float64 times resolve the oscillation to 1e-6 rad."""
CONDITION_LIMIT = 1e-6
"""Largest relative round-off (Horner's bound) allowed in evaluating a piece of u."""

_MAX_GROWTH = 1e4  # |P| / |u / a0| beyond which a piece uses the augmented exponential
_BLOCK = 128  # samples per block on an even grid
_UNIFORM_ULPS = 8.0  # an even grid is one whose samples are t_0 + k dt to within 8 ulp
_OUTPUTS = 5  # u, u'', y, y', y''


@dataclass(frozen=True)
class Response:
    """Sampled motion of TCP and object; arrays of shape (N,) or (batch, N).

    Attributes
    ----------
    t : time in s
    tcp_position : u in m
    tcp_acceleration : u'' in m/s^2 (what sensor I, on the TCP, measures)
    position, velocity : y in m and y' in m/s of the object
    acceleration : y'' in m/s^2, the object's absolute acceleration (sensor II)
    """

    t: np.ndarray
    tcp_position: np.ndarray
    tcp_acceleration: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray

    @property
    def deflection(self) -> np.ndarray:
        """Spring deflection y - u in m."""
        return self.position - self.tcp_position


def _as_list(name, x, kind, what):
    if isinstance(x, kind):
        return [x], True
    try:
        items = list(x)
    except TypeError:
        items = []
    if not items or not all(isinstance(item, kind) for item in items):
        raise ValueError(f"{name} must be {what} or a non-empty sequence of them; "
                         f"got {check._short_repr(x)}")
    return items, False


def _particular(u_coefficients, h, a0, a1):
    """Polynomial P(s) with h^-2 P'' + a1 h^-1 P' + a0 P = U(s); arrays (..., n+1)."""
    n = u_coefficients.shape[-1] - 1
    p = np.zeros_like(u_coefficients)
    for j in range(n, -1, -1):
        rhs = u_coefficients[..., j].copy()
        if j + 1 <= n:
            rhs -= a1 * (j + 1) * p[..., j + 1] / h
        if j + 2 <= n:
            rhs -= (j + 2) * (j + 1) * p[..., j + 2] / h**2
        p[..., j] = rhs / a0
    return p


def _augmented_response(x0, u_coefficients, h, tau, a0, a1):
    """(y_f, y_f') at ``tau`` from state ``x0`` (..., 2) under u(s) = sum U_k s^k, s = tau / h.

    exp(M tau) of the state augmented with v_k(s) = sum_i C(i, k) U_i s^(i-k),
    whose derivatives close the chain v_k' = (k + 1) v_(k+1) / h and v_0 = u.
    """
    n = u_coefficients.shape[-1] - 1
    size = n + 3
    m = np.zeros(tau.shape + (size, size))
    m[..., 0, 1] = 1.0
    m[..., 1, 0], m[..., 1, 1], m[..., 1, 2] = -a0, -a1, 1.0
    for k in range(n):
        m[..., 2 + k, 3 + k] = (k + 1) / h
    state = np.concatenate([x0, u_coefficients], axis=-1)
    out = np.einsum("...ij,...j->...i", expm(m * tau[..., None, None]), state)
    return out[..., 0], out[..., 1]


def _uniform_step(t: np.ndarray):
    """dt if the sorted samples ``t`` are t_0 + k dt to within a few ulp, else None."""
    if t.size < 2 * _BLOCK:
        return None
    dt = (t[-1] - t[0]) / (t.size - 1)
    if dt <= 0.0:
        return None
    model = t[0] + dt * np.arange(t.size)
    tolerance = _UNIFORM_ULPS * _EPS * max(abs(t[0]), abs(t[-1]))
    return dt if np.max(np.abs(t - model)) <= tolerance else None


class ExactSolution:
    """The closed-form response of one or many loads to one or many TCP trajectories.

    Parameters
    ----------
    u : Trajectory or sequence of Trajectory
        TCP position u(t).
    plant : ElasticLoad or sequence of ElasticLoad
        The load that is really there.  A single trajectory or load is
        broadcast against a sequence of the other.

    Notes
    -----
    The object starts at rest in equilibrium with u(b_0) (the paper's
    vanishing initial values when u(b_0) = 0).  Call the instance with times
    to evaluate (see :meth:`__call__`); :meth:`peak_acceleration` gives the
    exact largest |y''| over an interval where the TCP holds still and
    :meth:`acceleration_floor` the round-off floor of y''.  The module
    docstring states the valid inputs; others raise ``ValueError``.

    Examples
    --------
    >>> from elastolab.model.trajectory import rest_to_rest
    >>> solution = ExactSolution(rest_to_rest(0.55, 0.4), ElasticLoad())
    >>> response = solution([0.0, 0.4, 60.0])
    >>> response.position.round(3).tolist()
    [0.0, 0.546, 0.55]
    >>> round(float(solution.peak_acceleration(0.4, 1.4)[0]), 2)
    12.94
    """

    def __init__(self, u, plant):
        trajectories, single_u = _as_list("u", u, Trajectory, "a Trajectory")
        plants, single_p = _as_list("plant", plant, ElasticLoad, "an ElasticLoad")
        if len(trajectories) != len(plants) and 1 not in (len(trajectories), len(plants)):
            raise ValueError(
                f"u and plant: got {len(trajectories)} trajectories and {len(plants)} loads; "
                "give equally many, or one of either"
            )
        batch = max(len(trajectories), len(plants))
        trajectories = trajectories * (batch // len(trajectories))
        plants = plants * (batch // len(plants))
        self._batched = not (single_u and single_p)
        self._trajectories = trajectories

        a0 = np.array([p.stiffness / p.mass for p in plants])  # c/m, 1/s^2
        a1 = np.array([p.damping / p.mass for p in plants])  # d/m, 1/s
        self._a0, self._a1 = a0, a1
        self._natural = np.sqrt(a0)
        self._sigma = -0.5 * a1
        disc = self._sigma**2 - a0
        self._omega = np.sqrt(np.abs(disc))
        self._under = disc < 0.0
        self._r_fast = self._sigma - self._omega  # over-damped roots, the slow one by Vieta
        self._r_slow = a0 / self._r_fast
        _check_times("u: breakpoints", [np.max(np.abs(u.breakpoints)) for u in trajectories],
                     self._natural)
        self._tabulate(trajectories)

    @property
    def batched(self) -> bool:
        """Whether a sequence was given (outputs then have a leading batch axis)."""
        return self._batched

    @property
    def durations(self) -> np.ndarray:
        """Arrival time T (the last breakpoint) of every row's trajectory, in s."""
        return self._breaks[:, -1].copy()

    @property
    def time_limit(self) -> np.ndarray:
        """Largest |t| in s each row can be evaluated at: PHASE_LIMIT / omega_n."""
        return PHASE_LIMIT / self._natural

    # -- construction ---------------------------------------------------------
    def _tabulate(self, trajectories):
        """Piece tables: breakpoints, output polynomials, free-response weights, error bound."""
        b, U, degrees = _padded(trajectories)
        _check_conditioning(U, degrees)
        a0, a1 = self._a0, self._a1
        start, goal = U[:, 0, 0], np.array([u.goal for u in trajectories])
        h = np.diff(b, axis=1)
        P = _particular(U, h, a0[:, None], a1[:, None])
        scale = np.abs(U).max(-1) / a0[:, None] + 1e-300
        ill = np.abs(P).max(-1) > _MAX_GROWTH * scale  # (batch, pieces)
        x_start, z0, error = self._propagate_states(U, P, h, ill, start, goal)
        self._breaks, self._h, self._u, self._ill = b, h, U, ill
        self._x_start, self._start, self._goal = x_start, start, goal
        self._poly, self._degree = self._output_polynomials(U, P, h, goal)
        self._free, self._jerk, accel_row = self._free_weights(z0)
        # A state error e (energy norm) gives at most |H A^2| e in y'' (see acceleration_floor).
        self._floor = np.hypot(accel_row[:, 0] / self._natural, accel_row[:, 1]) * error

    def _propagate_states(self, U, P, h, ill, start, goal):
        """States x = (y_f, y_f') and homogeneous parts z0 at every piece start, and the error bound.

        The last "piece" is the hold after b_K.  ``error`` bounds the state's
        round-off in the energy norm |(omega_n y_f, y_f')|: each piece adds
        (n + 4) eps times the magnitudes it sums -- sum |p_k| and the free
        response for y_f, sum k |p_k| / h and the free response's rate for
        y_f' -- and the exact flow never enlarges an earlier error.
        """
        a0, a1, w = self._a0, self._a1, self._natural
        batch, pieces, n = U.shape[0], U.shape[1], U.shape[2] - 1
        dP = derivative_coefficients(P, 1)
        z0 = np.empty((batch, pieces + 1, 2))
        x_start = np.empty((batch, pieces + 1, 2))
        error = np.zeros(batch)
        gamma = (n + 4) * _EPS
        x = np.stack([start / a0, np.zeros(batch)], axis=-1)  # at rest
        for k in range(pieces):
            x_start[:, k] = x
            z = x - np.stack([P[:, k, 0], P[:, k, 1] / h[:, k]], axis=-1)
            z0[:, k] = z
            zf, zf_dot = self._propagate(z, h[:, k])
            x = np.stack([P[:, k].sum(-1) + zf, dP[:, k].sum(-1) / h[:, k] + zf_dot], axis=-1)
            free = w * np.abs(z[:, 0]) + np.abs(z[:, 1])  # bounds the free response, both rows
            terms = w * np.abs(P[:, k]).sum(-1) + np.abs(dP[:, k]).sum(-1) / h[:, k] + 2.0 * free
            rows = ill[:, k]
            if rows.any():  # Van Loan: sums of the end states and of the input's double integral
                yf_end, dyf_end = _augmented_response(
                    x_start[rows, k], U[rows, k], h[rows, k], h[rows, k], a0[rows], a1[rows]
                )
                x[rows] = np.stack([yf_end, dyf_end], axis=-1)
                hk, uk = h[rows, k], np.abs(U[rows, k]).sum(-1)
                terms[rows] = (w[rows] * (np.abs(x_start[rows, k, 0]) + np.abs(x[rows, 0]) + hk**2 * uk)
                               + np.abs(x_start[rows, k, 1]) + np.abs(x[rows, 1]) + hk * uk)
            error += gamma * terms
        x_start[:, pieces] = x
        z0[:, pieces] = x - np.stack([goal / a0, np.zeros(batch)], axis=-1)
        error += gamma * (w * (np.abs(x[:, 0]) + np.abs(goal) / a0) + np.abs(x[:, 1]))
        return x_start, z0, error

    def _output_polynomials(self, U, P, h, goal):
        """Polynomial parts (batch, pieces + 1, 5, n + 1) of u, u'', y = a0 P + a1 P', y', y''; degrees."""
        a0, a1 = self._a0[:, None, None], self._a1[:, None, None]
        batch, pieces, n = U.shape[0], U.shape[1], U.shape[2] - 1
        h_all = np.concatenate([h, np.ones((batch, 1))], axis=1)  # the hold's "s" is tau itself
        U_all = np.concatenate([U, np.zeros((batch, 1, n + 1))], axis=1)
        U_all[:, pieces, 0] = goal
        y = a0 * np.concatenate([P, np.zeros((batch, 1, n + 1))], axis=1)
        y[:, :pieces, :n] += a1 * derivative_coefficients(P, 1) / h[..., None]
        y[:, pieces, 0] = goal  # a0 * (goal / a0), exactly
        poly = np.zeros((batch, pieces + 1, _OUTPUTS, n + 1))
        poly[:, :, 0], poly[:, :, 2] = U_all, y
        for out, values, order in ((1, U_all, 2), (3, y, 1), (4, y, 2)):
            derivative = derivative_coefficients(values, order) / h_all[..., None] ** order
            poly[:, :, out, : derivative.shape[-1]] = derivative
        nonzero = np.abs(U_all) > 0.0
        degree = np.where(nonzero.any(-1), n - np.argmax(nonzero[..., ::-1], axis=-1), 0)
        return poly, degree

    def _free_weights(self, z0):
        """Weights of C, S in each output (batch, pieces + 1, 5, 2) and in y^(3); the row H A^2.

        y^(k) = H A^k exp(A tau) z0 = C (H A^k z0) + S (H A^k (A - sigma I) z0), H = (c/m, d/m).
        """
        a0, a1 = self._a0, self._a1
        A = np.zeros((a0.size, 2, 2))
        A[:, 0, 1], A[:, 1, 0], A[:, 1, 1] = 1.0, -a0, -a1
        v0 = np.einsum("bij,bpj->bpi", A - self._sigma[:, None, None] * np.eye(2), z0)
        rows = [np.stack([a0, a1], axis=-1)]  # H, then H A, H A^2, H A^3
        for _ in range(3):
            rows.append(np.einsum("bi,bij->bj", rows[-1], A))
        rows = np.stack(rows, axis=1)  # (batch, 4, 2)
        free = np.stack([np.einsum("bki,bpi->bpk", rows, z0), np.einsum("bki,bpi->bpk", rows, v0)], -1)
        weights = np.zeros(z0.shape[:2] + (_OUTPUTS, 2))
        weights[:, :, 2:] = free[:, :, :3]
        return weights, free[:, :, 3], rows[:, 2]

    def _basis(self, tau, rows):
        """C(tau), S(tau) of the free response for batch rows ``rows`` (broadcast against tau)."""
        sigma, omega, under = self._sigma[rows], self._omega[rows], self._under[rows]
        if np.all(under):
            decay, x = np.exp(sigma * tau), omega * tau
            return decay * np.cos(x), decay * np.sin(x) / omega
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            decay, x = np.exp(sigma * tau), omega * tau
            fast, slow = np.exp(self._r_fast[rows] * tau), np.exp(self._r_slow[rows] * tau)
            c_over = 0.5 * (slow + fast)
            s_over = np.where(np.abs(x) > 1e-3, (slow - fast) / (self._r_slow[rows] - self._r_fast[rows]),
                              decay * tau * (1.0 + x * x / 6.0 + x**4 / 120.0))
            c = np.where(under, decay * np.cos(x), c_over)
            s = np.where(under, decay * np.sin(x) / np.where(under, omega, 1.0), s_over)
        return c, s

    def _propagate(self, z, tau, rows=slice(None)):
        """Free response exp(A tau) z for the given rows; z (..., 2)."""
        c, s = self._basis(tau, rows)
        a0, a1 = self._a0[rows], self._a1[rows]
        z_pos, z_vel = z[..., 0], z[..., 1]
        pos = c * z_pos + s * (0.5 * a1 * z_pos + z_vel)
        vel = c * z_vel + s * (-a0 * z_pos - 0.5 * a1 * z_vel)
        return pos, vel

    # -- evaluation -----------------------------------------------------------
    def __call__(self, t) -> Response:
        """Evaluate at times ``t`` in s: shape (N,) shared, or (batch, N) per row.

        Samples on an evenly spaced grid (t_0 + k dt to within 8 ulp, e.g.
        ``np.arange`` or ``np.linspace``) are evaluated at t_0 + k dt.
        """
        t = check.real_array("t", t, "s")
        batch = self._a0.size
        if t.ndim > 2 or (t.ndim == 2 and t.shape[0] != batch):
            raise ValueError(f"t must have shape (N,) or ({batch}, N); got {t.shape}")
        t2 = t.reshape(1, -1) if t.ndim < 2 else t
        check.sample_count("t", batch * t2.shape[1], f"samples ({batch} x {t2.shape[1]})")
        _check_times("t", np.max(np.abs(t2), axis=1, initial=0.0), self._natural)
        out = np.empty((_OUTPUTS, batch, t2.shape[1]))
        shared = t2.shape[0] == 1
        prepared = self._prepare(t2[0]) if shared else None
        for i in range(batch):
            times, order, step = prepared if shared else self._prepare(t2[i])
            row = out[:, i] if order is None else np.empty((_OUTPUTS, times.size))
            bounds = np.searchsorted(times, self._breaks[i], side="left")
            self._fill_row(row, i, times, bounds, step)
            if order is not None:
                out[:, i, order] = row
        t_out = np.broadcast_to(t2, (batch, t2.shape[1])) if (self._batched or t.ndim == 2) else t2[0]
        if not self._batched and t.ndim < 2:
            out = out[:, 0]
            if t.ndim == 0:
                out, t_out = out[:, 0], t
        return Response(t_out, *out)

    @staticmethod
    def _prepare(times):
        """(sorted times, the sorting permutation or None, the grid step or None)."""
        if times.size > 1 and np.any(times[1:] < times[:-1]):
            order = np.argsort(times, kind="stable")
            return times[order], order, None
        return times, None, _uniform_step(times)

    def _fill_row(self, out, i, times, bounds, step):
        """Write the outputs (5, N) of row ``i`` at sorted ``times``; pieces start at ``bounds``."""
        before = slice(0, bounds[0])
        out[:, before] = 0.0
        out[0, before] = out[2, before] = self._start[i]
        ends = np.append(bounds[1:], times.size)
        in_block = None
        if step is not None and self._under[i]:
            in_block = np.exp(complex(self._sigma[i], self._omega[i]) * step * np.arange(_BLOCK))
        for j, (lo, hi) in enumerate(zip(bounds, ends)):
            if hi <= lo:
                continue
            segment, tau = out[:, lo:hi], times[lo:hi] - self._breaks[i, j]
            if j < self._h.shape[1] and self._ill[i, j]:
                self._fill_ill(segment, i, j, tau)
            elif in_block is not None and hi - lo >= 2 * _BLOCK:
                self._fill_piece(segment, i, j, tau, step, in_block)
            else:
                self._fill_piece(segment, i, j, tau)

    def _weights(self, i, j):
        """(5, d + 3) weights of the features s^0..s^d, C, S on piece j of row i."""
        d = self._degree[i, j]
        return np.concatenate([self._poly[i, j, :, : d + 1], self._free[i, j]], axis=1), d

    def _piece_length(self, i, j):
        return self._h[i, j] if j < self._h.shape[1] else 1.0

    def _fill_piece(self, segment, i, j, tau, step=None, in_block=None):
        """Outputs (5, L) of piece j of row i at local times ``tau`` (L,), into ``segment``.

        Each output is the product of the piece's weights (5, d + 3) with the
        features s^0..s^d, C(tau), S(tau): one matrix product for all five.  On
        an even grid (``step``) C and S come from exp(lambda (Theta_q + phi_r)) =
        exp(lambda Theta_q) exp(lambda phi_r) for blocks of _BLOCK samples
        (``in_block`` = exp(lambda phi_r)): one complex exponential a block
        instead of a cosine and a sine a sample.
        """
        weights, d = self._weights(i, j)
        features = np.empty((d + 3, tau.size))
        features[: d + 1] = _powers(tau / self._piece_length(i, j), d)
        if in_block is None:
            features[d + 1], features[d + 2] = self._basis(tau, i)
        else:
            theta = tau[0] + (_BLOCK * step) * np.arange(-(-tau.size // _BLOCK))
            lam = complex(self._sigma[i], self._omega[i])
            z = np.multiply.outer(np.exp(lam * theta), in_block).ravel()[: tau.size]
            features[d + 1] = z.real
            np.divide(z.imag, self._omega[i], out=features[d + 2])
        if d == 0:  # u holds still: u constant, u'' zero, only y, y', y'' need the product
            segment[0], segment[1] = weights[0, 0], 0.0
            np.matmul(weights[2:], features, out=segment[2:])
        else:
            np.matmul(weights, features, out=segment)

    def _fill_ill(self, segment, i, j, tau):
        """A piece whose particular solution is ill-conditioned: the augmented exponential."""
        a0, a1, h = self._a0[i], self._a1[i], self._h[i, j]
        n = tau.size
        yf, dyf = _augmented_response(np.broadcast_to(self._x_start[i, j], (n, 2)),
                                      np.broadcast_to(self._u[i, j], (n,) + self._u[i, j].shape),
                                      np.full(n, h), tau, np.full(n, a0), np.full(n, a1))
        s = tau / h
        u = horner(self._u[i, j], s)
        du = horner(derivative_coefficients(self._u[i, j], 1), s) / h
        ddu = horner(derivative_coefficients(self._u[i, j], 2), s) / h**2
        ddyf = u - a1 * dyf - a0 * yf
        dddyf = du - a1 * ddyf - a0 * dyf
        segment[0], segment[1] = u, ddu
        segment[2] = a0 * yf + a1 * dyf
        segment[3] = a0 * dyf + a1 * ddyf
        segment[4] = a0 * ddyf + a1 * dddyf

    # -- peak and floor -------------------------------------------------------
    def peak_acceleration(self, start, stop) -> np.ndarray:
        """Exact max |y''| over [start, stop] for every row, in m/s^2, where the TCP holds still.

        On a piece where u is constant (after arrival, say) y'' is a free
        response alpha C(tau) + beta S(tau); its largest magnitude over an
        interval is at an end or at the first stationary point inside (a
        damped oscillation's extrema shrink), found in closed form when
        under-damped and by bisection of y''' (which changes sign at most
        once) otherwise.  Left limits at the pieces' ends count (the sup).

        Parameters
        ----------
        start, stop : float or array_like (batch,)
            Interval in s, start <= stop; u must be constant on it.

        Returns
        -------
        ndarray, shape (batch,)
        """
        batch = self._a0.size
        start = np.broadcast_to(check.real_array("start", start, "s"), (batch,)).astype(float)
        stop = np.broadcast_to(check.real_array("stop", stop, "s"), (batch,)).astype(float)
        if np.any(stop < start):
            raise ValueError(f"stop must be >= start; got start={start.tolist()}, stop={stop.tolist()}")
        _check_times("start and stop", np.maximum(np.abs(start), np.abs(stop)), self._natural)
        b = self._breaks
        right = np.concatenate([b[:, 1:], np.full((batch, 1), np.inf)], axis=1)
        lo = np.maximum(start[:, None], b)
        hi = np.minimum(stop[:, None], right)
        used = (lo <= hi) & (lo < right)
        moving = used & (self._degree > 0)
        if moving.any():
            row, piece = np.argwhere(moving)[0]
            raise ValueError(
                f"peak_acceleration needs u constant on [start, stop]; the TCP moves on "
                f"[{b[row, piece]:g}, {right[row, piece]:g}] s inside [{start[row]:g}, {stop[row]:g}] s "
                f"(row {row}); use an interval after arrival"
            )
        rows, pieces = np.nonzero(used)
        tau_a = lo[rows, pieces] - b[rows, pieces]
        tau_b = hi[rows, pieces] - b[rows, pieces]
        alpha, beta = self._free[rows, pieces, 4, 0], self._free[rows, pieces, 4, 1]
        jerk = self._jerk[rows, pieces]

        def accel(tau):
            c, s = self._basis(tau, rows)
            return np.abs(alpha * c + beta * s)

        def jerk_at(tau):
            c, s = self._basis(tau, rows)
            return jerk[:, 0] * c + jerk[:, 1] * s

        best = np.maximum(accel(tau_a), accel(tau_b))
        stationary = self._stationary(rows, tau_a, tau_b, jerk, jerk_at)
        inside = np.isfinite(stationary)
        best[inside] = np.maximum(best[inside], accel(np.where(inside, stationary, tau_a))[inside])
        peak = np.zeros(batch)  # before the move (and where no piece is used) y'' = 0
        np.maximum.at(peak, rows, best)
        return peak

    def _stationary(self, rows, tau_a, tau_b, jerk, jerk_at):
        """The first zero of y''' in [tau_a, tau_b] (NaN if none) for each (row, piece)."""
        under = self._under[rows]
        omega = self._omega[rows]
        result = np.full(tau_a.shape, np.nan)
        # Under-damped: y''' = e^(sigma tau) (a cos x + b sin x), x = omega tau, zeros at
        # x = phi + pi/2 + k pi with phi = atan2(b, a).
        a, b_ = jerk[:, 0], jerk[:, 1] / np.where(under, omega, 1.0)
        phase = np.arctan2(b_, a) + 0.5 * np.pi
        with np.errstate(invalid="ignore", divide="ignore"):
            x = phase + np.pi * np.ceil((omega * tau_a - phase) / np.pi)
            tau = np.clip(x / omega, tau_a, tau_b)
        hit = under & (x / np.where(under, omega, 1.0) <= tau_b) & ((a != 0.0) | (b_ != 0.0))
        result[hit] = tau[hit]
        # Otherwise y''' is a sum of two real exponentials (or (a + b tau) e^(sigma tau)):
        # at most one sign change, found by bisection.
        over = ~under
        if over.any():
            left, right = tau_a.copy(), tau_b.copy()
            g_left = jerk_at(left)
            change = over & (np.sign(g_left) * np.sign(jerk_at(right)) < 0)
            for _ in range(200):
                if not change.any():
                    break
                mid = 0.5 * (left + right)
                g_mid = jerk_at(mid)
                same = np.sign(g_mid) == np.sign(g_left)
                left, g_left = np.where(same, mid, left), np.where(same, g_mid, g_left)
                right = np.where(same, right, mid)
                if np.all((right - left)[change] <= 4 * _EPS * np.maximum(np.abs(right), 1e-300)[change]):
                    break
            result[change] = 0.5 * (left + right)[change]
        return result

    def acceleration_floor(self) -> np.ndarray:
        """Round-off floor of the computed y'' for every row, in m/s^2 (shape (batch,)).

        Every piece ends in a state (y_f, y_f') summed from terms whose
        magnitudes are known: the particular solution's coefficients
        sum |p_k| (and sum k |p_k| / h for the rate), the free response, or
        the augmented exponential's inputs.  Each such sum carries at most
        (n + 4) eps times its terms' magnitudes (Horner's bound and a few
        operations more).  In the energy norm |(omega_n y_f, y_f')| the free
        motion never grows (the damper only removes energy), so these errors
        add up over the pieces at most.  y'' = H A^2 x then turns a state
        error e into at most |H A^2| e (H A^2 in energy coordinates; omega_n^3 e
        without damping).  A computed y'' below this floor -- for example the
        residual of an exact design, whose true value is 0 -- is round-off,
        not a result.

        Examples
        --------
        >>> from elastolab.model.trajectory import rest_to_rest
        >>> floor = ExactSolution(rest_to_rest(0.55, 0.4), ElasticLoad()).acceleration_floor()
        >>> bool(1e-10 < floor[0] < 1e-7)
        True
        """
        return self._floor.copy()


def _powers(s, degree):
    """Rows s^0 .. s^degree of the samples ``s`` (1-D)."""
    out = np.empty((degree + 1, s.size))
    out[0] = 1.0
    for k in range(1, degree + 1):
        np.multiply(out[k - 1], s, out=out[k])
    return out


def _check_times(name, largest, natural):
    """Refuse times whose float64 resolution cannot follow the oscillation (omega_n |t| > limit).

    ``largest`` is the largest |t| of every row (or one for all rows).
    """
    worst = np.broadcast_to(np.asarray(largest, dtype=float), natural.shape) * natural
    if np.any(worst > PHASE_LIMIT):
        i = int(np.argmax(worst))
        raise ValueError(
            f"{name} must satisfy omega_n |t| <= {PHASE_LIMIT:.3g} rad (|t| <= {PHASE_LIMIT / natural[i]:.3g} s "
            f"for omega_n = {natural[i]:.4g} rad/s: float64 times must resolve the oscillation to 1e-6 rad); "
            f"got |t| up to {worst[i] / natural[i]:.6g} s"
        )


def _padded(trajectories):
    """Breakpoints (batch, K + 1), coefficients (batch, K, n + 1) and degrees of all trajectories.

    Every trajectory is padded to the same number of pieces K and degree n >= 1
    (so P and P' have a slope term): extra pieces of length 1 s *before* b_0
    hold the start, where the object rests exactly.
    """
    pieces = max(u.coefficients.shape[0] for u in trajectories)
    n = max(1, max(u.degree for u in trajectories))
    b = np.empty((len(trajectories), pieces + 1))
    U = np.zeros((len(trajectories), pieces, n + 1))
    for i, u in enumerate(trajectories):
        pad = pieces - u.coefficients.shape[0]
        b[i, pad:] = u.breakpoints
        b[i, :pad] = u.start_time - np.arange(pad, 0, -1)
        U[i, pad:, : u.degree + 1] = u.coefficients
        U[i, :pad, 0] = u.start
    return b, U, np.array([max(u.degree, 1) for u in trajectories])


def _check_conditioning(U, degrees):
    """Refuse pieces whose polynomial evaluation loses more than CONDITION_LIMIT of their size."""
    magnitude = np.abs(U).sum(-1)  # (batch, pieces)
    ends = np.maximum(np.abs(U[..., 0]), np.abs(U.sum(-1)))
    size = np.maximum(np.max(ends, axis=1, keepdims=True), 1e-300)  # the profile's own size
    loss = 2 * degrees[:, None] * _EPS * magnitude / size
    if np.any(loss > CONDITION_LIMIT):
        row, k = np.unravel_index(np.argmax(loss), loss.shape)
        label = "u" if U.shape[0] == 1 else f"u[{row}]"
        raise ValueError(
            f"{label} cannot be evaluated in float64: a piece's coefficients sum to "
            f"{magnitude[row, k]:.3g} in magnitude against values of at most {size[row, 0]:.3g} m at "
            f"the piece ends, a round-off of up to {loss[row, k]:.2g} of its size (allowed: "
            f"{CONDITION_LIMIT:g}); a flatness design of a move much shorter than the load's period "
            "gives such a profile"
        )


def simulate(u, plant, t=None) -> Response:
    """Simulate the object carried along the TCP trajectory ``u`` (paper eq. 7).

    Parameters
    ----------
    u : Trajectory or sequence of Trajectory
        TCP position profile(s).
    plant : ElasticLoad or sequence of ElasticLoad
        The real load(s); one of ``u``/``plant`` may be a single item.
    t : array_like, optional
        Sample times in s, finite, with omega_n |t| <= :data:`PHASE_LIMIT`;
        at most ``SAMPLE_BUDGET`` (3e7) samples in all.  Default: 0 to T + 1 s
        every 0.1 ms (of the first trajectory).

    Returns
    -------
    Response
        Arrays of shape (N,), or (batch, N) when a sequence was given.

    Raises
    ------
    ValueError
        For anything outside the ranges above or in the module docstring,
        naming the parameter.

    Examples
    --------
    >>> from elastolab.model.trajectory import rest_to_rest
    >>> r = simulate(rest_to_rest(0.55, 0.4), ElasticLoad(), t=[0.4, 0.5])
    >>> r.acceleration.shape
    (2,)
    """
    solution = ExactSolution(u, plant)
    if t is None:
        first = solution._trajectories[0]
        count = math.ceil((first.duration + 1.0 - first.start_time) / 1e-4) + 1
        check.sample_count("t", count * solution.durations.size, "samples (default t: to T + 1 s every 0.1 ms)")
        t = first.sample_times(after=1.0, step=1e-4)
    return solution(t)
