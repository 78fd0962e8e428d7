"""The key-frame figures and widget draw, and the widget's slider moves the arm."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import artanim_ref as ref  # noqa: E402
from artanim_ref import skeletons  # noqa: E402
from artanim_ref.viz import keyframes as kv  # noqa: E402

TIMES = np.array([0.0, 1.0, 1.5, 3.0])
VALUES = np.radians([0.0, 60.0, 20.0, 90.0])


def test_plot_channel_draws_every_method_and_the_handles():
    ax = kv.plot_channel(TIMES, VALUES, segment=1)
    labels = [line.get_label() for line in ax.get_lines()]
    assert {"step", "linear", "catmull-rom", "keys"} <= set(labels)
    control = next(line for line in ax.get_lines() if line.get_label().startswith("Bezier"))
    np.testing.assert_allclose(control.get_ydata()[[0, -1]], np.degrees(VALUES[[1, 2]]))
    plt.close("all")


def test_plot_channel_shows_both_tangent_arrows_whole():
    # notebook 04's channel: the tangent at the 90° key points above every curve
    times, values = np.array([0.0, 1.0, 1.5, 3.0, 4.0]), np.radians([0.0, 60.0, 20.0, 90.0, 80.0])
    ax = kv.plot_channel(times, values, segment=2)
    arrows = [a for a in ax.texts if getattr(a, "arrow_patch", None) is not None]
    assert len(arrows) == 2
    bottom, top = ax.get_ylim()
    left, right = ax.get_xlim()
    for arrow in arrows:
        (x0, y0), (x1, y1) = arrow.xyann, arrow.xy
        assert left <= min(x0, x1) and max(x0, x1) <= right and bottom <= min(y0, y1) and max(y0, y1) <= top
    assert max(a.xy[1] for a in arrows) > np.degrees(values.max())     # the arrow that points over the top
    plt.close("all")


def test_plot_hermite_basis_has_four_curves():
    ax = kv.plot_hermite_basis()
    assert len(ax.get_lines()) == 5  # four functions and the zero line
    plt.close("all")


def test_arm_widget_slider_moves_the_arm_to_the_interpolated_pose():
    arm = skeletons.planar_arm((0.5, 0.4))
    channels = [(np.array([0.0, 2.0]), np.array([0.0, 1.0])), (np.array([0.0, 1.0, 2.0]), np.array([0.0, -1.0, 0.5]))]
    w = kv.KeyframedArmWidget(arm, channels, method="linear")
    w.slider.value = 1.0
    x, y = np.asarray(w.view.bones.get_xdata()), np.asarray(w.view.bones.get_ydata())
    tip = np.array([x[np.isfinite(x)][-1], y[np.isfinite(y)][-1]])  # bones are NaN-separated segments
    expected = ref.forward_kinematics(arm, np.array([0.5, -1.0]))[-1, :2, 3]
    np.testing.assert_allclose(tip, expected, atol=1e-12)
    assert w.cursor.get_xdata()[0] == 1.0
    assert kv.dof_labels(arm) == ["base.z", "joint1.z"]
    plt.close("all")


def test_orientation_tracks_hit_the_keys_and_plot_tumble_draws():
    keys = np.array([ref.IDENTITY, ref.axis_angle_to_quat([1, 0, 0], 2.0), ref.axis_angle_to_quat([0, 1, 1], 2.5)])
    times = np.array([0.0, 1.0, 2.0])
    tracks = kv.orientation_tracks(times, keys, times)
    for q in tracks.values():
        np.testing.assert_allclose(np.abs(np.sum(q * keys, axis=-1)), 1.0, atol=1e-9)
    fig = kv.plot_tumble(times, keys, n=101)
    assert len(fig.axes) == 3
    plt.close("all")
