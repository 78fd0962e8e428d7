"""Forward kinematics speed: 10,000 frames of the humanoid, vectorized vs a per-frame loop.

The baseline is the straightforward implementation: for every frame and every
joint, build the joint's 4x4 local transform from its offset and elemental
rotations with numpy, and multiply it by its parent's world transform.
:func:`artanim_ref.skeleton.forward_kinematics` instead works on all frames at
once: each matrix entry is a (joints, frames) array, and there is one batched product per depth of the tree.

Run: ``.venv/bin/python benchmarks/bench_fk.py [--frames N] [--repeat R]``
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from artanim_ref.skeleton import forward_kinematics
from artanim_ref.skeletons import humanoid


def _elemental(axis: str, a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    if axis == "x":
        return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])
    if axis == "y":
        return np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def fk_loop(skeleton, angles, root_translation):
    """Per-frame, per-joint Python loop with 4x4 numpy products (the baseline)."""
    n_frames = angles.shape[0]
    out = np.empty((n_frames, skeleton.n_joints, 4, 4))
    for f in range(n_frames):
        for j in range(skeleton.n_joints):
            L = np.eye(4)
            L[:3, 3] = skeleton.offsets[j]
            if j == 0:
                L[:3, 3] += root_translation[f]
            sl = skeleton.dof_slices[j]
            for axis, a in zip(skeleton.dofs[j], angles[f, sl], strict=True):
                L = L @ _elemental(axis, a)
            p = skeleton.parents[j]
            out[f, j] = L if p < 0 else out[f, p] @ L
    return out


def best_time(fn, repeat: int) -> float:
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=10_000)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()

    skel = humanoid()
    rng = np.random.default_rng(0)
    angles = rng.uniform(-np.pi, np.pi, size=(args.frames, skel.n_dofs))
    root = rng.normal(size=(args.frames, 3))

    fast = forward_kinematics(skel, angles, root)
    slow = fk_loop(skel, angles, root)
    err = np.abs(fast - slow).max()
    if err > 1e-9:
        raise SystemExit(f"vectorized and loop FK disagree by {err:.3g}")

    t_fast = best_time(lambda: forward_kinematics(skel, angles, root), args.repeat)
    t_slow = best_time(lambda: fk_loop(skel, angles, root), max(1, args.repeat // 3))
    print(f"humanoid: {skel.n_joints} joints, {skel.n_dofs} DOFs, {args.frames} frames "
          f"(best of {args.repeat})")
    print(f"forward_kinematics (vectorized): {t_fast * 1e3:8.1f} ms")
    print(f"per-frame Python loop          : {t_slow * 1e3:8.1f} ms")
    print(f"speed-up                       : {t_slow / t_fast:8.1f}x  (goal >= 50x)")


if __name__ == "__main__":
    main()
