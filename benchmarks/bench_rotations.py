"""Time artanim_ref's rotation core against scipy's ``Rotation`` on the same arrays.

Usage::

    python benchmarks/bench_rotations.py [--n 1000000] [--repeat 5]

Both sides go from the same numpy arrays to numpy arrays, in one process, and
each operation's time is the best of ``--repeat`` runs (wall clock, or this
process's CPU time with ``--clock cpu``, which a busy machine disturbs less). scipy's
time therefore *includes* building the ``Rotation`` objects from the input
arrays and converting the result back (``from_quat``/``from_matrix``/
``from_euler`` ... ``as_quat``/``as_matrix``/``as_euler``), just as ours includes
its input validation: that is the work a caller holding arrays pays on either
side. The column "scipy core" shows scipy with the ``Rotation`` objects built
beforehand, for reference; the ratio uses the array-to-array time.

Pairs compared (scipy is scalar-last by default, so ``scalar_first=True``):

==================  =================================================================
ours                scipy
==================  =================================================================
quat_mul(p, q)      (from_quat(p) * from_quat(q)).as_quat()
quat_rotate(q, v)   from_quat(q).apply(v)
quat_to_matrix(q)   from_quat(q).as_matrix()
matrix_to_quat(R)   from_matrix(R).as_quat()
euler_to_matrix     from_euler("XYZ", a).as_matrix()   (scipy's upper case = intrinsic,
  (a, "xyz")                                            our default)
matrix_to_euler     from_matrix(R).as_euler("XYZ")
  (R, "xyz")
slerp(q0, q1, t)    r0 * from_rotvec((r0.inv() * r1).as_rotvec() * t), element-wise
                    (scipy's ``Slerp`` interpolates one sequence of key rotations, not
                    a million independent pairs)
==================  =================================================================

Before timing, each pair's outputs are checked to agree (quaternions up to
sign), so both sides compute the same thing.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np
from scipy.spatial.transform import Rotation

import artanim_ref as ref

try:
    from artanim_ref import euler_to_matrix, matrix_to_euler
except ImportError:  # the Euler module may not be exported yet
    try:
        from artanim_ref.euler import euler_to_matrix, matrix_to_euler
    except ImportError:
        euler_to_matrix = matrix_to_euler = None


CLOCKS = {"wall": time.perf_counter, "cpu": time.process_time}


def best_times(fns, repeat: int, clock=time.perf_counter) -> list[float]:
    """Best time of ``repeat`` calls of each of ``fns``, in milliseconds.

    The functions take turns within each round, so a busy machine slows all of
    them alike rather than whichever happened to run during the busy spell.
    """
    best = [np.inf] * len(fns)
    for _ in range(repeat):
        for k, fn in enumerate(fns):
            start = clock()
            fn()
            best[k] = min(best[k], clock() - start)
    return [b * 1e3 for b in best]


def same_up_to_sign(a, b, atol=1e-9) -> bool:
    return bool(np.all(np.minimum(np.abs(a - b).max(axis=-1), np.abs(a + b).max(axis=-1)) <= atol))


def make_inputs(n: int, seed: int = 0) -> dict:
    rng = np.random.default_rng(seed)

    def unit(k):
        q = rng.normal(size=(k, 4))
        return q / np.linalg.norm(q, axis=-1, keepdims=True)

    q0, q1 = unit(n), unit(n)
    return {
        "q0": q0,
        "q1": q1,
        "v": rng.normal(size=(n, 3)),
        "R": Rotation.from_quat(q0, scalar_first=True).as_matrix(),
        "angles": rng.uniform(-np.pi / 2, np.pi / 2, size=(n, 3)),
        "t": rng.uniform(0.0, 1.0, size=n),
    }


def operations(x: dict):
    """(name, ours, scipy array-to-array, scipy core, outputs-agree check)."""
    q0, q1, v, R, a, t = x["q0"], x["q1"], x["v"], x["R"], x["angles"], x["t"]
    r0 = Rotation.from_quat(q0, scalar_first=True)
    r1 = Rotation.from_quat(q1, scalar_first=True)
    rR = Rotation.from_matrix(R)

    def scipy_slerp(q0, q1, t):
        s0 = Rotation.from_quat(q0, scalar_first=True)
        s1 = Rotation.from_quat(q1, scalar_first=True)
        return (s0 * Rotation.from_rotvec((s0.inv() * s1).as_rotvec() * t[:, None])).as_quat(scalar_first=True)

    ops = [
        (
            "quat_mul",
            lambda: ref.quat_mul(q0, q1),
            lambda: (Rotation.from_quat(q0, scalar_first=True) * Rotation.from_quat(q1, scalar_first=True)).as_quat(
                scalar_first=True
            ),
            lambda: r0 * r1,
            same_up_to_sign,
        ),
        (
            "quat_rotate",
            lambda: ref.quat_rotate(q0, v),
            lambda: Rotation.from_quat(q0, scalar_first=True).apply(v),
            lambda: r0.apply(v),
            lambda a, b: np.allclose(a, b, rtol=0, atol=1e-9),
        ),
        (
            "quat_to_matrix",
            lambda: ref.quat_to_matrix(q0),
            lambda: Rotation.from_quat(q0, scalar_first=True).as_matrix(),
            lambda: r0.as_matrix(),
            lambda a, b: np.allclose(a, b, rtol=0, atol=1e-9),
        ),
        (
            "matrix_to_quat",
            lambda: ref.matrix_to_quat(R),
            lambda: Rotation.from_matrix(R).as_quat(scalar_first=True),
            lambda: Rotation.from_matrix(R),
            same_up_to_sign,
        ),
    ]
    if euler_to_matrix is not None:
        ops += [
            (
                "euler_to_matrix xyz",
                lambda: euler_to_matrix(a, "xyz"),
                lambda: Rotation.from_euler("XYZ", a).as_matrix(),
                lambda: Rotation.from_euler("XYZ", a),
                lambda a, b: np.allclose(a, b, rtol=0, atol=1e-9),
            ),
            (
                "matrix_to_euler xyz",
                lambda: matrix_to_euler(R, "xyz"),
                lambda: Rotation.from_matrix(R).as_euler("XYZ"),
                lambda: rR.as_euler("XYZ"),
                lambda a, b: np.allclose(a, b, rtol=0, atol=1e-7),
            ),
        ]
    ops.append(
        (
            "slerp",
            lambda: ref.slerp(q0, q1, t),
            lambda: scipy_slerp(q0, q1, t),
            lambda: r0 * Rotation.from_rotvec((r0.inv() * r1).as_rotvec() * t[:, None]),
            same_up_to_sign,
        )
    )
    return ops


def print_environment():
    import scipy

    versions = f"python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}"
    print(f"{versions}, {platform.machine()}, {os.cpu_count()} CPUs")
    try:
        from threadpoolctl import threadpool_info
    except ImportError:
        print("threadpoolctl not installed (thread pools not reported)")
    else:
        for pool in threadpool_info():
            print(f"  {pool.get('internal_api')}: {pool.get('num_threads')} threads ({pool.get('filepath')})")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", type=int, default=1_000_000, help="batch size (default 1e6)")
    parser.add_argument("--repeat", type=int, default=5, help="runs per operation; the best is kept (default 5)")
    parser.add_argument(
        "--clock",
        choices=sorted(CLOCKS),
        default="wall",
        help="wall (default) or cpu: this process's CPU time, steadier on a shared machine",
    )
    args = parser.parse_args(argv)

    print_environment()
    if euler_to_matrix is None:
        print("artanim_ref has no euler_to_matrix/matrix_to_euler yet: Euler rows skipped")
    x = make_inputs(args.n)
    print(f"batch of {args.n} elements, best of {args.repeat} runs, {args.clock} time")
    print("scipy column: arrays in -> arrays out (construction and conversion included)")
    print()
    header = f"{'operation':<22}{'ours ms':>10}{'scipy ms':>10}{'ours/scipy':>12}{'scipy core ms':>15}"
    print(header)
    print("-" * len(header))
    ratios = []
    for name, ours, theirs, core, agree in operations(x):
        if not agree(ours(), theirs()):
            print(f"{name:<22}  outputs disagree with scipy: not timed")
            ratios.append(np.inf)
            continue
        t_ours, t_scipy, t_core = best_times([ours, theirs, core], args.repeat, CLOCKS[args.clock])
        ratios.append(t_ours / t_scipy)
        print(f"{name:<22}{t_ours:>10.1f}{t_scipy:>10.1f}{t_ours / t_scipy:>12.2f}{t_core:>15.1f}")
    print()
    ok = all(r <= 1.0 for r in ratios)
    print(f"every ratio <= 1 (no operation slower than scipy): {'yes' if ok else 'no'} (max {max(ratios):.2f})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
