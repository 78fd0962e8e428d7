"""What one slider move of notebook 08's widgets costs in the kernel: now against a named baseline.

A slider move in the browser (tests/browser) is timed from the key press to the
redrawn canvas. In the kernel that move is: the widget's ``update`` (for
:class:`~artanim_ref.viz.mocap.ChainIKWidget`, two IK solves), then ipympl's
draw request, an Agg render of the figure and its PNG. This benchmark times
the kernel's part with the Agg backend, per move, the way the browser test moves
the sliders (one arrow-key step, each slider in turn):

* **update** -- the slider's value set, with the canvas's ``draw_idle`` a no-op;
* **render** -- ``fig.canvas.draw()`` (the Agg render ipympl asks for) plus the PNG of the rendered
  buffer, encoded as ipympl does (Pillow), without drawing again.

The baseline is ``artanim_ref/viz/mocap.py`` at commit ``79e1b34`` (main before
this change), read with ``git show`` and run against today's package; without
git (or that commit) only the current figures are printed.

Run: ``.venv/bin/python benchmarks/bench_mocap_widgets.py [--moves M] [--repeat R]``.
Figures are the median over M moves, best of R runs; on a shared machine run it
more than once. The goal (tests/browser) is under 150 ms from key press to
redrawn canvas, browser and messages included.
"""

from __future__ import annotations

import argparse
import io
import statistics
import subprocess
import time
import types
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402

import artanim_ref as ref  # noqa: E402
from artanim_ref.viz import mocap as current  # noqa: E402

BASELINE = "79e1b34"
REPO = Path(__file__).resolve().parents[1]


def baseline_module():
    """``artanim_ref.viz.mocap`` as it was at :data:`BASELINE`, or None when git cannot show it."""
    try:
        source = subprocess.run(["git", "show", f"{BASELINE}:artanim_ref/viz/mocap.py"], cwd=REPO,
                                capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    module = types.ModuleType("mocap_baseline")
    exec(compile(source, f"{BASELINE}:artanim_ref/viz/mocap.py", "exec"), module.__dict__)
    return module


def _moves(widget, sliders: list, steps: dict, moves: int) -> tuple[list[float], list[float]]:
    """Move ``sliders`` in turn by one step each; the update and render time of every move (ms)."""
    canvas = widget.fig.canvas
    draw_idle = canvas.draw_idle
    canvas.draw_idle = lambda: None
    updates, renders = [], []
    try:
        for k in range(moves):
            slider = sliders[k % len(sliders)]
            step = steps[slider]
            value = slider.value + step
            if value > slider.max:
                steps[slider] = -step
                value = slider.value - step
            t0 = time.perf_counter()
            slider.value = value
            t1 = time.perf_counter()
            canvas.draw()
            Image.fromarray(np.asarray(canvas.buffer_rgba())).save(io.BytesIO(), format="png")
            t2 = time.perf_counter()
            updates.append(1e3 * (t1 - t0))
            renders.append(1e3 * (t2 - t1))
    finally:
        canvas.draw_idle = draw_idle
    return updates, renders


def measure(module, moves: int) -> dict:
    """Median update and render times (ms) of one move, per widget of notebook 08."""
    clip = ref.read_bvh(ref.SAMPLE_CAPTURE).scaled(ref.CMU_UNIT_CM)     # centimetres, as in notebook 08
    P = clip.joint_positions()
    player = module.MocapPlayer(clip.skeleton, P, clip.frame_time, ghost=P - 4.0, floor=0.0, frame=150)
    chain = module.ChainIKWidget(bones=[[0, 0.3, 0], [0, 0.25, 0], [0, 0.2, 0], [0, 0.15, 0]],
                                 target=[0.35, 0.5, 0.2], max_swing_deg=35)
    rows = {}
    for name, widget, sliders in [("MocapPlayer (frame)", player, [player.slider]),
                                  ("ChainIKWidget (x, y, z, cone in turn)", chain, list(chain.sliders.values()))]:
        updates, renders = _moves(widget, sliders, {s: s.step for s in sliders}, moves)
        rows[name] = (statistics.median(updates), statistics.median(renders))
        plt.close(widget.fig)
    return rows


def best_of(module, moves: int, repeat: int) -> dict:
    runs = [measure(module, moves) for _ in range(repeat)]
    return {name: tuple(min(run[name][i] for run in runs) for i in range(2)) for name in runs[0]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--moves", type=int, default=20)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()

    now = best_of(current, args.moves, args.repeat)
    old = baseline_module()
    before = best_of(old, args.moves, args.repeat) if old is not None else None
    print(f"one slider move in the kernel (median of {args.moves} moves, best of {args.repeat} runs), ms")
    print(f"{'widget':40s}{'':>10s}{'update':>9s}{'render':>9s}{'total':>9s}")
    for name, (update, render) in now.items():
        if before is not None:
            b_update, b_render = before[name]
            print(f"{name:40s}{'main ' + BASELINE:>10s}{b_update:9.1f}{b_render:9.1f}{b_update + b_render:9.1f}")
        print(f"{'':40s}{'now':>10s}{update:9.1f}{render:9.1f}{update + render:9.1f}")
        if before is not None:
            print(f"{'':40s}{'ratio':>10s}{b_update / max(update, 1e-9):8.2f}x{b_render / render:8.2f}x"
                  f"{(b_update + b_render) / (update + render):8.2f}x")
    if before is None:
        print(f"(no baseline: git cannot show {BASELINE}:artanim_ref/viz/mocap.py)")


if __name__ == "__main__":
    main()
