"""Smoke tests of the skeleton drawings and widgets (Agg backend, no browser)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from artanim_ref import skeletons  # noqa: E402
from artanim_ref.skeleton import forward_kinematics, joint_positions  # noqa: E402
from artanim_ref.viz import axes3d  # noqa: E402
from artanim_ref.viz.skeleton import (  # noqa: E402
    SkeletonView2D,
    bone_polyline,
    plot_sensor_sweep,
    plot_skeleton_2d,
    plot_skeleton_3d,
)
from artanim_ref.viz.skeleton_widgets import SkeletonWidget, skeleton_widget  # noqa: E402


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def _xyz(line):
    return np.array(line.get_data_3d(), dtype=float)


def test_bone_polyline_pairs_parent_and_child():
    arm = skeletons.planar_arm([1.0, 2.0])
    B = bone_polyline(arm, joint_positions(arm, [0.0, 0.0]))
    np.testing.assert_allclose(B[0::3], [[0, 0, 0], [1, 0, 0]])
    np.testing.assert_allclose(B[1::3], [[1, 0, 0], [3, 0, 0]])
    assert np.isnan(B[2::3]).all()


def test_plot_3d_draws_the_pose_with_equal_aspect():
    h = skeletons.humanoid()
    view = plot_skeleton_3d(h, frames=True)
    P = joint_positions(h, h.zero_pose())
    np.testing.assert_allclose(_xyz(view.joints).T, P[1:])
    lims = np.array([view.ax.get_xlim(), view.ax.get_ylim(), view.ax.get_zlim()])
    widths = lims[:, 1] - lims[:, 0]
    np.testing.assert_allclose(widths, widths[0])
    assert len(view.frames) == h.n_joints


def test_frame_artist_follows_its_transform():
    ax = axes3d.make_axes3d()
    T = np.eye(4)
    T[:3, 3] = [1, 2, 3]
    f = axes3d.draw_frame(ax, T, length=0.5)
    np.testing.assert_allclose(_xyz(f.lines[0])[:, 1], [1.5, 2, 3])
    T[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    axes3d.update_frame(f, T)
    np.testing.assert_allclose(_xyz(f.lines[0])[:, 1], [1, 2.5, 3])


def test_2d_view_and_sweep():
    arm = skeletons.planar_arm([1.0, 1.0])
    view = plot_skeleton_2d(arm, [np.pi / 2, -np.pi / 2], frames=True)
    assert isinstance(view, SkeletonView2D)
    np.testing.assert_allclose(np.array(view.joints.get_data()).T, [[0, 1], [1, 1]], atol=1e-12)
    leg = skeletons.leg()
    sweep = plot_sensor_sweep(leg, np.zeros(9), 6, np.linspace(0, 2, 11), ("foot", skeletons.LEG_SENSOR))
    assert sweep.sensor is not None


def test_widget_has_a_slider_per_dof_in_degrees():
    h = skeletons.humanoid()
    w = skeleton_widget(h, angles=np.full(h.n_dofs, np.radians(10)))
    assert isinstance(w, SkeletonWidget)
    assert len(w.sliders) == h.n_dofs
    assert w.sliders[0].value == pytest.approx(10.0)
    np.testing.assert_allclose(w.angles, np.radians(10))


def test_slider_change_moves_the_artists():
    h = skeletons.humanoid()
    w = skeleton_widget(h)
    before = _xyz(w.view.joints).copy()
    elbow = h.dof_slices[h.index("l_elbow")].start
    w.sliders[elbow].value = 90.0
    after = _xyz(w.view.joints)
    hand = h.index("l_hand") - 1     # view.joints holds joints 1..J-1
    assert not np.allclose(before[:, hand], after[:, hand])
    a = np.zeros(h.n_dofs)
    a[elbow] = np.pi / 2
    np.testing.assert_allclose(after.T, forward_kinematics(h, a)[1:, :3, 3], atol=1e-9)


def test_leg_widget_traces_the_sensor_and_moves_the_root():
    leg = skeletons.leg()
    w = skeleton_widget(leg, sensor=("foot", skeletons.LEG_SENSOR), trace=True, translate=True,
                        root_translation=[0, 1, 0])
    n0 = len(w.view.trace_points)
    for v in (10, 20, 30):
        w.sliders[6].value = v
    assert len(w.view.trace_points) == n0 + 3
    w.translation_sliders[0].value = 0.5
    np.testing.assert_allclose(_xyz(w.view.root)[:, 0], [0.5, 1, 0])
    w.clear_trace()
    assert w.view.trace_points == []
    w.set_angles(np.zeros(9))
    assert all(s.value == 0 for s in w.sliders)


def test_widget_rejects_bad_angles():
    with pytest.raises(ValueError, match="shape"):
        skeleton_widget(skeletons.leg(), angles=np.zeros(3))


def test_2d_widget():
    arm = skeletons.planar_arm()
    w = skeleton_widget(arm, dims=2, sensor=("tip", [0, 0, 0]), trace=True)
    w.sliders[0].value = 45
    np.testing.assert_allclose(np.array(w.view.sensor_dot.get_data()).ravel(),
                               joint_positions(arm, w.angles)[-1, :2])


def test_blend_comparison_angles_keep_bone_lengths_and_positions_do_not():
    from artanim_ref.skeleton import bone_length_violation
    from artanim_ref.viz.skeleton import plot_blend_comparison

    arm = skeletons.planar_arm([0.5, 0.4, 0.3])
    fig = plot_blend_comparison(arm, [0.0, 0.0, 0.0], [np.pi, 0.0, 0.0], bone_length_violation, n=21)
    positions, angles = (np.asarray(line.get_ydata()) for line in fig.axes[0].get_lines()[:2])
    # turning the straight arm by 180°: the position blend passes through the base, every bone length 0 at s = ½
    assert positions[10] == pytest.approx(0.5)
    np.testing.assert_allclose(angles, 0.0, atol=1e-12)


def test_joint_reach_of_a_knee_is_an_arc_in_its_bending_plane():
    from artanim_ref.skeleton import joint_rotation
    from artanim_ref.viz.skeleton import plot_joint_reach

    fig = plot_joint_reach(joint_rotation, [("knee", "x"), ("wrist", "xz")], n=50)
    knee_tips = np.asarray(fig.axes[0].collections[0]._offsets3d).T
    np.testing.assert_allclose(knee_tips[:, 0], 0.0, atol=1e-12)                  # x-axis hinge: stays in x = 0
    np.testing.assert_allclose(np.linalg.norm(knee_tips, axis=1), 1.0, atol=1e-12)
    wrist_tips = np.asarray(fig.axes[1].collections[0]._offsets3d).T
    assert np.ptp(wrist_tips[:, 0]) > 0.5                                           # the second DOF leaves the plane
