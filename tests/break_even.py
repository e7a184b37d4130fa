"""A shared check for the break-even exercises (2.1 for FBC, 4.4 for the Double DQN)."""

import numpy as np
import pytest

import elastolab as el


def assert_breaks_even(method: str, mass: float, rel: float, samples: int) -> None:
    """``method``'s residual equals solid's at plant ``mass`` (design for 281 g, 0.4 s), within
    ``rel``, and is below solid's at ``samples`` heavier masses up to 281 g."""
    reference = el.rest_to_rest(0.55, 0.4)
    design, solid = (el.design(name, reference, el.TESTBED) for name in (method, "solid"))
    at = el.TESTBED.with_mass(mass)
    assert el.residual_acceleration(design, at) == pytest.approx(
        el.residual_acceleration(solid, at), rel=rel)
    heavier = [el.TESTBED.with_mass(m) for m in np.linspace(mass + 1e-3, el.TESTBED.mass, samples)]
    assert np.all(np.asarray(el.residual_acceleration([design] * samples, heavier))
                  < np.asarray(el.residual_acceleration([solid] * samples, heavier)))
