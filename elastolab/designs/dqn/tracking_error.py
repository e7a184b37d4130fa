"""Why the state of eq. (17) is not Markov: the tracking error's own equation of motion.

With the TCP at u = y_ref + a, the error e = y_ref - y of eq. (7) obeys

    m e'' + d e' + c e = m y_ref'' - c a - d a'.

The reference's acceleration y_ref''(t) drives the error, and (e, e') does
not contain it: two moments with the same (e, e') can need different
corrections.  The correction that keeps e = 0 is a* with c a* + d a*' =
m y_ref'', close to (m/c) y_ref'' -- FBC's correction, a function of time.
"""

from __future__ import annotations

import numpy as np

from ...model.load import ElasticLoad
from ...model.simulator import simulate
from ...model.trajectory import Trajectory

__all__ = ["error_equation"]


def error_equation(u: Trajectory, reference: Trajectory, load: ElasticLoad, t) -> tuple:
    """Both sides of m e'' + d e' + c e = m y_ref'' - c a - d a' along the motion, in N.

    Parameters
    ----------
    u : Trajectory
        TCP profile (smooth where sampled: a = u - y_ref needs a derivative).
    reference : Trajectory
        The reference y_ref.
    load : ElasticLoad
        The load the motion is simulated with.
    t : array_like
        Sample times in s.

    Returns
    -------
    (lhs, rhs) : tuple of ndarray
        m e'' + d e' + c e from the exact simulation, and the right-hand side.

    Examples
    --------
    >>> from elastolab import ElasticLoad, rest_to_rest, design
    >>> ref = rest_to_rest(0.55, 0.4)
    >>> lhs, rhs = error_equation(design("fbc", ref, ElasticLoad()), ref, ElasticLoad(),
    ...                           np.linspace(0.01, 0.39, 5))
    >>> bool(np.allclose(lhs, rhs, atol=1e-9))
    True
    """
    t = np.asarray(t, dtype=float)
    motion = simulate(u, load, t=t)
    m, c, d = load.mass, load.stiffness, load.damping
    e = reference(t) - motion.position
    rate = reference(t, 1) - motion.velocity
    acceleration = reference(t, 2) - motion.acceleration
    a, a_rate = u(t) - reference(t), u(t, 1) - reference(t, 1)
    return m * acceleration + d * rate + c * e, m * reference(t, 2) - c * a - d * a_rate
