"""Delta robot kinematics: round trips, the forearm constraint, symmetry, the workspace edge."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from elastolab.presentation.delta import D4_1100, DeltaGeometry, elbows, forward_kinematics, inverse_kinematics, is_reachable

G = D4_1100


def envelope_points(n_radius=6, n_azimuth=24, n_height=5):
    """A polar grid filling the nominal work cylinder (edges included)."""
    r, phi, z = np.meshgrid(
        np.linspace(0.0, G.work_radius, n_radius),
        np.linspace(0.0, 2 * np.pi, n_azimuth, endpoint=False),
        np.linspace(G.work_bottom, G.work_top, n_height),
        indexing="ij",
    )
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=-1).reshape(-1, 3)


def rotate_z(points, angle):
    c, s = math.cos(angle), math.sin(angle)
    return points @ np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]).T


def test_whole_envelope_is_reachable_and_round_trips():
    points = envelope_points()
    theta = inverse_kinematics(points)
    assert theta.shape == points.shape and np.all(np.isfinite(theta))
    np.testing.assert_allclose(forward_kinematics(theta), points, atol=1e-10)


def test_inverse_kinematics_satisfies_the_forearm_constraint():
    """Independent check: each forearm spans exactly l from elbow to platform joint."""
    points = envelope_points()
    e = elbows(inverse_kinematics(points))  # (N, 3 arms, 3)
    joints = points[:, None, :] + G.platform_radius * G.radial[None]
    np.testing.assert_allclose(np.linalg.norm(joints - e, axis=-1), G.forearm, rtol=1e-12)


@settings(max_examples=200, deadline=None)
@given(
    radius=st.floats(0.0, G.work_radius),
    azimuth=st.floats(-np.pi, np.pi),
    z=st.floats(G.work_bottom, G.work_top),
)
def test_fk_of_ik_is_identity_anywhere_in_the_envelope(radius, azimuth, z):
    p = np.array([radius * math.cos(azimuth), radius * math.sin(azimuth), z])
    np.testing.assert_allclose(forward_kinematics(inverse_kinematics(p)), p, atol=1e-10)


def test_ik_of_fk_is_identity():
    rng = np.random.default_rng(0)
    theta = rng.uniform(0.1, 1.0, size=(200, 3))
    np.testing.assert_allclose(inverse_kinematics(forward_kinematics(theta)), theta, atol=1e-10)


@pytest.mark.parametrize("turns", [1, 2, -1])
def test_rotating_the_tcp_by_120_degrees_permutes_the_arms(turns):
    points = envelope_points(4, 10, 3)
    theta = inverse_kinematics(points)
    turned = inverse_kinematics(rotate_z(points, turns * 2 * np.pi / 3))
    np.testing.assert_allclose(turned, np.roll(theta, turns, axis=-1), atol=1e-12)


def test_mirror_symmetry_about_arm_0_plane():
    points = envelope_points(4, 10, 3)
    mirrored = points * np.array([1.0, -1.0, 1.0])  # arm 0 lies in the x-z plane
    np.testing.assert_allclose(inverse_kinematics(mirrored), inverse_kinematics(points)[:, [0, 2, 1]], atol=1e-12)


@pytest.mark.parametrize(
    "tcp, reason",
    [
        ([2.0, 0.0, -1.0], "cannot reach"),  # beyond L + l
        ([0.0, 0.0, -1.7], "cannot reach"),  # below full stretch
        ([0.0, 0.0, 0.2], "cannot reach"),  # above the base
        ([0.0, 0.0, -0.58], "-59.1 deg, outside the joint range"),  # arms would point up too far
        ([-0.35, 0.0, -1.4], "arm 0 would need 105.2 deg, outside the joint range"),  # arm 0 stretched down
    ],
)
def test_unreachable_tcp_raises_value_error_not_nan(tcp, reason):
    with pytest.raises(ValueError, match=rf"tcp .* m is outside the workspace: .*{reason}"):
        inverse_kinematics(tcp)
    assert not is_reachable(tcp)


def test_batch_error_names_first_bad_point_and_count():
    points = np.array([[0.0, 0.0, -1.0], [3.0, 0.0, -1.0], [0.0, 3.0, -1.0]])
    with pytest.raises(ValueError, match=r"tcp \[3.0, 0.0, -1.0\] m .* 2 of 3 points"):
        inverse_kinematics(points)
    assert is_reachable(points).tolist() == [True, False, False]


@pytest.mark.parametrize("bad", [[np.nan, 0.0, -1.0], [0.0, -1.0], "x"])
def test_bad_tcp_input(bad):
    with pytest.raises(ValueError, match="tcp"):
        inverse_kinematics(bad)


def test_forward_kinematics_rejects_angles_outside_the_joint_range():
    with pytest.raises(ValueError, match="theta must lie in"):
        forward_kinematics([0.2, 0.2, math.radians(120.0)])


def test_forward_kinematics_rejects_an_impossible_assembly():
    short = DeltaGeometry(forearm=0.3, joint_max=math.radians(95.0))
    with pytest.raises(ValueError, match="forearms cannot meet"):
        forward_kinematics([-0.5, -0.5, -0.5], short)


@pytest.mark.parametrize(
    "field, value", [("forearm", -1.0), ("upper_arm", 0.0), ("joint_max", math.radians(-60.0)), ("work_top", 0.5)]
)
def test_geometry_validates(field, value):
    with pytest.raises(ValueError, match=field):
        DeltaGeometry(**{field: value})
