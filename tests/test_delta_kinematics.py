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


def _axis_height(theta):
    """Closed form on the central axis (all arms at theta): the TCP z of the robot's assembly."""
    rho = G.base_radius - G.platform_radius + G.upper_arm * math.cos(theta)
    return -G.upper_arm * math.sin(theta) - math.sqrt(G.forearm**2 - rho**2)


@pytest.mark.parametrize("limit, inside", [(G.joint_min, -1e-6), (G.joint_max, 1e-6)])
def test_workspace_edge_on_the_axis_just_inside_and_outside(limit, inside):
    """At the arms' joint limits the axis leaves the workspace: 1 um inside works, 1 um outside raises."""
    z = _axis_height(limit)
    theta = inverse_kinematics([0.0, 0.0, z + inside])
    np.testing.assert_allclose(forward_kinematics(theta), [0.0, 0.0, z + inside], atol=1e-10)
    assert is_reachable([0.0, 0.0, z + inside])
    with pytest.raises(ValueError, match=r"tcp \[0.0, 0.0, .*\] m is outside the workspace: arm 0 would need"):
        inverse_kinematics([0.0, 0.0, z - inside])
    assert not is_reachable([0.0, 0.0, z - inside])


def test_point_above_the_base_is_refused_not_mirrored():
    """[0, 0, 1] (above the base) has elbow-out angles whose forward kinematics is the point below."""
    with pytest.raises(ValueError, match=r"tcp \[0.0, 0.0, 1.0\] m is outside the workspace: it lies .* m above "
                                         r"the forearms' upper joints"):
        inverse_kinematics([0.0, 0.0, 1.0])
    assert not is_reachable([0.0, 0.0, 1.0])


def test_mirror_of_every_reachable_point_is_refused():
    """Reflect reachable points about the plane of the forearms' upper joints: the mirrored point meets the
    same constraints (the same angles solve them), so only the assembly check can refuse it."""
    points = envelope_points(4, 8, 3)
    theta = inverse_kinematics(points)
    c = elbows(theta) - G.platform_radius * G.radial  # (N, 3 arms, 3)
    normal = np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])
    normal /= np.linalg.norm(normal, axis=-1, keepdims=True)
    mirrored = points - 2.0 * np.sum((points - c[:, 0]) * normal, axis=-1, keepdims=True) * normal
    joints = mirrored[:, None, :] + G.platform_radius * G.radial[None]
    np.testing.assert_allclose(np.linalg.norm(joints - elbows(theta), axis=-1), G.forearm, rtol=1e-9)
    assert not is_reachable(mirrored).any()
    for p in mirrored[:5]:
        with pytest.raises(ValueError, match="above the forearms' upper joints"):
            inverse_kinematics(p)


@settings(max_examples=300, deadline=None)
@given(x=st.floats(-2.0, 2.0), y=st.floats(-2.0, 2.0), z=st.floats(-2.5, 1.5))
def test_any_point_either_raises_or_round_trips(x, y, z):
    """Every point of a box far larger than the robot: the angles returned put the TCP there, or it raises."""
    p = np.array([x, y, z])
    try:
        theta = inverse_kinematics(p)
    except ValueError as error:
        assert "is outside the workspace" in str(error) and not is_reachable(p)
        return
    assert is_reachable(p)
    np.testing.assert_allclose(forward_kinematics(theta), p, atol=1e-9)


@pytest.mark.parametrize("function", [inverse_kinematics, forward_kinematics, elbows, is_reachable])
@pytest.mark.parametrize("value", [None, "x", True, [True, False, True], [0.0, "a", 1.0], [[0.0, 0.0], [0.0]]])
def test_bad_array_types_name_the_parameter(function, value):
    name = "tcp" if function in (inverse_kinematics, is_reachable) else "theta"
    with pytest.raises(ValueError, match=rf"{name} must be an array of real numbers"):
        function(value)


@pytest.mark.parametrize("function, point", [(inverse_kinematics, [0.0, 0.0, -1.0]), (is_reachable, [0.0, 0.0, -1.0]),
                                             (forward_kinematics, [0.3, 0.3, 0.3]), (elbows, [0.3, 0.3, 0.3])])
@pytest.mark.parametrize("geometry", [None, "D4-1100", 1.0])
def test_bad_geometry_is_named(function, point, geometry):
    with pytest.raises(ValueError, match="geometry must be a DeltaGeometry"):
        function(point, geometry)
