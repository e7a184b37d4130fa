"""The elastically coupled object: a base-excited spring and mass (paper eq. 7).

.. math:: m \\ddot y + d \\dot y + c y = d \\dot u + c u

with ``u`` the TCP position and ``y`` the object position, both in metres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .. import _validation as check

__all__ = ["ElasticLoad", "TESTBED"]

_OMEGA_RANGE = (1e-6, 1e6)  # rad/s, see ElasticLoad's notes
_MAX_DAMPING_RATIO = 1e6


@dataclass(frozen=True)
class ElasticLoad:
    """Mass, stiffness and damping of the elastic load, in SI units.

    Parameters
    ----------
    mass : float
        Object mass m in kg, > 0. Default: the paper's testbed, 0.281 kg.
    stiffness : float
        Spring stiffness c in N/m, > 0. Default 702 N/m.
    damping : float
        Viscous damping d in N s/m, >= 0. Default 0.135 N s/m.

    Notes
    -----
    Valid range: finite real numbers (no ``bool``, no strings) with m > 0,
    c > 0, d >= 0, a natural frequency sqrt(c/m) in [1e-6, 1e6] rad/s and a
    damping ratio d / (2 sqrt(c m)) <= 1e6.  The simulator works with the
    rates c/m and d/m and forms products up to (c/m)^2 and (d/m)^3 with
    positions and times of the motion; inside these ranges every such
    product stays between about 1e-100 and 1e100, far from float64's
    overflow and underflow (1e+-308).  Other values raise ``ValueError``.

    Examples
    --------
    >>> load = ElasticLoad()
    >>> round(load.natural_frequency_hz, 2)
    7.95
    >>> round(load.damping_ratio, 4)
    0.0048
    """

    mass: float = 0.281
    stiffness: float = 702.0
    damping: float = 0.135

    def __post_init__(self):
        object.__setattr__(self, "mass", check.positive("mass", self.mass, "kg"))
        object.__setattr__(self, "stiffness", check.positive("stiffness", self.stiffness, "N/m"))
        object.__setattr__(self, "damping", check.non_negative("damping", self.damping, "N s/m"))
        omega = math.sqrt(self.stiffness) / math.sqrt(self.mass)  # no overflow in c/m itself
        if not _OMEGA_RANGE[0] <= omega <= _OMEGA_RANGE[1]:
            raise ValueError(
                f"stiffness / mass must give a natural frequency sqrt(c/m) in "
                f"[{_OMEGA_RANGE[0]:g}, {_OMEGA_RANGE[1]:g}] rad/s; got {omega:.6g} rad/s "
                f"(stiffness={self.stiffness!r} N/m, mass={self.mass!r} kg)"
            )
        zeta = self.damping / (2.0 * math.sqrt(self.stiffness) * math.sqrt(self.mass))
        if zeta > _MAX_DAMPING_RATIO:
            raise ValueError(
                f"damping must give a damping ratio d / (2 sqrt(c m)) <= {_MAX_DAMPING_RATIO:g}; "
                f"got {zeta:.6g} (damping={self.damping!r} N s/m)"
            )

    @property
    def natural_frequency(self) -> float:
        """Undamped natural angular frequency sqrt(c/m) in rad/s."""
        return math.sqrt(self.stiffness / self.mass)

    @property
    def natural_frequency_hz(self) -> float:
        """Undamped natural frequency sqrt(c/m) / (2 pi) in Hz."""
        return self.natural_frequency / (2.0 * math.pi)

    @property
    def damping_ratio(self) -> float:
        """Dimensionless damping ratio d / (2 sqrt(c m))."""
        return self.damping / (2.0 * math.sqrt(self.stiffness * self.mass))

    def with_mass(self, mass: float) -> "ElasticLoad":
        """The same spring and damper carrying another mass (kg)."""
        return ElasticLoad(mass=mass, stiffness=self.stiffness, damping=self.damping)

    def transfer_function(self):
        """Y(s)/U(s) = (d s + c) / (m s^2 + d s + c) as a ``control.TransferFunction``."""
        import control

        return control.tf([self.damping, self.stiffness], [self.mass, self.damping, self.stiffness])


TESTBED = ElasticLoad()
"""The paper's flat spring with the 281 g mass (c = 702 N/m, d = 0.135 N s/m)."""
