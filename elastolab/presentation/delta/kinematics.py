"""Inverse and forward kinematics of the delta robot's three parallel arms.

Arm i turns about its motor axis at R e_i (e_i the radial unit vector at
azimuth phi_i); its elbow is at

    E_i = (R + L cos theta_i) e_i - L sin theta_i z.

The parallelogram forearm keeps the platform level, so the TCP p satisfies
|p + r e_i - E_i| = l for every arm (the standard delta constraint, e.g.
R. L. Williams II, "The Delta Parallel Robot: Kinematics Solutions").

* Inverse: each constraint is A cos theta + B sin theta = C in one unknown;
  of its two roots the elbow-out one (larger cos theta) is the robot's.
* Forward: p lies on three spheres of radius l about E_i - r e_i; of the two
  intersection points the lower one is the robot's.

The two solutions are mirror images about the plane through the three
sphere centres: the inverse solution belongs to the robot only if the TCP
lies below that plane.  Above it the forearms would point up (the
assembly mode a real delta robot cannot switch to), and on it they lie
flat, a singular pose.  The workspace is therefore: every arm reaches p,
within its joint range, and p lies at least :data:`SINGULAR_MARGIN` below
the plane.  Every other point raises :class:`ValueError` naming the point
and the reason; nothing returns NaN or another point's angles.
"""

from __future__ import annotations

import numpy as np

from .geometry import D4_1100, DeltaGeometry

__all__ = ["inverse_kinematics", "forward_kinematics", "elbows", "is_reachable", "SINGULAR_MARGIN"]

SINGULAR_MARGIN = 1e-3
"""m: how far below the plane of the forearms' upper joints the TCP must stay (the
forearms lie flat in that plane, a singular pose)."""


def _as_points(name: str, value, unit: str) -> np.ndarray:
    try:
        array = np.asarray(value)
    except (TypeError, ValueError):  # ragged nesting
        array = np.empty(0, dtype=object)
    if array.dtype.kind not in "iuf":  # bool, str, None, objects
        raise ValueError(f"{name} must be an array of real numbers of shape (..., 3) in {unit}; got {value!r}")
    array = array.astype(float)
    if array.shape[-1:] != (3,):
        raise ValueError(f"{name} must have shape (..., 3) in {unit}; got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite (no NaN or inf) in {unit}; got {value!r}")
    return array


def _arm_frame(tcp: np.ndarray, geometry: DeltaGeometry):
    """TCP in each arm's plane: radial x, tangential y, z; arrays (..., 3)."""
    radial = tcp @ geometry.radial.T  # (..., 3 arms)
    tangential = tcp @ geometry.tangential.T
    height = np.broadcast_to(tcp[..., 2:3], radial.shape)
    return radial, tangential, height


def _checked_geometry(geometry) -> DeltaGeometry:
    if not isinstance(geometry, DeltaGeometry):
        raise ValueError(f"geometry must be a DeltaGeometry (e.g. D4_1100); got {geometry!r}")
    return geometry


def _sphere_centres(theta: np.ndarray, g: DeltaGeometry) -> np.ndarray:
    """E_i - r e_i, shape (..., 3 arms, 3): the TCP is l from each."""
    return elbows(theta, g) - g.platform_radius * g.radial


def _height_below_joints(tcp: np.ndarray, theta: np.ndarray, g: DeltaGeometry) -> np.ndarray:
    """Signed distance (m) of ``tcp`` below the plane of the three sphere centres, shape (...)."""
    c = _sphere_centres(theta, g)
    normal = np.cross(c[..., 1, :] - c[..., 0, :], c[..., 2, :] - c[..., 0, :])
    normal = np.where(normal[..., 2:3] > 0.0, -normal, normal)  # pointing down
    normal = normal / np.linalg.norm(normal, axis=-1, keepdims=True)
    return np.sum((tcp - c[..., 0, :]) * normal, axis=-1)


def _solve(tcp: np.ndarray, geometry: DeltaGeometry):
    """Elbow-out angles (..., 3), masks (..., 3) of arms that reach ``tcp`` and stay within
    their joint range, and the TCP's distance below the forearms' upper joints (...)."""
    g = _checked_geometry(geometry)
    radial, tangential, z = _arm_frame(tcp, g)
    x = radial + g.platform_radius - g.base_radius  # platform joint relative to the motor axis
    a = -2.0 * g.upper_arm * x
    b = 2.0 * g.upper_arm * z
    c = g.forearm**2 - x**2 - tangential**2 - z**2 - g.upper_arm**2
    rho = np.hypot(a, b)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(rho > 0.0, c / rho, np.inf)
    reach = np.abs(ratio) <= 1.0
    delta = np.arctan2(b, a)
    spread = np.arccos(np.clip(ratio, -1.0, 1.0))
    theta = delta - spread
    other = delta + spread
    theta = np.where(np.cos(other) > np.cos(theta), other, theta)
    theta = (theta + np.pi) % (2.0 * np.pi) - np.pi
    within = (theta >= g.joint_min) & (theta <= g.joint_max)
    below = _height_below_joints(tcp, theta, g)
    return theta, reach, within, below


def _inside(reach, within, below) -> np.ndarray:
    return np.all(reach & within, axis=-1) & (below >= SINGULAR_MARGIN)


def is_reachable(tcp, geometry: DeltaGeometry = D4_1100) -> np.ndarray:
    """True where ``tcp`` (m) is in the workspace (see the module docstring); shape (...)."""
    tcp = _as_points("tcp", tcp, "m")
    return _inside(*_solve(tcp, geometry)[1:])


def inverse_kinematics(tcp, geometry: DeltaGeometry = D4_1100) -> np.ndarray:
    """Upper arm angles theta (rad) that put the platform centre at ``tcp``.

    Parameters
    ----------
    tcp : array_like, shape (..., 3)
        TCP position(s) in m, in the robot frame (z up, base at z = 0).
    geometry : DeltaGeometry, optional
        The robot (default: the approximate D4-1100).

    Returns
    -------
    ndarray, shape (..., 3)
        theta_i of arms 0, 1, 2 in rad (0: arm horizontal, > 0: arm down).

    Raises
    ------
    ValueError
        If a point is outside the workspace: an arm cannot reach it, or
        only outside [joint_min, joint_max], or it lies above (or within
        :data:`SINGULAR_MARGIN` below) the forearms' upper joints; the
        message names the first such point and the reason.

    Examples
    --------
    >>> theta = inverse_kinematics([0.0, 0.0, -1.0])
    >>> bool(np.allclose(theta, theta[0]))       # on the axis all arms agree
    True
    >>> inverse_kinematics([2.0, 0.0, -1.0])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: tcp [2.0, 0.0, -1.0] m is outside the workspace: arm 0 cannot reach it ...
    >>> inverse_kinematics([0.0, 0.0, 1.0])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: tcp [0.0, 0.0, 1.0] m is outside the workspace: it lies 0.857 m above the forearms' upper joints ...
    """
    tcp = _as_points("tcp", tcp, "m")
    theta, reach, within, below = _solve(tcp, geometry)
    bad = ~_inside(reach, within, below)
    if np.any(bad):
        index = tuple(np.argwhere(np.atleast_1d(bad))[0]) if tcp.ndim > 1 else ()
        point, arm_reach, arm_within = tcp[index], reach[index], within[index]
        if not np.all(arm_reach):
            arm = int(np.argmin(arm_reach))
            why = f"arm {arm} cannot reach it (no elbow position is {geometry.forearm} m from its forearm joint)"
        elif not np.all(arm_within):
            arm = int(np.argmin(arm_within))
            why = (f"arm {arm} would need {np.degrees(theta[index][arm]):.1f} deg, outside the joint "
                   f"range [{np.degrees(geometry.joint_min):.0f}, {np.degrees(geometry.joint_max):.0f}] deg")
        else:
            height = float(below[index])
            where = f"{-height:.3g} m above" if height < 0.0 else f"only {height:.2g} m below"
            why = (f"it lies {where} the forearms' upper joints (the platform hangs at least "
                   f"{SINGULAR_MARGIN:g} m below them; above, the forearms would point up, another "
                   f"assembly of the robot; level with them they lie flat, a singular pose)")
        count = int(np.count_nonzero(bad))
        raise ValueError(
            f"tcp {np.round(point, 6).tolist()} m is outside the workspace: {why}"
            + (f"; {count} of {bad.size} points are unreachable" if bad.size > 1 else "")
        )
    return theta


def elbows(theta, geometry: DeltaGeometry = D4_1100) -> np.ndarray:
    """Elbow positions E_i (m) for arm angles ``theta`` (..., 3): shape (..., 3 arms, 3)."""
    theta = _as_points("theta", theta, "rad")
    g = _checked_geometry(geometry)
    reach = g.base_radius + g.upper_arm * np.cos(theta)
    return reach[..., None] * g.radial + (-g.upper_arm * np.sin(theta))[..., None] * np.array([0.0, 0.0, 1.0])


def forward_kinematics(theta, geometry: DeltaGeometry = D4_1100) -> np.ndarray:
    """TCP position (m) for upper arm angles ``theta`` (rad), shape (..., 3).

    Raises
    ------
    ValueError
        If an angle lies outside [joint_min, joint_max] or the three forearms
        cannot meet (no assembly exists).

    Examples
    --------
    >>> p = np.array([0.2, -0.1, -0.95])
    >>> bool(np.allclose(forward_kinematics(inverse_kinematics(p)), p))
    True
    """
    theta = _as_points("theta", theta, "rad")
    g = _checked_geometry(geometry)
    outside = (theta < g.joint_min) | (theta > g.joint_max)
    if np.any(outside):
        value = theta[outside][0]
        raise ValueError(
            f"theta must lie in [{g.joint_min:.6g}, {g.joint_max:.6g}] rad; got {value!r}"
        )
    centres = _sphere_centres(theta, g)  # spheres of radius l
    c1, c2, c3 = centres[..., 0, :], centres[..., 1, :], centres[..., 2, :]
    d = np.linalg.norm(c2 - c1, axis=-1, keepdims=True)
    ex = (c2 - c1) / d
    i = np.sum(ex * (c3 - c1), axis=-1, keepdims=True)
    ey = c3 - c1 - i * ex
    j = np.linalg.norm(ey, axis=-1, keepdims=True)
    ey = ey / j
    ez = np.cross(ex, ey)
    x = 0.5 * d  # equal radii
    y = (i**2 + j**2) / (2.0 * j) - i * x / j
    h2 = g.forearm**2 - x**2 - y**2
    if np.any(h2 < 0.0):
        value = theta[np.argwhere(np.atleast_1d(h2[..., 0] < 0.0))[0][0]] if theta.ndim > 1 else theta
        raise ValueError(f"theta {np.round(value, 6).tolist()} rad: the forearms cannot meet")
    ez = np.where(ez[..., 2:3] > 0.0, -ez, ez)  # the platform hangs below the elbows
    return c1 + x * ex + y * ey + np.sqrt(h2) * ez
