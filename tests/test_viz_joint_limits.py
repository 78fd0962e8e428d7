"""Smoke tests of the joint-limit figures and widget (Agg backend, no display).

Drawn geometry is checked against independent computations: scipy for the
rotated bone, the definition of the cone for its rim.
"""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402

import artanim_ref as ref  # noqa: E402
from artanim_ref.viz import joint_limits as viz  # noqa: E402


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def test_cone_rim_is_at_the_half_angle():
    rim = viz.cone_rim([0, 1, 1], 0.4)
    np.testing.assert_allclose(np.linalg.norm(rim, axis=1), 1.0)
    np.testing.assert_allclose(rim @ (np.array([0, 1, 1]) / np.sqrt(2)), np.cos(0.4))


def test_widget_draws_the_clamped_bone_inside_the_cone():
    w = viz.joint_limit_widget(angles_deg=(80, 0, 0), max_swing_deg=30, twist_limit_deg=20)
    tip = np.array([d[1] for d in w.bone.get_data_3d()])
    np.testing.assert_allclose(tip, [np.cos(np.radians(30)), np.sin(np.radians(30)), 0], atol=1e-12)
    requested = np.array([d[1] for d in w.req_bone.get_data_3d()])
    np.testing.assert_allclose(requested, Rotation.from_euler("z", 80, degrees=True).apply([1, 0, 0]), atol=1e-12)


def test_slider_moves_update_artists():
    w = viz.joint_limit_widget()
    before = np.array(w.bone.get_data_3d()).copy()
    w.sliders["y"].value = 10
    assert not np.allclose(np.array(w.bone.get_data_3d()), before)
    hand = np.array(w.hand.get_data()).copy()
    w.sliders["twist"].value = 5
    assert not np.allclose(np.array(w.hand.get_data()), hand)
    assert np.degrees(ref.twist_angle(w.q_clamped, [1, 0, 0])) <= 5 + 1e-9


def test_widget_uses_the_given_functions():
    calls = []

    def cone(q, axis, m):
        calls.append("cone")
        return ref.clamp_cone(q, axis, m)

    viz.JointLimitWidget(clamp_cone_fn=cone)
    assert calls


def test_static_figures_build():
    q = ref.quat_mul(ref.axis_angle_to_quat([0, 0, 1], 1.0), ref.axis_angle_to_quat([1, 0, 0], 0.8))
    assert viz.plot_swing_twist(q).axes
    assert len(viz.plot_euler_box(n=200).axes) == 2


def test_limited_channel_figure_draws_the_clipped_curve_within_the_range():
    kt, kv = np.arange(5.0), np.radians([10, 40, 140, 150, 60])
    t = np.linspace(0, 4, 401)
    curve = ref.interpolate_keys(kt, kv, t, "catmull_rom")
    ax = viz.plot_limited_channel(kt, kv, t, curve, np.clip(curve, 0, np.radians(150)), 0.0, np.radians(150))
    limited = next(ln for ln in ax.lines if ln.get_label() == "after the joint limit")
    assert np.max(limited.get_ydata()) <= 150 + 1e-9 < np.degrees(curve.max())
