"""Notebook 08's widgets (Agg backend): the player shows the chosen frame, the IK chain obeys its sliders."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")


import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import artanim_ref as ref  # noqa: E402
from artanim_ref.viz import mocap as vmo  # noqa: E402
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
    assert player.play.interval == 33 and player.play.max == clip.n_frames - 1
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
