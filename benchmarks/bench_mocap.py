"""Whole-clip forward kinematics of the shipped motion capture: batched vs a per-frame loop vs a peer library.

Three ways to get every joint's world position on every frame of
``artanim_ref/data/cmu_02_01_walk.bvh`` (the CMU walk: 38 joints with End Sites, 344 frames):

* **batched** -- ``read_bvh(...).joint_positions()``: every joint's local
  transform for all frames at once, then one batched matrix product per depth
  of the tree (:mod:`artanim_ref.bvh`);
* **per-frame loop** -- the textbook loop: for every frame and every joint,
  build ``T(offset) @ R`` from the channel values with 4x4 numpy products and
  multiply by the parent's world transform;
* **bvhtoolbox** -- the peer library's own FK (PyPI, MIT): per joint, its
  ``get_affines`` over all frames, composed down the tree as its ``bvh2csv``
  does (parsing excluded, as for ours).

Run: ``.venv/bin/python benchmarks/bench_mocap.py [--repeat R]``. Goal: the clip
in under 50 ms and at least 50x the per-frame loop. Timings are the best of R
runs; on a shared machine run it more than once.
"""

from __future__ import annotations

import argparse
import math

import numpy as np
from bench_fk import best_time  # the same timing as the FK benchmark (benchmarks/ is on sys.path)

from artanim_ref.bvh import ROTATION_CHANNELS, SAMPLE_CAPTURE, read_bvh

CLIP = SAMPLE_CAPTURE


def _elemental(axis: str, a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    if axis == "x":
        return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])
    if axis == "y":
        return np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def fk_loop(motion) -> np.ndarray:
    """Per-frame, per-joint Python loop over the channel values (the baseline)."""
    sk = motion.skeleton
    F, J = motion.n_frames, sk.n_joints
    out = np.empty((F, J, 4, 4))
    starts = np.cumsum([0] + [len(c) for c in motion.channels])
    for f in range(F):
        row = motion.values[f]
        for j in range(J):
            L = np.eye(4)
            L[:3, 3] = sk.offsets[j]
            chans = motion.channels[j]
            if any(c.endswith("position") for c in chans):
                L[:3, 3] = 0.0
            for k, c in enumerate(chans):
                v = row[starts[j] + k]
                if c in ROTATION_CHANNELS:
                    L = L @ _elemental(c[0].lower(), math.radians(v))
                else:
                    L[" XYZ".index(c[0]) - 1, 3] = v
            p = sk.parents[j]
            out[f, j] = L if p < 0 else out[f, p] @ L
    return out[..., :3, 3]


def peer_fk(tree):
    """bvhtoolbox's own FK: its per-joint affines over all frames, composed down the tree."""
    from bvhtoolbox import bvhtransforms

    root = next(tree.root.filter("ROOT"))
    out = []

    def visit(joint, parent):
        if joint.value[0] == "End":
            local = np.tile(np.eye(4), (tree.nframes, 1, 1))
        else:
            chans = tree.joint_channels(joint.name)
            axes = "s" + "".join(c[:1] for c in chans if c[1:] == "rotation").lower()[::-1]
            local = bvhtransforms.get_affines(tree, joint.name, axes=axes)
        if joint != root:
            local[:, :3, 3] = [float(o) for o in joint["OFFSET"]]
            local = parent @ local
        out.append(local[:, :3, 3])
        for child in joint.children:
            if child.value and child.value[0] in ("JOINT", "End"):
                visit(child, local)

    visit(root, None)
    return np.stack(out, axis=1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()

    clip = read_bvh(CLIP)
    fast = clip.joint_positions()
    slow = fk_loop(clip)
    err = np.abs(fast - slow).max()
    if err > 1e-9 * np.abs(fast).max():
        raise SystemExit(f"batched and loop FK disagree by {err:.3g}")

    t_fast = best_time(clip.joint_positions, args.repeat)
    t_loop = best_time(lambda: fk_loop(clip), max(1, args.repeat // 3))
    print(f"{CLIP.name}: {clip.skeleton.n_joints} joints, {clip.n_frames} frames (best of {args.repeat})")
    print(f"  batched (artanim_ref.read_bvh(...).joint_positions()): {t_fast * 1e3:8.2f} ms"
          f"  (goal < 50 ms: {'met' if t_fast < 0.05 else 'NOT met'})")
    print(f"  per-frame, per-joint loop:                             {t_loop * 1e3:8.2f} ms"
          f"  -> batched is {t_loop / t_fast:6.1f}x faster (goal >= 50x)")
    try:
        from bvhtoolbox import BvhTree
    except ImportError:
        print("  bvhtoolbox not installed: peer comparison skipped")
        return
    tree = BvhTree(CLIP.read_text())
    peer = peer_fk(tree)
    if peer.shape != fast.shape:
        raise SystemExit(f"the peer returned {peer.shape}, expected {fast.shape}")
    t_peer = best_time(lambda: peer_fk(tree), max(1, args.repeat // 3))
    print(f"  bvhtoolbox 0.1.3's own FK:                             {t_peer * 1e3:8.2f} ms"
          f"  -> batched is {t_peer / t_fast:6.1f}x faster")


if __name__ == "__main__":
    main()
