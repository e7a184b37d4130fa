"""Exact solution of the base-excited mass (paper eq. 7) for piecewise-polynomial TCP motion.

The model is written in the controllable canonical form of eqs. (8)-(9): with
the flat output y_f,

    y_f'' + (d/m) y_f' + (c/m) y_f = u,        y = (c/m) y_f + (d/m) y_f'.

The state (y_f, y_f') is continuous even where u jumps (the Double DQN's raw
step profile), so each polynomial piece of u is solved in closed form:

* a polynomial particular solution P (same degree as u, found by
  back-substitution, since c > 0), plus
* the free response exp(A tau) z_0 of the 2x2 system, written with
  cos/sin (under-damped) or exponentials (critically and over-damped).

Nothing is integrated numerically: the result is exact up to round-off, at any
time, and vectorised over many (load, trajectory) pairs at once.

When the load is slow or heavily damped compared with a piece's length, the
polynomial particular solution grows far larger than the response itself and
the sum P + exp(A tau) z_0 cancels digits.  Such pieces are detected and
solved instead with the matrix exponential of the state augmented by the
polynomial's derivatives (Van Loan's construction): slower, equally exact,
and well conditioned.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy.linalg import expm

from .load import ElasticLoad
from .trajectory import Trajectory, _derivative_coefficients, _horner

__all__ = ["Response", "ExactSolution", "simulate"]

_CHUNK_SAMPLES = 40_000  # rows x samples evaluated at once (bounds memory)
_MAX_GROWTH = 1e4  # |P| / |u / a0| beyond which a piece uses the augmented exponential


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


def _free_response(tau, sigma, omega, under):
    """exp(sigma tau) * (C, S) with C = cosh(q tau), S = sinh(q tau) / q, q^2 = sigma^2 - c/m.

    ``omega`` = sqrt(|sigma^2 - c/m|); ``under`` marks q imaginary (cos/sin).
    """
    x = omega * tau
    decay = np.exp(sigma * tau)
    if np.all(under):  # the usual case: only the oscillating branch
        return decay * np.cos(x), decay * np.sin(x) / omega
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        c_under = decay * np.cos(x)
        s_under = decay * np.sin(x) / omega
        grow, shrink = np.exp((sigma + omega) * tau), np.exp((sigma - omega) * tau)
        c_over = 0.5 * (grow + shrink)
        s_over = np.where(
            x > 1e-3, (grow - shrink) / (2.0 * omega), decay * tau * (1.0 + x * x / 6.0 + x**4 / 120.0)
        )
    return np.where(under, c_under, c_over), np.where(under, s_under, s_over)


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


def _as_list(x, kind):
    if isinstance(x, kind):
        return [x], True
    x = list(x)
    if not x or not all(isinstance(item, kind) for item in x):
        raise ValueError(f"expected a {kind.__name__} or a non-empty sequence of them")
    return x, False


class ExactSolution:
    """The closed-form response of one or many loads to one or many TCP trajectories.

    Parameters
    ----------
    trajectory : Trajectory or sequence of Trajectory
        TCP position u(t).
    plant : ElasticLoad or sequence of ElasticLoad
        The load that is really there.  A single trajectory or load is
        broadcast against a sequence of the other.

    Notes
    -----
    The object starts at rest in equilibrium with u(b_0) (the paper's
    vanishing initial values when u(b_0) = 0).  Call the instance with times
    to evaluate (see :meth:`__call__`).

    Examples
    --------
    >>> from elastolab.model.trajectory import rest_to_rest
    >>> solution = ExactSolution(rest_to_rest(0.55, 0.4), ElasticLoad())
    >>> response = solution([0.0, 0.4, 60.0])
    >>> response.position.round(3).tolist()
    [0.0, 0.546, 0.55]
    """

    def __init__(self, trajectory, plant):
        trajectories, single_u = _as_list(trajectory, Trajectory)
        plants, single_p = _as_list(plant, ElasticLoad)
        if len(trajectories) != len(plants) and 1 not in (len(trajectories), len(plants)):
            raise ValueError(
                f"got {len(trajectories)} trajectories and {len(plants)} loads; "
                "give equally many, or one of either"
            )
        batch = max(len(trajectories), len(plants))
        trajectories = trajectories * (batch // len(trajectories))
        plants = plants * (batch // len(plants))
        self.batched = not (single_u and single_p)
        self.trajectories, self.plants = trajectories, plants

        self.a0 = np.array([p.stiffness / p.mass for p in plants])  # c/m, 1/s^2
        self.a1 = np.array([p.damping / p.mass for p in plants])  # d/m, 1/s
        self.sigma = -0.5 * self.a1
        disc = self.sigma**2 - self.a0
        self.omega = np.sqrt(np.abs(disc))
        self.under = disc < 0.0

        pieces = max(u.coefficients.shape[0] for u in trajectories)
        n = max(1, max(u.degree for u in trajectories))  # >= 1 so P and P' have a slope term
        # Pad every trajectory to the same number of pieces and degree: extra
        # pieces hold the goal (a constant), so u itself is unchanged.
        self.breakpoints = np.empty((batch, pieces + 1))
        self.u = np.zeros((batch, pieces, n + 1))
        for i, u in enumerate(trajectories):
            k, deg = u.coefficients.shape[0], u.degree
            self.breakpoints[i, : k + 1] = u.breakpoints
            self.breakpoints[i, k + 1 :] = u.duration + np.arange(1, pieces - k + 1)
            self.u[i, :k, : deg + 1] = u.coefficients
            self.u[i, k:, 0] = u.goal
        self.duration = np.array([u.duration for u in trajectories])
        self.start = self.u[:, 0, 0]
        self.goal = np.array([u.goal for u in trajectories])
        self.du = _derivative_coefficients(self.u, 1)
        self.ddu = _derivative_coefficients(self.u, 2)

        # Propagate the state (y_f, y_f') piece by piece.
        h = np.diff(self.breakpoints, axis=1)  # (batch, pieces)
        self.h = h
        self.p = _particular(self.u, h, self.a0[:, None], self.a1[:, None])
        self.dp = _derivative_coefficients(self.p, 1)
        scale = np.abs(self.u).max(-1) / self.a0[:, None] + 1e-300
        self.ill = np.abs(self.p).max(-1) > _MAX_GROWTH * scale  # (batch, pieces)
        self.x0 = np.empty((batch, pieces + 1, 2))  # state (y_f, y_f') at each piece start
        self.z0 = np.empty((batch, pieces + 1, 2))  # homogeneous part at each piece start
        x = np.stack([self.start / self.a0, np.zeros(batch)], axis=-1)  # at rest
        for k in range(pieces):
            self.x0[:, k] = x
            z = x - np.stack([self.p[:, k, 0], self.p[:, k, 1] / h[:, k]], axis=-1)
            self.z0[:, k] = z
            zf, zf_dot = self._propagate(z, h[:, k], slice(None))
            x = np.stack(
                [self.p[:, k].sum(-1) + zf, self.dp[:, k].sum(-1) / h[:, k] + zf_dot], axis=-1
            )
            ill = self.ill[:, k]
            if ill.any():
                yf_end, dyf_end = _augmented_response(
                    self.x0[ill, k], self.u[ill, k], h[ill, k], h[ill, k], self.a0[ill], self.a1[ill]
                )
                x[ill] = np.stack([yf_end, dyf_end], axis=-1)
        self.x0[:, pieces] = x
        self.z0[:, pieces] = x - np.stack([self.goal / self.a0, np.zeros(batch)], axis=-1)

    def _propagate(self, z, tau, rows):
        """Free response exp(A tau) z for the given rows; z (..., 2)."""
        c, s = _free_response(tau, self.sigma[rows], self.omega[rows], self.under[rows])
        a0, a1 = self.a0[rows], self.a1[rows]
        z_pos, z_vel = z[..., 0], z[..., 1]
        pos = c * z_pos + s * (0.5 * a1 * z_pos + z_vel)
        vel = c * z_vel + s * (-a0 * z_pos - 0.5 * a1 * z_vel)
        return pos, vel

    def __call__(self, t) -> Response:
        """Evaluate at times ``t`` in s: shape (N,) shared, or (batch, N) per row."""
        t = np.asarray(t, dtype=float)
        batch = self.a0.size
        t2 = np.broadcast_to(t if t.ndim == 2 else np.atleast_1d(t)[None, :], (batch, t.shape[-1] if t.ndim else 1))
        out = np.empty((5,) + t2.shape)
        rows_per_chunk = max(1, _CHUNK_SAMPLES // max(1, t2.shape[1]))
        for r0 in range(0, batch, rows_per_chunk):
            rows = slice(r0, min(batch, r0 + rows_per_chunk))
            out[:, rows] = self._evaluate(t2[rows], rows)
        t_out = t2 if (self.batched or t.ndim == 2) else t2[0]
        if not self.batched and t.ndim < 2:
            out = out[:, 0]
            if t.ndim == 0:
                out, t_out = out[:, 0], t
        return Response(t_out, *out)

    def _piece(self, j, tau, g, inside):
        """u, u', u'', y_f, y_f' on piece ``j`` at local times ``tau`` for rows ``g``.

        j = -1 is the rest before the move, j = pieces the hold after arrival.
        ``g`` holds batch-row indices broadcastable against ``tau``; ``inside``
        marks the samples that really lie on the piece.
        """
        zero = np.zeros(np.broadcast(tau, g).shape)
        if j == -1:
            start = self.start[g] + zero
            return start, zero, zero, start / self.a0[g], zero
        zf, zf_dot = self._propagate(self.z0[g, j], tau, g)
        if j == self.h.shape[1]:
            goal = self.goal[g]
            return goal + zero, zero, zero, goal / self.a0[g] + zf, zf_dot
        h = self.h[g, j]
        s = tau / h
        yf = _horner(self.p[g, j], s) + zf
        dyf = _horner(self.dp[g, j], s) / h + zf_dot
        ill = np.broadcast_to(self.ill[g, j], yf.shape) & inside
        if ill.any():
            gi, ti, hi = (np.broadcast_to(x, yf.shape)[ill] for x in (g, tau, h))
            yf[ill], dyf[ill] = _augmented_response(
                self.x0[gi, j], self.u[gi, j], hi, ti, self.a0[gi], self.a1[gi]
            )
        u = _horner(self.u[g, j], s)
        du = _horner(self.du[g, j], s) / h
        ddu = _horner(self.ddu[g, j], s) / h**2
        return u, du, ddu, yf, dyf

    def _evaluate(self, t, rows):
        b = self.breakpoints[rows]
        pieces = b.shape[1] - 1
        k = np.full(t.shape, -1, dtype=int)
        for j in range(pieces + 1):
            k += t >= b[:, j : j + 1]
        g = np.arange(self.a0.size)[rows][:, None]
        state = np.empty((5,) + t.shape)  # u, u', u'', y_f, y_f'
        # Few pieces: evaluate each piece on the whole block and keep its samples
        # (no gathers).  Many pieces (a raw step profile): gather each piece's samples.
        whole_block = pieces <= 3
        for j in range(-1, pieces + 1):
            inside = k == j
            if not inside.any():
                continue
            if whole_block:
                columns = np.flatnonzero(inside.any(axis=0))
                cols = slice(columns[0], columns[-1] + 1)  # the block's columns on this piece
                tau = t[:, cols] - (b[:, j : j + 1] if j >= 0 else 0.0)
                with np.errstate(all="ignore"):  # samples off the piece may overflow; dropped
                    values = self._piece(j, tau, g, inside[:, cols])
                for out, value in zip(state[:, :, cols], values):
                    np.copyto(out, value, where=inside[:, cols])
            else:
                rr, cc = np.nonzero(inside)
                tau = t[rr, cc] - (b[rr, j] if j >= 0 else 0.0)
                values = self._piece(j, tau, g[rr, 0], np.ones(rr.size, dtype=bool))
                for out, value in zip(state, values):
                    out[rr, cc] = value
        u, du, ddu, yf, dyf = state
        a0, a1 = self.a0[rows][:, None], self.a1[rows][:, None]
        ddyf = u - a1 * dyf - a0 * yf
        dddyf = du - a1 * ddyf - a0 * dyf
        y = a0 * yf + a1 * dyf
        dy = a0 * dyf + a1 * ddyf
        ddy = a0 * ddyf + a1 * dddyf
        return np.stack([u, ddu, y, dy, ddy])


def simulate(u, plant, t=None) -> Response:
    """Simulate the object carried along the TCP trajectory ``u`` (paper eq. 7).

    Parameters
    ----------
    u : Trajectory or sequence of Trajectory
        TCP position profile(s).
    plant : ElasticLoad or sequence of ElasticLoad
        The real load(s); one of ``u``/``plant`` may be a single item.
    t : array_like, optional
        Sample times in s.  Default: 0 to T + 1 s every 0.1 ms (of the first
        trajectory).

    Returns
    -------
    Response
        Arrays of shape (N,), or (batch, N) when a sequence was given.

    Examples
    --------
    >>> from elastolab.model.trajectory import rest_to_rest
    >>> r = simulate(rest_to_rest(0.55, 0.4), ElasticLoad(), t=[0.4, 0.5])
    >>> r.acceleration.shape
    (2,)
    """
    solution = ExactSolution(u, plant)
    if t is None:
        t = solution.trajectories[0].sample_times(after=1.0, step=1e-4)
    return solution(t)
