"""The sign convention of Eq. (1), checked by geometry rather than by restating it."""

import numpy as np
import pytest

from flutterlab.conventions import (
    DERIVATIVE_NAMES,
    nodal_section_matrix,
    section_directions,
    section_motion_matrix,
    wind_angles,
)
from flutterlab.errors import FlutterlabError, ModelError


def random_rotation(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def test_derivative_names_are_the_18_of_eq1_in_order():
    assert DERIVATIVE_NAMES[:6] == ("H1", "H2", "H3", "H4", "H5", "H6")
    assert DERIVATIVE_NAMES[6:12] == tuple(f"P{i}" for i in range(1, 7))
    assert DERIVATIVE_NAMES[12:] == tuple(f"A{i}" for i in range(1, 7))


def test_deck_along_x_wind_along_y():
    d_h, d_p, d_alpha = section_directions((1, 0, 0), (0, 1, 0))
    np.testing.assert_allclose(d_h, [0, 0, -1])  # h positive down
    np.testing.assert_allclose(d_p, [0, 1, 0])  # p positive downwind
    np.testing.assert_allclose(d_alpha, [-1, 0, 0])


@pytest.mark.parametrize("seed", range(5))
def test_nose_up_lifts_the_upwind_edge(seed):
    rng = np.random.default_rng(seed)
    R = random_rotation(rng)
    axis, wind, up = R @ [1, 0, 0], R @ [0, 1, 0], R @ [0, 0, 1]
    d_h, d_p, d_alpha = section_directions(axis, wind, up)
    B = 30.0
    leading_edge = -d_p * B / 2
    alpha = 1e-3
    displacement = np.cross(alpha * d_alpha, leading_edge)
    # up is -d_h; the upwind edge rises by alpha B / 2
    assert displacement @ (-d_h) == pytest.approx(alpha * B / 2)
    # the triad is orthonormal, and it is the rotated triad of the reference case
    np.testing.assert_allclose(np.array([d_h, d_p, d_alpha]) @ np.array([d_h, d_p, d_alpha]).T, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(d_h, R @ [0, 0, -1], atol=1e-12)
    np.testing.assert_allclose(d_alpha, R @ [-1, 0, 0], atol=1e-12)


def test_wind_from_the_other_side_flips_p_and_alpha_not_h():
    a = section_directions((1, 0, 0), (0, 1, 0))
    b = section_directions((1, 0, 0), (0, -1, 0))
    np.testing.assert_allclose(b[0], a[0])
    np.testing.assert_allclose(b[1], -a[1])
    np.testing.assert_allclose(b[2], -a[2])


def test_skew_wind_uses_its_component_normal_to_the_deck():
    _, d_p, _ = section_directions((1, 0, 0), (1, 1, 0))
    np.testing.assert_allclose(d_p, [0, 1, 0], atol=1e-12)


@pytest.mark.parametrize("seed", range(4))
def test_wind_angles_are_the_skew_in_plan_and_the_inclination_in_any_frame(seed):
    """A wind at beta off the normal in plan and gamma above the horizontal, ``(cos g sin b, cos g cos b,
    sin g)`` to a deck along x: its skew is arcsin(cos g sin b), the angle to the plane x = 0, and its normal
    component ``(0, cos g cos b, sin g)`` is inclined by arctan(tan g / cos b); in any rotated frame alike."""
    rng = np.random.default_rng(seed)
    R = random_rotation(rng)
    beta, gamma = rng.uniform(-1.2, 1.2), rng.uniform(-0.6, 0.6)
    wind = [np.cos(gamma) * np.sin(beta), np.cos(gamma) * np.cos(beta), np.sin(gamma)]
    skew, inclination = wind_angles(R @ [1, 0, 0], R @ wind, R @ [0, 0, 1])
    assert skew == pytest.approx(np.degrees(np.arcsin(abs(np.cos(gamma) * np.sin(beta)))), abs=1e-9)
    assert inclination == pytest.approx(np.degrees(np.arctan(abs(np.tan(gamma) / np.cos(beta)))), abs=1e-9)
    assert wind_angles((1, 0, 0), (0, -1, 0)) == (0.0, 0.0)
    # a stack of strips (a model's deck elements at once) gives each strip's angles
    stacked = wind_angles(np.stack([R @ [1, 0, 0], [1.0, 0, 0]]), np.stack([R @ wind, [0.0, -1, 0]]),
                          np.stack([R @ [0, 0, 1], [0.0, 0, 1]]))
    np.testing.assert_allclose(np.transpose(stacked), [[skew, inclination], [0.0, 0.0]], rtol=0, atol=1e-12)


@pytest.mark.parametrize("seed", range(8))
def test_slopes_of_a_rigid_motion_are_the_chord_slopes(seed):
    """A rigid-body motion is linear along the element, so h' = (h2 - h1)/L exactly."""
    rng = np.random.default_rng(seed)
    R = random_rotation(rng)
    x1 = rng.normal(size=3)
    L = 7.5
    x2 = x1 + L * (R @ [1, 0, 0])
    wind, up = R @ [0, 1, 0], R @ [0.2, 0.1, 1.0]
    t, theta = rng.normal(size=3), 1e-2 * rng.normal(size=3)
    q = np.concatenate([t + np.cross(theta, x1), theta, t + np.cross(theta, x2), theta])
    s = section_motion_matrix(x2 - x1, wind, up) @ q
    h1, dh1, p1, dp1, a1, h2, dh2, p2, dp2, a2 = s
    assert dh1 == pytest.approx((h2 - h1) / L) and dh2 == pytest.approx(dh1)
    assert dp1 == pytest.approx((p2 - p1) / L) and dp2 == pytest.approx(dp1)
    assert a1 == pytest.approx(a2)
    S = nodal_section_matrix(x2 - x1, wind, up)
    np.testing.assert_allclose(S @ q[:6], [h1, p1, a1])


def test_reversed_element_describes_the_same_motion():
    """Numbering the element the other way round changes no section value."""
    rng = np.random.default_rng(1)
    x1, x2 = np.zeros(3), np.array([10.0, 0, 0])
    t, theta = rng.normal(size=3), 1e-2 * rng.normal(size=3)
    q1 = np.concatenate([t + np.cross(theta, x1), theta])
    q2 = np.concatenate([t + np.cross(theta, x2), theta])
    forward = section_motion_matrix(x2 - x1, (0, 1, 0)) @ np.concatenate([q1, q2])
    backward = section_motion_matrix(x1 - x2, (0, 1, 0)) @ np.concatenate([q2, q1])
    # values swap node order; slopes d/dx flip sign with the direction of x
    np.testing.assert_allclose(backward[[0, 2, 4]], forward[[5, 7, 9]])
    np.testing.assert_allclose(backward[[1, 3]], -forward[[6, 8]])


@pytest.mark.parametrize(
    "axis, wind, up, message",
    [
        ((1, 0, 0), (1, 0, 0), (0, 0, 1), "parallel to the deck axis"),
        ((1, 0, 0), (0, 1, 0), (0, 1, 0), "upward reference"),
        ((0, 0, 0), (0, 1, 0), (0, 0, 1), "zero length"),
    ],
)
def test_bad_geometry_names_the_element(axis, wind, up, message):
    with pytest.raises(ModelError, match=message) as info:
        section_directions(axis, wind, up, where="element 7")
    assert "element 7" in str(info.value)
    assert isinstance(info.value, FlutterlabError) and isinstance(info.value, ValueError)


def test_the_cross_product_of_the_section_axes_is_numpys_bit_for_bit():
    from flutterlab.conventions import _cross

    rng = np.random.default_rng(7)
    for a, b in rng.standard_normal((200, 2, 3)):
        assert np.array_equal(_cross(a, b), np.cross(a, b))
