"""Smoke tests of the clock and bug figures and widgets (Agg backend, no browser)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import artanim_ref as ref  # noqa: E402
from artanim_ref.viz import procedural as pv  # noqa: E402


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def test_time_label():
    assert pv.time_label(0) == "12:00:00"
    assert pv.time_label(ref.clock_seconds(3, 5, 9)) == "3:05:09"
    assert pv.time_label(ref.clock_seconds(13, 0, 0)) == "1:00:00"


def test_clock_view_puts_the_hands_at_the_tips():
    _, ax = plt.subplots()
    view = pv.ClockView(ax)
    view.update(3 * 3600)
    np.testing.assert_allclose(np.array(view.hands[2].get_data())[:, 1], [ref.CLOCK_HAND_LENGTHS[2], 0], atol=1e-12)
    np.testing.assert_allclose(np.array(view.hands[1].get_data())[:, 1], [0, ref.CLOCK_HAND_LENGTHS[1]], atol=1e-12)


def test_clock_widget_follows_its_slider_and_its_function():
    calls = []

    def tips(s, lengths):
        calls.append(s)
        return ref.clock_hand_tips(s, lengths)

    w = pv.clock_widget(tips)
    w.slider.value = 900.0
    assert calls[-1] == 900.0
    np.testing.assert_allclose(np.array(w.view.hands[1].get_data())[:, 1], [ref.CLOCK_HAND_LENGTHS[1], 0], atol=1e-12)
    assert "12:15:00" in w.title.get_text()


def test_slide_check_and_small_multiples_draw():
    assert len(pv.plot_clocks([0, 3600, 7200]).axes) == 3
    assert len(pv.plot_slide_clock_check(3 * 3600).axes) == 2


def test_bug_view_marks_the_planted_feet():
    _, ax = plt.subplots()
    view = pv.BugView(ax)
    body, legs = ref.bug_pose(0.3)
    stance = ref.bug_stance(0.3)
    view.update(body, legs, stance)
    np.testing.assert_allclose(np.array(view.planted.get_data()).T, legs[stance, 2, :2])
    np.testing.assert_allclose(np.array(view.lifted.get_data()).T, legs[~stance, 2, :2])


def test_gait_diagram_has_one_row_per_leg():
    ax = pv.plot_gait_diagram()
    assert len(ax.get_yticklabels()) == 6
    assert len(ax.collections) == 6


def test_stride_is_positive_and_walking_keeps_the_planted_middle_foot_nearly_still():
    stride = pv.bug_stride()
    assert stride > 0
    w = pv.bug_widget()
    feet = []
    for deg in (10, 90, 170):       # tripod (0, 4, 2) stays in stance
        w.slider.value = deg
        feet.append(np.array(w.view.planted.get_data()).T[2])   # planted legs 0, 2, 4: the right middle
    drift = np.abs(np.diff(np.array(feet)[:, 0])).max()     # along the walk
    assert drift < 0.1 * stride


def test_bug_widget_uses_the_given_angles():
    seen = []

    def angles(phase):
        seen.append(phase)
        return ref.bug_leg_angles(phase)

    w = pv.bug_widget(angles, walk=False)
    w.slider.value = 90
    assert np.isclose(seen[-1], np.pi / 2)
    np.testing.assert_allclose(w.cursor.get_xdata(), [90, 90])


def test_hand_turns_figure_counts_the_turns_of_the_clock():
    s = np.arange(0, 12 * 3600 + 1, 60.0)
    fig = pv.plot_hand_turns(s, ref.clock_angles(s))
    minute, hour = fig.axes[0].lines
    assert abs(minute.get_ydata()[-1] - 12) < 1e-12 and abs(hour.get_ydata()[-1] - 1) < 1e-12


def test_gait_and_swing_figure_draws_the_swing_within_the_amplitude():
    fig = pv.plot_gait_and_swing(cycles=1)
    swing = [ln for ln in fig.axes[1].lines if "swing" in ln.get_label()]
    assert len(swing) == 2
    for ln in swing:
        assert np.abs(ln.get_ydata()).max() <= np.degrees(0.35) + 1e-9


def test_hour_hand_mistakes_figure_shows_the_jump():
    from autograder.suites import procedural as suite
    def wrong(exercise, name):
        return next(m.wrong for m in exercise.misconceptions if m.name == name)

    fig, clocks = pv.plot_hour_hand_mistakes(wrong(suite.CLOCK_ANGLES, "hour hand from whole hours"),
                                             wrong(suite.CLOCK_HAND_TIPS, "hour hand from whole hours"),
                                             wrong(suite.CLOCK_HAND_TIPS, "counterclockwise"))
    whole = fig.axes[0].lines[1].get_ydata()
    assert np.isclose(np.diff(whole).max(), 30.0) and len(clocks.axes) == 3


def test_leg_mistake_figure_draws_segment_two_detached_when_asked():
    right = ref.bug_leg_points(1.0, -0.5, ref.BUG_LEG_LENGTHS)
    start2 = np.array([0.1, 0.2, 0.0])
    ax = pv.plot_leg_mistake(right, right + 0.1, "shifted", segment2_start=start2)
    second = ax.lines[-1]
    np.testing.assert_allclose(np.c_[second.get_data()][0], start2[:2])
    np.testing.assert_allclose(np.c_[second.get_data()][1], (right + 0.1)[2, :2])


def test_leg_poses_figure_ends_each_leg_at_its_foot():
    ax = pv.plot_leg_poses(ref.bug_leg_points, ref.BUG_LEG_LENGTHS, poses_deg=((0, 0),))
    np.testing.assert_allclose(np.c_[ax.lines[0].get_data()][-1], [sum(ref.BUG_LEG_LENGTHS), 0.0], atol=1e-12)
