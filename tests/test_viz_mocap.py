"""Notebook 08's widgets (Agg backend): the player shows the chosen frame, the IK chain obeys its sliders."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")


import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import artanim_ref as ref  # noqa: E402
from artanim_ref.viz import mocap as vmo  # noqa: E402
from artanim_ref.viz import mocap_plots as vmp  # noqa: E402
from artanim_ref.viz.skeleton import bone_polyline  # noqa: E402

CLIP = ref.SAMPLE_CAPTURE


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def _xyz(line):
    return np.stack(line.get_data_3d(), axis=-1)


def test_player_draws_the_frame_of_its_slider_and_links_the_play_button():
    clip = ref.read_bvh(CLIP)
    P = clip.joint_positions()
    target = P[:, clip.skeleton.index("Head")]
    player = vmo.play_motion(clip, floor=0.0, markers={"head": target}, ghost=P + 5.0)
    assert player.play.max == clip.n_frames - 1
    assert player.play.step == 4 and player.play.interval == 33                # 120 fps: every 4th frame, real time
    slow = vmo.MocapPlayer(clip.skeleton, P, 1 / 30)
    assert slow.play.step == 1 and slow.play.interval == 33
    for k in (0, 123, clip.n_frames - 1):
        player.slider.value = k
        np.testing.assert_allclose(_xyz(player._joints), P[k])
        np.testing.assert_allclose(_xyz(player._bones), bone_polyline(clip.skeleton, P[k]), equal_nan=True)
        np.testing.assert_allclose(_xyz(player._ghost), bone_polyline(clip.skeleton, P[k] + 5.0), equal_nan=True)
        np.testing.assert_allclose(_xyz(player._markers["head"])[0], target[k])
        assert f"frame {k}," in player._title.get_text()


def test_player_uses_the_given_compose_function():
    clip = ref.read_bvh(CLIP)
    calls = []

    def compose(parents, local):
        calls.append(np.shape(local))
        return ref.world_transforms(parents, local)

    vmo.play_motion(clip, compose=compose)
    assert calls == [(clip.n_frames, clip.skeleton.n_joints, 4, 4)]      # one call for the whole clip


def test_player_rejects_bad_positions():
    sk = ref.Skeleton(["a", "b"], [-1, 0], [[0, 0, 0], [0, 1, 0]], ["", ""])
    with pytest.raises(ValueError, match="shape"):
        vmo.MocapPlayer(sk, np.zeros((3, 5, 3)), 0.1)
    with pytest.raises(ValueError, match="no frames"):
        vmo.MocapPlayer(sk, np.zeros((0, 2, 3)), 0.1)


def test_chain_widget_reaches_a_free_target_and_keeps_its_cones():
    w = vmo.ChainIKWidget(iterations=60)
    for _ in range(3):                                    # warm starts: each move continues from the last pose
        w.update()
    chain = _xyz(w._chain)
    free = _xyz(w._free)
    np.testing.assert_allclose(free[-1], w.target, atol=1e-5)
    assert np.all(ref.swing_angle(w.limited, w.bones) <= np.radians(w.sliders["cone"].value) + 1e-9)
    np.testing.assert_allclose(chain, ref.ball_chain_fk(w.limited, w.bones)[0])
    w.sliders["cone"].value = 10
    assert np.all(ref.swing_angle(w.limited, w.bones) <= np.radians(10) + 1e-9)
    w.sliders["x"].value = -0.2
    np.testing.assert_allclose(_xyz(w._target)[0], [-0.2, w.sliders["y"].value, w.sliders["z"].value])


def test_floor_grid_is_one_line_of_segments_on_the_floor_under_the_clip():
    clip = ref.read_bvh(CLIP)
    P = clip.joint_positions()
    player = vmo.MocapPlayer(clip.skeleton, P, clip.frame_time, floor=0.0)
    grid = _xyz(player._floor)
    breaks = np.isnan(grid).all(axis=1)
    points = grid[~breaks]
    assert breaks.sum() == 14 and len(points) == 28               # 7 lines each way, one NaN row after each
    np.testing.assert_allclose(points[:, 1], 0.0)
    lo, hi = P.reshape(-1, 3).min(0), P.reshape(-1, 3).max(0)
    for k in (0, 2):
        np.testing.assert_allclose([points[:, k].min(), points[:, k].max()], [lo[k], hi[k]])
    assert vmo.MocapPlayer(clip.skeleton, P, clip.frame_time)._floor is None


def test_cone_slider_re_solves_only_the_limited_chain():
    calls = []

    def solver(quats, bones, target, max_swing=None, iterations=0):
        calls.append("limited" if max_swing is not None else "free")
        return ref.dls_ik_3d(quats, bones, target, max_swing=max_swing, iterations=iterations)

    w = vmo.ChainIKWidget(solver=solver)
    assert calls == ["limited", "free"]
    free_before = w.free.copy()
    w.sliders["cone"].value = 20
    assert calls[2:] == ["limited"]
    np.testing.assert_array_equal(w.free, free_before)
    assert np.all(ref.swing_angle(w.limited, w.bones) <= np.radians(20) + 1e-9)
    w.sliders["y"].value = 0.45                                    # a new target: both chains move
    assert calls[3:] == ["limited", "free"]
    assert "free" in w._title.get_text()


# --------------------------------------------------------------------------- static figures (mocap_plots)


def test_trace_records_the_distance_before_each_step_and_every_state():
    newton = lambda x: (x + 2.0 / x) / 2.0                     # noqa: E731  x -> √2
    misses, states = vmp.trace(newton, 1.0, lambda x: abs(x * x - 2.0), 5)
    np.testing.assert_allclose(states[:3], [1.0, 1.5, 17 / 12])    # by hand
    np.testing.assert_allclose(misses[:3], [1.0, 0.25, 1 / 144])
    assert states.shape == (6,) and misses.shape == (5,)
    assert abs(states[-1] - np.sqrt(2)) < 1e-12
    q, bones = np.tile([1.0, 0.0, 0.0, 0.0], (2, 1)), np.array([[0.0, 1.0, 0.0], [0.0, 1.0, 0.0]])
    _, path = vmp.trace(lambda q: ref.dls_step(q, bones, [1.0, 1.0, 0.0]), q, lambda q: 0.0, 3)
    assert path.shape == (4, 2, 4)
    with pytest.raises(ValueError, match="iterations"):
        vmp.trace(newton, 1.0, abs, -1)


def test_chain_convergence_draws_both_panels_from_the_given_distances():
    near = {"a": np.array([0.4, 0.02, 0.0]), "b": np.array([0.4, 0.3, 0.2])}
    far = {"full steps": np.array([0.1, 0.04, 0.1]), "halving": np.array([0.1, 0.0, 0.0])}
    fig = vmp.plot_chain_convergence(near, far)
    left, right = fig.axes
    assert left.get_yscale() == "log" and right.get_yscale() == "symlog"
    assert left.get_title() == "reachable target" and right.get_title() == "target out of reach"
    assert [line.get_label() for line in left.lines] == ["a", "b"]
    np.testing.assert_allclose(left.lines[0].get_ydata(), [0.4, 0.02, 1e-12])   # a log axis has no 0
    np.testing.assert_allclose(right.lines[0].get_ydata(), far["full steps"])
    assert right.get_ylim()[0] == 0.0 and right.yaxis.get_transform().linthresh == 1e-3
    assert [t.get_text() for t in right.get_legend().get_texts()] == ["full steps", "halving"]
    with pytest.raises(ValueError, match="at least one"):
        vmp.plot_chain_convergence({}, far)


def test_plot_misses_draws_into_a_given_axes_and_rejects_bad_curves():
    fig, ax = plt.subplots()
    assert vmp.plot_misses({"Euler": [0.5, 0.8, 1e-20], "quat": [0.5, 0.3]}, title="two", ax=ax) is fig
    np.testing.assert_allclose(ax.lines[0].get_ydata(), [0.5, 0.8, 1e-16])
    assert ax.get_title() == "two" and ax.get_yscale() == "log" and ax.lines[1].get_marker() == "o"
    with pytest.raises(ValueError, match="1-D"):
        vmp.plot_misses({"flat": np.zeros((2, 2))})


def test_clip_curves_plot_each_quantity_against_time():
    seconds = np.arange(4) * 0.5
    curves = {"captured": [3.0, 4.0, 5.0, 6.0], "after IK": [0.0, 0.0, 1e-14, 0.0], "again": [1.0, 1, 1, 1]}
    fig = vmp.plot_clip_curves(seconds, curves, ylabel="cm", title="loop-closure error")
    ax = fig.axes[0]
    assert [line.get_linestyle() for line in ax.lines] == ["-", "--", "-"]
    for line, (label, values) in zip(ax.lines, curves.items(), strict=True):
        assert line.get_label() == label
        np.testing.assert_allclose(line.get_xdata(), seconds)
        np.testing.assert_allclose(line.get_ydata(), values)
    assert ax.get_title() == "loop-closure error" and ax.get_ylabel() == "cm"
    with pytest.raises(ValueError, match="3 values for 4 frames"):
        vmp.plot_clip_curves(seconds, {"short": [1.0, 2.0, 3.0]}, "cm", "x")
