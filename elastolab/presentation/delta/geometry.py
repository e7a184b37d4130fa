"""Dimensions of the 4-axis delta robot that carries the elastic load (paper Fig. 2a).

The paper's testbed is a Codian D4-1100: three rotary arms with
parallelogram forearms move the platform in x, y, z, and a telescopic
shaft from a fourth motor in the base turns the gripper about z.  No public
drawing gives its link lengths, so the numbers below are *approximate*:
chosen so that the nominal work envelope, a cylinder 1100 mm in diameter
and 350 mm high, lies inside the reachable set with every upper arm
between -50 and 95 degrees.

Frame of the robot: origin in the plane of the three motor axes on the
central axis, z up; the platform hangs below (z < 0).  Arm i sits at the
azimuth 120 i degrees (i = 0, 1, 2).  Lengths in m, angles in rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ... import _validation as check

__all__ = ["DeltaGeometry", "D4_1100"]


@dataclass(frozen=True)
class DeltaGeometry:
    """Link lengths, joint limits and work envelope of a 4-axis delta robot.

    Parameters
    ----------
    base_radius : float
        Distance R of each motor axis from the central axis, in m.
    platform_radius : float
        Distance r of each forearm's lower joint pair from the platform
        centre (the TCP), in m.
    upper_arm : float
        Upper arm length L (motor axis to elbow), in m.
    forearm : float
        Forearm (parallelogram rod) length l, in m.
    forearm_spacing : float
        Distance between the two rods of one parallelogram, in m.
    joint_min, joint_max : float
        Range of the upper arm angle, in rad; 0 is horizontal and pointing
        outwards, positive turns the arm down.
    work_radius : float
        Radius of the nominal cylindrical work envelope, in m.
    work_top, work_bottom : float
        z of the envelope's upper and lower face, in m (negative: below the base).
    shaft_outer, shaft_inner : float
        Lengths of the two tubes of the telescopic fourth-axis shaft, in m.

    Notes
    -----
    Approximate values for a Codian D4-1100 (work envelope 1100 mm in
    diameter); only the envelope's diameter is taken from the product name.

    Examples
    --------
    >>> D4_1100.work_radius
    0.55
    >>> round(math.degrees(D4_1100.arm_azimuths[1]), 6)
    120.0
    """

    base_radius: float = 0.25
    platform_radius: float = 0.07
    upper_arm: float = 0.45
    forearm: float = 1.05
    forearm_spacing: float = 0.10
    joint_min: float = math.radians(-50.0)
    joint_max: float = math.radians(95.0)
    work_radius: float = 0.55
    work_top: float = -0.80
    work_bottom: float = -1.15
    shaft_outer: float = 0.75
    shaft_inner: float = 0.75

    def __post_init__(self):
        for name, unit in (
            ("base_radius", "m"), ("platform_radius", "m"), ("upper_arm", "m"),
            ("forearm", "m"), ("forearm_spacing", "m"), ("work_radius", "m"),
            ("shaft_outer", "m"), ("shaft_inner", "m"),
        ):
            object.__setattr__(self, name, check.positive(name, getattr(self, name), unit))
        for name, unit in (("joint_min", "rad"), ("joint_max", "rad"),
                           ("work_top", "m"), ("work_bottom", "m")):
            object.__setattr__(self, name, check.finite(name, getattr(self, name), unit))
        if not self.joint_min < self.joint_max:
            raise ValueError(
                f"joint_max must be > joint_min = {self.joint_min!r} rad; got {self.joint_max!r}"
            )
        if not self.work_bottom < self.work_top < 0.0:
            raise ValueError(
                f"work_top must lie in (work_bottom, 0) = ({self.work_bottom!r}, 0) m; "
                f"got {self.work_top!r}"
            )

    @property
    def arm_azimuths(self) -> np.ndarray:
        """Azimuth phi_i of arm i about z, in rad: (0, 2 pi/3, 4 pi/3)."""
        return 2.0 * np.pi * np.arange(3) / 3.0

    @property
    def radial(self) -> np.ndarray:
        """Unit vectors (3, 3) from the axis towards each motor (row i: arm i)."""
        phi = self.arm_azimuths
        return np.stack([np.cos(phi), np.sin(phi), np.zeros(3)], axis=1)

    @property
    def tangential(self) -> np.ndarray:
        """Unit vectors (3, 3) along each motor axis (row i: arm i)."""
        phi = self.arm_azimuths
        return np.stack([-np.sin(phi), np.cos(phi), np.zeros(3)], axis=1)

    @property
    def work_centre(self) -> np.ndarray:
        """Centre of the work envelope, in m."""
        return np.array([0.0, 0.0, 0.5 * (self.work_top + self.work_bottom)])


D4_1100 = DeltaGeometry()
"""Approximate dimensions of the paper's Codian D4-1100 (see :class:`DeltaGeometry`)."""
