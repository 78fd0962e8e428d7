"""BVH reading and writing: hand-written files with hand-derived poses, a round trip, and a peer library.

The peer is bvhtoolbox (MIT, PyPI), used only here as an oracle. Its world
positions come from its own per-joint affines (``get_affines``, built on
transforms3d's Euler matrices) composed down the tree as its
``bvh2csv.write_joint_positions`` does. Two of its defaults differ from ours and
differ from ours: it rounds matrix entries below 1e-8 to zero (``prune``; on
the shipped clip this moves no position by more than 1e-13), and it ignores
position channels on non-root joints (the shipped clip has them on its root
only). It also needs three rotation channels per joint.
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


def test_position_channels_on_a_non_root_joint_replace_its_offset(tmp_path):
    text = """HIERARCHY
ROOT r
{
  OFFSET 5 5 5
  CHANNELS 0
  JOINT slider
  {
    OFFSET 100 100 100
    CHANNELS 4 Zrotation Yposition Xposition Zposition
    End Site
    {
      OFFSET 1 0 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 1
0 1 2 3
90 0 0 0
"""
    m = ref.read_bvh(write(tmp_path, text))
    P = m.joint_positions()
    np.testing.assert_allclose(P[0], [[5, 5, 5], [7, 6, 8], [8, 6, 8]], atol=1e-12)
    np.testing.assert_allclose(P[1], [[5, 5, 5], [5, 5, 5], [5, 6, 5]], atol=1e-12)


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


def test_shipped_clip_has_tens_of_joints_and_hundreds_of_frames():
    m = ref.read_bvh(CLIP)
    assert m.skeleton.n_joints == 24 and m.n_frames == 455
    assert m.frame_time == pytest.approx(1 / 30, rel=1e-4)
    assert m.joint_positions().shape == (455, 24, 3)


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
