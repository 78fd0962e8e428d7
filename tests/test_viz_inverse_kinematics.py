"""Smoke and geometry tests of notebook 07's figures and wheel widget (Agg backend, no browser)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import artanim_ref as ref  # noqa: E402
from artanim_ref.viz import inverse_kinematics as vik  # noqa: E402


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def test_two_link_figure_draws_both_elbows_ending_on_the_target():
    ax = vik.plot_two_link_solutions(0.7, 0.5, [0.6, 0.6])
    arms = [ln for ln in ax.lines if ln.get_label().startswith("elbow")]
    assert len(arms) == 2
    for ln in arms:
        np.testing.assert_allclose(np.c_[ln.get_data()][-1], [0.6, 0.6], atol=1e-12)
    elbows = [np.c_[ln.get_data()][1] for ln in arms]
    assert not np.allclose(*elbows)


def test_star_outline_first_point_is_the_pin():
    S = vik.star_outline([1, 2], 0.5, 0.3)
    np.testing.assert_allclose(S[0], ref.wheel_pin([1, 2], 0.5, 0.3))
    np.testing.assert_allclose(S[0], S[-1])


def test_wheel_widget_follows_the_pin_and_flags_unreachable_phases():
    w = vik.wheel_widget(0.6, 0.5, [0, 0], [0.8, 0.0], 0.4, pivot=[-0.2, 0.6])
    w.slider.value = 180                                     # pin at (0.4, 0): reachable
    np.testing.assert_allclose(np.c_[w._arm.get_data()][-1], [0.4, 0.0], atol=1e-12)
    assert "two solutions" in w._text.get_text()
    bar = np.c_[w._bar.get_data()]
    d = bar[1] - bar[0]
    pin_from_pivot = np.array([0.4 + 0.2, 0.0 - 0.6])
    assert abs(d[0] * pin_from_pivot[1] - d[1] * pin_from_pivot[0]) < 1e-9 and d @ pin_from_pivot > 0
    w.slider.value = 0                                       # pin at (1.2, 0): beyond 1.1
    assert "no solution" in w._text.get_text()
    np.testing.assert_allclose(np.c_[w._arm.get_data()][-1], [1.1, 0.0], atol=1e-12)


def test_wheel_widget_uses_the_given_solver():
    calls = []

    def solver(l1, l2, target, elbow):
        calls.append(elbow)
        return ref.two_link_ik(l1, l2, target, elbow)

    w = vik.WheelArmWidget(0.6, 0.5, [0, 0], [0.8, 0.0], 0.4, elbow="down", solver=solver)
    w.slider.value = 90
    assert calls and set(calls) == {"down"}


def test_boundary_phases_put_the_pin_on_the_rim():
    # |c + r(cos φ, sin φ)|² = 0.8 + 0.64 cos φ = 1.21 -> cos φ = 0.640625
    phases = vik.boundary_phases([0, 0], [0.8, 0.0], 0.4, 1.1)
    np.testing.assert_allclose(np.cos(phases), 0.640625, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(ref.wheel_pin([0.8, 0.0], 0.4, phases), axis=-1), 1.1, atol=1e-12)
    assert vik.boundary_phases([0, 0], [0.8, 0.0], 0.4, 2.0).size == 0


def test_wheel_reach_figure_draws_both_elbows_up_to_the_boundary():
    fig = vik.plot_wheel_reach(0.6, 0.5, [0.8, 0.0], 0.4)
    up = next(ln for ln in fig.axes[1].lines if ln.get_label().endswith('"up"'))
    x, y = up.get_data()
    edge = np.degrees(np.arccos(0.640625))
    assert np.nanmin(np.abs(np.abs(x[np.isfinite(y)]) - edge)) < 1e-9


def test_joint_steps_of_the_textbook_step_do_not_settle_out_of_reach_but_the_reference_does():
    L, start, target = [0.5, 0.4, 0.3], [0.3, 0.4, 0.3], [1.5, 1.0]
    textbook = vik.joint_steps(L, start, target, 200, damping=0.01, settle=False)
    settled = vik.joint_steps(L, start, target, 200, damping=0.01)
    assert textbook[-20:].max() > 0.1 and settled[-20:].max() < 1e-12
    fig = vik.plot_unreachable_dls(L, start, target, damping=0.01, iterations=50)
    assert len(fig.axes[0].lines) == 2


def test_loop_closure_figure_plots_the_closure_errors():
    L, hip = [0.5, 0.33, 0.3], np.array([0.16, 0.0])
    start = ref.close_chain(L, [np.pi / 2, 0, 0], hip, elbow="down")
    frozen = np.tile(start, (5, 1))
    frozen[:, 0] += np.linspace(0, 0.4, 5)
    fig = vik.plot_loop_closure(L, frozen, ref.close_chain(L, frozen, hip, elbow="down"), hip, np.arange(5),
                                shown=(0, 4))
    fk_line, ik_line = fig.axes[1].lines
    # the frozen chain turns rigidly about the pelvis by 0.4 rad: the hand leaves the hip by 2 |a| sin(0.2)
    assert fk_line.get_ydata()[0] < 1e-12
    assert abs(fk_line.get_ydata()[-1] - 2 * 0.16 * np.sin(0.2)) < 1e-12
    assert np.abs(ik_line.get_ydata()).max() < 1e-12
