"""Smoke tests of the gimbal widget and the Euler figures (Agg backend, no display)."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402

from artanim_ref.viz.euler_plots import plot_euler_vs_slerp, plot_jacobian_singular_values  # noqa: E402
from artanim_ref.viz.gimbal import GimbalView, gimbal_frames, gimbal_widget, plot_gimbals  # noqa: E402


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _ring_points(view):
    return [np.array(line.get_data_3d()) for line in view.rings]


@pytest.mark.parametrize("seq, extrinsic", [("xyz", False), ("xyz", True), ("zxz", False), ("yxy", True)])
def test_body_frame_is_the_euler_rotation(seq, extrinsic):
    angles = np.array([0.4, -0.7, 1.1])
    frames, _, _ = gimbal_frames(angles, seq, extrinsic)
    expected = Rotation.from_euler(seq if extrinsic else seq.upper(), angles).as_matrix()
    np.testing.assert_allclose(frames[2], expected, atol=1e-12)


def test_widget_builds_with_three_degree_sliders():
    w = gimbal_widget("xyz")
    assert len(w.sliders) == 3
    assert all(s.min == -180 and s.max == 180 for s in w.sliders)
    assert all("°" in s.description for s in w.sliders)
    assert w.widget.children[:3] == tuple(w.sliders)


def test_slider_change_moves_the_artists():
    w = gimbal_widget("xyz")
    before = _ring_points(w.view)
    body_before = [f.copy() for f in w.view.body.world_faces]
    w.sliders[0].value = 40.0
    after = _ring_points(w.view)
    assert not np.allclose(before[0], after[0])  # the outer ring turned
    assert not np.allclose(body_before[0], w.view.body.world_faces[0])
    np.testing.assert_allclose(w.angles, np.radians([40.0, 0.0, 0.0]))


def test_lock_is_shown_and_cleared():
    w = gimbal_widget("xyz", angles_deg=(10.0, 20.0, 30.0))
    assert not w.view.locked
    assert len(w.view.lost_axis.get_data_3d()[0]) == 0
    w.sliders[1].value = 90.0
    assert w.view.locked
    assert "GIMBAL LOCK" in w.view.status.get_text()
    assert len(w.view.halos[0].get_data_3d()[0]) > 0 and len(w.view.halos[2].get_data_3d()[0]) > 0
    xs, ys, zs = (np.asarray(c) for c in w.view.lost_axis.get_data_3d())
    direction = np.array([xs[1], ys[1], zs[1]])
    # the outer ring's z axis: world z turned by theta = 10° about x
    expected = Rotation.from_euler("x", np.radians(10.0)).apply([0.0, 0.0, 1.0])
    np.testing.assert_allclose(np.abs(direction / np.linalg.norm(direction)), np.abs(expected), atol=1e-12)
    w.sliders[1].value = 60.0
    assert not w.view.locked
    assert len(w.view.halos[0].get_data_3d()[0]) == 0


def test_locked_outer_and_inner_pivots_align():
    fig = plt.figure()
    view = GimbalView(fig.add_subplot(projection="3d"), "zxz", angles=(0.3, 0.0, 0.8))
    rods = [np.array(r.get_data_3d())[:, 1] for r in view.rods]
    outer, inner = (r / np.linalg.norm(r) for r in (rods[0], rods[2]))
    np.testing.assert_allclose(abs(outer @ inner), 1.0, atol=1e-12)


def test_bad_widget_input():
    with pytest.raises(ValueError):
        gimbal_widget("xxz")
    with pytest.raises(ValueError):
        gimbal_widget("xyz", angles_deg=(0.0, 90.0))


def test_static_figures_build():
    fig = plot_gimbals([(0, 0, 0), (0, 90, 0)], "xyz", titles=["free", "locked"])
    assert len(fig.axes) == 2
    ax = plot_jacobian_singular_values("zxz")
    assert len(ax.lines) >= 3
    smallest = ax.lines[2].get_ydata()
    assert smallest.min() < 1e-12
    q0 = np.array([1.0, 0.0, 0.0, 0.0])
    q1 = Rotation.from_rotvec(np.radians(150) * np.ones(3) / np.sqrt(3)).as_quat(scalar_first=True)
    fig = plot_euler_vs_slerp(q0, q1)
    speed_axes = fig.axes[-1]
    slerp_speed = speed_axes.lines[1].get_ydata()
    np.testing.assert_allclose(slerp_speed, 150.0, rtol=1e-6)


def test_lock_halos_surround_the_aligned_pivots_not_the_rings():
    fig = plt.figure()
    view = GimbalView(fig.add_subplot(projection="3d"), "xyz", angles=np.radians([10.0, 90.0, 25.0]))
    assert view.locked
    outer_pivot = Rotation.from_euler("x", np.radians(10.0)).apply([1.0, 0.0, 0.0])   # world x, turned by θ
    for n in (0, 2):
        halo = np.array(view.halos[n].get_data_3d()).T
        assert len(halo) >= 2
        off_axis = halo - np.outer(halo @ outer_pivot, outer_pivot)
        np.testing.assert_allclose(off_axis, 0.0, atol=1e-12)
    plt.close(fig)
