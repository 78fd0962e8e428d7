"""BVH reading and writing: hand-written files with hand-derived poses, a round trip, and two peer libraries.

The peers (both MIT, PyPI) are used only here as oracles.

* bvhtoolbox: its world positions come from its own per-joint affines
  (``get_affines``, built on transforms3d's Euler matrices) composed down the
  tree as its ``bvh2csv.write_joint_positions`` does. Two of its defaults differ
  from ours: it rounds matrix entries below 1e-8 to zero (``prune``; on the
  shipped clip this moves no position by more than 1e-12), and it ignores
  position channels on non-root joints (our ``position_channels="ignore"``).
  It also needs three rotation channels per joint.
* bvhio: its joints' world positions (``PositionWorld`` after ``loadPose``),
  computed in single precision with glm; it reads non-root position channels
  as replacing their components of the offset (our ``"replace"``). It has no
  End Sites in its hierarchy.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import artanim_ref as ref
from artanim_ref.bvh import Motion, channel_rotation

ROOT = Path(__file__).resolve().parents[1]
CLIP = ref.SAMPLE_CAPTURE


def write(tmp_path, text, name="t.bvh"):
    path = tmp_path / name
    path.write_text(text)
    return path


ONE_JOINT = """HIERARCHY
ROOT only
{
  OFFSET 1 2 3
  CHANNELS 3 Xrotation Yrotation Zrotation
}
MOTION
Frames: 2
Frame Time: 0.04
0 0 0
90 0 0
"""

ARM = """HIERARCHY
ROOT base
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Yrotation Zrotation Xrotation
  JOINT elbow
  {
    OFFSET 1 0 0
    CHANNELS 2 Zrotation Xrotation
    End Site
    {
      OFFSET 1 0 0
    }
  }
}
MOTION
Frames: 1
Frame Time: 0.0333333
10 20 30 0 90 0 -90 0
"""


# --------------------------------------------------------------------------- hand-derived cases


def test_one_joint_names_offsets_and_rotations(tmp_path):
    m = ref.read_bvh(write(tmp_path, ONE_JOINT))
    assert m.skeleton.names == ("only",)
    assert m.frame_time == 0.04
    assert m.skeleton.dofs == ("xyz",)
    np.testing.assert_allclose(m.joint_positions(), [[[1, 2, 3]], [[1, 2, 3]]])
    W = m.world_transforms()
    np.testing.assert_allclose(W[1, 0, :3, :3], ref.rot_x(np.pi / 2), atol=1e-15)


def test_arm_positions_by_hand(tmp_path):
    """Root at (10, 20, 30) turned 90° about z (its Yrotation, Xrotation are 0): elbow at +y.

    The elbow's channels are Zrotation=-90 then Xrotation=0: Rz(-90°) undoes the root's turn,
    so the end site lies another unit along world +x from the elbow.
    """
    m = ref.read_bvh(write(tmp_path, ARM))
    assert m.skeleton.names == ("base", "elbow", "elbow_end")
    assert m.skeleton.dofs == ("yzx", "zx", "")
    assert m.end_sites == (False, False, True)
    np.testing.assert_allclose(m.joint_positions()[0], [[10, 20, 30], [10, 21, 30], [11, 21, 30]], atol=1e-12)


@pytest.mark.parametrize("order", ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"])
def test_channel_order_is_the_intrinsic_product_in_listed_order(order, tmp_path):
    angles = np.array([17.0, -33.0, 71.0])
    chans = " ".join(f"{a}rotation" for a in order)
    text = (f"HIERARCHY\nROOT r\n{{\n  OFFSET 0 0 0\n  CHANNELS 3 {chans}\n  End Site\n  {{\n"
            f"    OFFSET 0.3 -0.5 0.7\n  }}\n}}\nMOTION\nFrames: 1\nFrame Time: 0.1\n"
            + " ".join(map(str, angles)) + "\n")
    m = ref.read_bvh(write(tmp_path, text))
    R = np.eye(3)
    for axis, a in zip(order.lower(), np.radians(angles), strict=True):   # product in listed order
        R = R @ ref.rot_axis(axis, a)
    np.testing.assert_allclose(m.world_transforms()[0, 0, :3, :3], R, atol=1e-14)
    np.testing.assert_allclose(m.joint_positions()[0, 1], R @ [0.3, -0.5, 0.7], atol=1e-14)
    np.testing.assert_allclose(channel_rotation([f"{a}rotation" for a in order], angles), R, atol=1e-14)


def test_scipy_agrees_on_channel_order():
    """BVH's ZXY is scipy's intrinsic 'ZXY' (upper case = intrinsic)."""
    from scipy.spatial.transform import Rotation

    deg = np.array([[10.0, 50.0, -80.0], [170.0, -89.0, 3.0]])
    R = channel_rotation(["Zrotation", "Xrotation", "Yrotation"], deg)
    np.testing.assert_allclose(R, Rotation.from_euler("ZXY", deg, degrees=True).as_matrix(), atol=1e-14)


SLIDER = """HIERARCHY
ROOT r
{
  OFFSET 5 5 5
  CHANNELS 0
  JOINT slider
  {
    OFFSET 100 100 100
    CHANNELS 4 Zrotation Yposition Xposition Zposition
    JOINT part
    {
      OFFSET 1 2 3
      CHANNELS 2 Yposition Xrotation
      End Site
      {
        OFFSET 1 0 0
      }
    }
  }
}
MOTION
Frames: 2
Frame Time: 1
0 1 2 3 7 0
90 0 0 0 -4 30
"""

# World positions of r, slider, part, part_end worked out by hand for each reading of the position channels.
# Frame 0 has no rotation: positions are sums of translations. slider's channels are (Z=0°, y=1, x=2, z=3) and
# part's (y=7, X=0°). Frame 1: slider turns 90° about z (x -> y, y -> -x) with its channels (y=0, x=0, z=0);
# part has y=-4 and turns 30° about x, which leaves its End Site (1, 0, 0) along part's x, i.e. world +y.
SLIDER_BY_HAND = {
    # each channel replaces its component of the offset: slider t = (2, 1, 3); part t = (1, 7, 3)
    "replace": [[[5, 5, 5], [7, 6, 8], [8, 13, 11], [9, 13, 11]],
                #  slider t = (0, 0, 0); part t = (1, -4, 3), turned by Rz(90°): (4, 1, 3) from the slider
                [[5, 5, 5], [5, 5, 5], [9, 6, 8], [9, 7, 8]]],
    # added to the offset: slider t = (102, 101, 103); part t = (1, 9, 3)
    "add": [[[5, 5, 5], [107, 106, 108], [108, 115, 111], [109, 115, 111]],
            #  slider t = (100, 100, 100); part t = (1, -2, 3) -> (2, 1, 3) from the slider
            [[5, 5, 5], [105, 105, 105], [107, 106, 108], [107, 107, 108]]],
    # the offsets alone: slider t = (100, 100, 100), part t = (1, 2, 3)
    "ignore": [[[5, 5, 5], [105, 105, 105], [106, 107, 108], [107, 107, 108]],
               #  part t = (1, 2, 3) -> (-2, 1, 3) from the slider
               [[5, 5, 5], [105, 105, 105], [103, 106, 108], [103, 107, 108]]],
}


@pytest.mark.parametrize("mode", sorted(SLIDER_BY_HAND))
def test_position_channels_on_non_root_joints_each_reading_by_hand(tmp_path, mode):
    m = ref.read_bvh(write(tmp_path, SLIDER), position_channels=mode)
    assert m.position_channels == mode and m.skeleton.names == ("r", "slider", "part", "part_end")
    np.testing.assert_allclose(m.joint_positions(), SLIDER_BY_HAND[mode], atol=1e-12)
    np.testing.assert_allclose(m.world_transforms(compose=ref.world_transforms), m.world_transforms(), atol=1e-12)
    assert m.with_values(m.values).position_channels == mode


def test_the_root_position_channels_replace_their_components_in_every_reading(tmp_path):
    text = ("HIERARCHY\nROOT r\n{\n  OFFSET 1 90 2\n  CHANNELS 3 Xposition Zposition Yrotation\n  End Site\n"
            "  {\n    OFFSET 0 0 1\n  }\n}\nMOTION\nFrames: 1\nFrame Time: 1\n10 20 90\n")
    for mode in ("replace", "add", "ignore"):                    # x, z from the channels, y kept from the OFFSET
        P = ref.read_bvh(write(tmp_path, text), position_channels=mode).joint_positions()[0]
        np.testing.assert_allclose(P, [[10, 90, 20], [11, 90, 20]], atol=1e-12)   # Ry(90°) turns +z into +x


def test_an_unknown_position_channels_reading_is_refused(tmp_path):
    with pytest.raises(ValueError, match="'replace', 'add', 'ignore'"):
        ref.read_bvh(write(tmp_path, SLIDER), position_channels="offset")


def test_bvhio_reads_non_root_position_channels_as_replace(tmp_path):
    """The peer on the hand-written file, and on a random one with position channels on every joint."""
    bvhio = pytest.importorskip("bvhio")
    rng = np.random.default_rng(11)
    chans = "CHANNELS 6 Zposition Xrotation Xposition Yrotation Yposition Zrotation"
    rows = "\n".join(" ".join(f"{v:.4f}" for v in row) for row in rng.uniform(-60, 60, (4, 18)))
    random_file = (f"HIERARCHY\nROOT a\n{{\n  OFFSET 1 2 3\n  {chans}\n  JOINT b\n  {{\n    OFFSET 4 -5 6\n"
                   f"    {chans}\n    JOINT c\n    {{\n      OFFSET -1 3 2\n      {chans}\n      End Site\n"
                   f"      {{\n        OFFSET 0 1 0\n      }}\n    }}\n  }}\n}}\nMOTION\nFrames: 4\n"
                   f"Frame Time: 0.1\n{rows}\n")
    for name, text in [("slider.bvh", SLIDER), ("random.bvh", random_file)]:
        path = write(tmp_path, text, name)
        ours = ref.read_bvh(path, position_channels="replace")
        P = ours.joint_positions()
        root = bvhio.readAsHierarchy(str(path))
        for f in range(ours.n_frames):
            root.loadPose(f)
            for joint, _, _ in root.layout():
                peer = np.array(joint.PositionWorld, dtype=float)
                np.testing.assert_allclose(P[f, ours.skeleton.index(joint.Name)], peer, atol=2e-4,
                                           err_msg=f"{name}, frame {f}, joint {joint.Name}")


def test_scaled_multiplies_every_length_and_keeps_the_angles(tmp_path):
    m = ref.read_bvh(write(tmp_path, SLIDER), position_channels="add")
    big = m.scaled(2.5)
    np.testing.assert_allclose(big.joint_positions(), 2.5 * np.array(SLIDER_BY_HAND["add"]), atol=1e-12)
    np.testing.assert_array_equal(big.angles(), m.angles())
    assert big.position_channels == "add"
    with pytest.raises(ValueError, match="positive"):
        m.scaled(0.0)


def test_zero_frames(tmp_path):
    text = ARM.replace("Frames: 1", "Frames: 0").replace("10 20 30 0 90 0 -90 0\n", "")
    m = ref.read_bvh(write(tmp_path, text))
    assert m.n_frames == 0
    assert m.joint_positions().shape == (0, 3, 3)
    out = tmp_path / "out.bvh"
    ref.write_bvh(m, out)
    assert ref.read_bvh(out).n_frames == 0


def test_tabs_blank_lines_and_windows_line_ends(tmp_path):
    text = ARM.replace("  ", "\t").replace("\n", "\r\n").replace("MOTION", "\r\nMOTION")
    m = ref.read_bvh(write(tmp_path, text))
    np.testing.assert_allclose(m.joint_positions()[0, 2], [11, 21, 30], atol=1e-12)


# --------------------------------------------------------------------------- bad files name the line


@pytest.mark.parametrize("old, new, line, words", [
    ("HIERARCHY", "HIERARCHIE", 1, "starts with HIERARCHY"),
    ("OFFSET 1 0 0\n    CHANNELS", "OFFSET 1 0\n    CHANNELS", 8, "3 numbers"),
    ("CHANNELS 2 Zrotation", "CHANNELS 3 Zrotation", 9, "announces 3 channels"),
    ("2 Zrotation Xrotation", "2 Zrotation Wrotation", 9, "unknown channel 'Wrotation'"),
    ("Frames: 1", "Frames: 2", 19, "announces 2 frames but has only 1"),
    ("10 20 30 0 90 0 -90 0", "10 20 30 0 90 0 -90", 19, "needs 8 numbers, found 7"),
    ("10 20 30 0 90 0 -90 0", "10 20 30 0 90 zero -90 0", 19, "not a number"),
    ("Frame Time: 0.0333333", "Frame Time: 0", 18, "positive"),
    ("  JOINT elbow", "  JOINT base", 6, "used twice"),
    ("    End Site", "    Joint x", 10, "expected JOINT, End Site"),
])
def test_bad_files_name_the_line(tmp_path, old, new, line, words):
    assert old in ARM
    path = write(tmp_path, ARM.replace(old, new, 1))
    with pytest.raises(ValueError) as info:
        ref.read_bvh(path)
    assert f"t.bvh, line {line}:" in str(info.value)
    assert words in str(info.value)


def test_truncated_file_and_second_root(tmp_path):
    with pytest.raises(ValueError, match="ends too early"):
        ref.read_bvh(write(tmp_path, ARM.split("MOTION")[0][:-3]))
    two = ARM.replace("MOTION", "ROOT other\n{\n  OFFSET 0 0 0\n}\nMOTION")
    with pytest.raises(ValueError, match=r"line 16: a second ROOT"):
        ref.read_bvh(write(tmp_path, two))
    extra = ARM + "1 2 3 4 5 6 7 8\n"
    with pytest.raises(ValueError, match=r"line 20: more frame lines"):
        ref.read_bvh(write(tmp_path, extra))


def test_motion_rejects_inconsistent_values():
    sk = ref.Skeleton(["r"], [-1], [[0, 0, 0]], ["z"])
    with pytest.raises(ValueError, match="shape"):
        Motion(sk, (("Zrotation",),), np.zeros((3, 2)), 0.1, (False,))
    with pytest.raises(ValueError, match="finite"):
        Motion(sk, (("Zrotation",),), np.array([[np.nan]]), 0.1, (False,))
    with pytest.raises(ValueError, match="frame_time"):
        Motion(sk, (("Zrotation",),), np.zeros((1, 1)), 0.0, (False,))
    with pytest.raises(ValueError, match="write_bvh writes a Motion"):
        ref.write_bvh("not a motion", "x.bvh")


# --------------------------------------------------------------------------- round trip


def test_round_trip_is_exact(tmp_path):
    m = ref.read_bvh(CLIP)
    rng = np.random.default_rng(3)
    edited = m.with_values(m.values + rng.normal(scale=1e-3, size=m.values.shape))
    out = tmp_path / "again.bvh"
    ref.write_bvh(edited, out)
    back = ref.read_bvh(out)
    assert back.skeleton == edited.skeleton
    assert back.channels == edited.channels and back.end_sites == edited.end_sites
    assert back.frame_time == edited.frame_time
    np.testing.assert_array_equal(back.values, edited.values)


def test_world_transforms_accepts_a_students_compose():
    m = ref.read_bvh(CLIP)
    np.testing.assert_allclose(m.world_transforms(compose=ref.world_transforms), m.world_transforms(), atol=1e-9)


# --------------------------------------------------------------------------- the shipped clip and a peer library


def test_shipped_clip_is_the_cmu_walk():
    m = ref.read_bvh(CLIP)
    assert CLIP.name == "cmu_02_01_walk.bvh"
    assert m.skeleton.n_joints == 38 and sum(m.end_sites) == 7 and m.n_frames == 344
    assert m.frame_time == pytest.approx(1 / 120, rel=1e-4)
    assert m.joint_positions().shape == (344, 38, 3)
    assert set(m.skeleton.dofs) == {"zyx", ""}
    data = CLIP.read_bytes()
    assert b"HIERARCHY\r\nROOT Hips\n{\r\n" in data                                # its mixed line endings, kept


def test_the_clip_in_centimetres_has_a_persons_proportions():
    """CMU's factor (2.54 / 0.45 cm per unit, its FAQ): thigh and shin about 42 cm, a walk of about 1.2 m/s."""
    assert ref.CMU_UNIT_CM == pytest.approx((1.0 / 0.45) * 2.54 / 100.0 * 100.0, rel=1e-15)
    cm = ref.read_bvh(CLIP).scaled(ref.CMU_UNIT_CM)
    sk = cm.skeleton
    thigh, shin = (np.linalg.norm(sk.offsets[sk.index(n)]) for n in ("LeftLeg", "LeftFoot"))
    assert 40 < thigh < 46 and 38 < shin < 44
    P = cm.joint_positions()[1:]                                     # frame 0 is the conversion's T-pose
    speed = np.linalg.norm((P[-1, 0] - P[0, 0])[[0, 2]]) / ((len(P) - 1) * cm.frame_time)
    assert 100 < speed < 140                                         # cm/s


def peer_world_positions(path):
    """World positions of every joint and End Site from bvhtoolbox, in its traversal order, with names."""
    bvhtoolbox = pytest.importorskip("bvhtoolbox")
    from bvhtoolbox import bvhtransforms

    tree = bvhtoolbox.BvhTree(Path(path).read_text())
    root = next(tree.root.filter("ROOT"))
    names, positions = [], []

    def visit(joint, parent_world, name):
        if joint.value[0] == "End":
            local = np.tile(np.eye(4), (tree.nframes, 1, 1))
        else:
            channels = tree.joint_channels(joint.name)
            axes = "s" + "".join(c[:1] for c in channels if c[1:] == "rotation").lower()[::-1]
            local = bvhtransforms.get_affines(tree, joint.name, axes=axes)
        if joint != root:
            local[:, :3, 3] = [float(o) for o in joint["OFFSET"]]
            local = parent_world @ local
        names.append(name)
        positions.append(local[:, :3, 3])
        for child in joint.children:
            if child.value and child.value[0] == "JOINT":
                visit(child, local, child.name)
            elif child.value and child.value[0] == "End":
                visit(child, local, f"{joint.name}_end")

    visit(root, None, root.name)
    return names, np.stack(positions, axis=1)


def test_joint_positions_equal_the_peer_library_on_every_frame():
    m = ref.read_bvh(CLIP)
    names, peer = peer_world_positions(CLIP)
    assert sorted(names) == sorted(m.skeleton.names)
    ours = m.joint_positions()[:, [m.skeleton.index(n) for n in names]]
    scale = np.abs(peer).max()
    err = np.abs(ours - peer).max()
    assert err <= 1e-9 * scale, f"largest difference {err:.3g} for coordinates up to {scale:.3g}"


def test_peer_library_agrees_on_every_channel_order(tmp_path):
    """The clip has only ZXY joints: compare the peer on a two-joint file for each of the 6 orders."""
    rng = np.random.default_rng(5)
    for order in ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]:
        chans = " ".join(f"{a}rotation" for a in order)
        rows = "\n".join(" ".join(f"{v:.6f}" for v in row) for row in
                         np.hstack([rng.uniform(-50, 50, (5, 3)), rng.uniform(-180, 180, (5, 6))]))
        text = (f"HIERARCHY\nROOT r\n{{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition {chans}\n"
                f"  JOINT b\n  {{\n    OFFSET 1 2 3\n    CHANNELS 3 {chans}\n    End Site\n    {{\n"
                f"      OFFSET 0 -4 1\n    }}\n  }}\n}}\nMOTION\nFrames: 5\nFrame Time: 0.1\n{rows}\n")
        path = write(tmp_path, text, f"{order}.bvh")
        names, peer = peer_world_positions(path)
        m = ref.read_bvh(path)
        ours = m.joint_positions()[:, [m.skeleton.index(n) for n in names]]
        assert np.abs(ours - peer).max() <= 1e-9 * np.abs(peer).max(), order
