"""Smoke tests of the orientation widgets and figures (Agg backend, no display).

Each widget must build, and moving a slider must change what is drawn; the
drawn geometry is checked against rotations computed independently (scipy).
"""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402

import artanim_ref as ref  # noqa: E402
from artanim_ref.viz import orientation  # noqa: E402


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def scipy_quat(axis, angle):
    """(w, x, y, z) from scipy, which stores (x, y, z, w)."""
    x, y, z, w = Rotation.from_rotvec(np.asarray(axis, float) / np.linalg.norm(axis) * angle).as_quat()
    return np.array([w, x, y, z])


def test_body_axes_follow_the_rotation():
    fig = plt.figure()
    ax = fig.add_subplot(projection="3d")
    body = orientation.OrientedBody(ax)
    np.testing.assert_allclose(body.axis_tips, np.eye(3), atol=1e-12)
    body.set_quat(scipy_quat([0, 0, 1], np.pi / 2))
    # x turns into y, y into -x, z stays.
    np.testing.assert_allclose(body.axis_tips, [[0, 1, 0], [-1, 0, 0], [0, 0, 1]], atol=1e-12)


def test_body_faces_move_with_set_quat():
    fig = plt.figure()
    ax = fig.add_subplot(projection="3d")
    body = orientation.OrientedBody(ax)
    fig.canvas.draw()
    before = [p.vertices.copy() for p in body.poly.get_paths()]
    body.set_quat(scipy_quat([1, 0, 0], 1.0))
    fig.canvas.draw()
    after = [p.vertices.copy() for p in body.poly.get_paths()]
    assert len(before) == len(after)
    assert not all(np.allclose(u, v) for u, v in zip(before, after, strict=True))
    faces, _ = orientation.body_faces()
    R = Rotation.from_rotvec([1.0, 0, 0]).as_matrix()
    for drawn, face in zip(body.world_faces, faces, strict=True):
        np.testing.assert_allclose(drawn, (R @ face.T).T, atol=1e-12)


def test_explorer_builds_and_slider_changes_quaternion_and_drawing():
    ex = orientation.quaternion_explorer(azimuth=0, elevation=90, angle=90)
    np.testing.assert_allclose(ex.q, scipy_quat([0, 0, 1], np.pi / 2), atol=1e-12)
    np.testing.assert_allclose([b.get_height() for b in ex.bars], ex.q, atol=1e-12)
    tips_before = ex.body.axis_tips.copy()
    ex.sliders["angle"].value = 180
    np.testing.assert_allclose(ex.q, scipy_quat([0, 0, 1], np.pi), atol=1e-12)
    np.testing.assert_allclose([b.get_height() for b in ex.bars], ex.q, atol=1e-12)
    assert not np.allclose(ex.body.axis_tips, tips_before)
    np.testing.assert_allclose(ex.body.axis_tips[0], [-1, 0, 0], atol=1e-12)
    ex.sliders["elevation"].value = 0  # axis now along x: the x axis stays put
    np.testing.assert_allclose(ex.body.axis_tips[0], [1, 0, 0], atol=1e-12)
    assert "θ/2 = 90°" in ex.info.get_text()


def test_explorer_double_cover_at_360_degrees():
    ex = orientation.quaternion_explorer(angle=360)
    np.testing.assert_allclose(ex.q, [-1, 0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(ex.body.axis_tips, np.eye(3), atol=1e-12)


def test_explorer_widget_has_the_three_sliders():
    ex = orientation.quaternion_explorer()
    w = ex.widget
    assert list(w.children[0].children) == list(ex.sliders.values())
    assert all("°" in s.description for s in ex.sliders.values())


def q_pair():
    q0 = scipy_quat([0, 0, 1], 0.3)
    q1 = scipy_quat([1, 1, 0], 2.0)
    return q0, q1


def test_slerp_explorer_moves_body_along_slerp():
    q0, q1 = q_pair()
    sx = orientation.slerp_explorer(q0, q1, t=0.0)
    np.testing.assert_allclose(np.abs(sx.q @ q0), 1, atol=1e-12)
    marker_before = np.array(sx.markers["slerp"].get_data_3d()).ravel()
    sx.slider.value = 0.5
    marker_after = np.array(sx.markers["slerp"].get_data_3d()).ravel()
    assert not np.allclose(marker_before, marker_after)
    # The reference slerp at t = 1/2 is the rotation halfway: check with scipy's Slerp.
    from scipy.spatial.transform import Slerp

    key = Rotation.from_quat([np.roll(q0, -1), np.roll(q1, -1)])
    mid = Slerp([0, 1], key)([0.5]).as_quat()[0]
    mid = np.roll(mid, 1)
    assert abs(abs(sx.q @ mid) - 1) < 1e-12
    np.testing.assert_allclose(marker_after, ref.quat_rotate(mid, [1, 0, 0]), atol=1e-12)
    np.testing.assert_allclose(sx.body.axis_tips[0], marker_after, atol=1e-12)


def test_slerp_explorer_uses_the_given_function():
    q0, q1 = q_pair()
    calls = []

    def my_slerp(a, b, t):
        calls.append(t)
        return ref.slerp(a, b, t)

    sx = orientation.slerp_explorer(q0, q1, slerp_fn=my_slerp, compare=())
    n = len(calls)
    assert n > 0 and set(sx.markers) == {"slerp"}
    sx.slider.value = 0.8
    assert len(calls) > n and calls[-1] == pytest.approx(0.8)


def test_slerp_explorer_compares_nlerp_and_euler_paths():
    q0, q1 = q_pair()
    sx = orientation.slerp_explorer(q0, q1, t=0.25)
    assert set(sx.markers) == {"slerp", "nlerp", "euler"}
    tips = {k: np.array(m.get_data_3d()).ravel() for k, m in sx.markers.items()}
    # nlerp follows the same great arc but at t = 1/4 it lags or leads slerp.
    assert not np.allclose(tips["slerp"], tips["nlerp"])
    assert not np.allclose(tips["slerp"], tips["euler"])
    for tip in tips.values():
        assert np.linalg.norm(tip) == pytest.approx(1.0)


def test_euler_lerp_hits_the_keys():
    q0, q1 = q_pair()
    qs = orientation.euler_lerp(q0, q1, np.array([0.0, 1.0]))
    assert abs(abs(qs[0] @ q0) - 1) < 1e-9 and abs(abs(qs[1] @ q1) - 1) < 1e-9


def test_angular_speed_of_slerp_is_constant_and_nlerp_is_not():
    q0, q1 = q_pair()
    fig = orientation.plot_angular_speed(q0, q1)
    lines = {line.get_label(): line.get_ydata() for line in fig.axes[0].get_lines()}
    relative = Rotation.from_quat(np.roll(q0, -1)).inv() * Rotation.from_quat(np.roll(q1, -1))
    total = np.degrees(relative.magnitude())
    np.testing.assert_allclose(lines["slerp"], total, rtol=1e-6)
    assert np.ptp(lines["nlerp"]) > 1.0


def test_static_figures_build():
    q = scipy_quat([1, 2, 3], 1.0)
    fig = orientation.plot_orientations([ref.IDENTITY, q], ["identity", "q"])
    assert len(fig.axes) == 2
    fig = orientation.plot_double_cover()
    assert len(fig.axes) == 3
