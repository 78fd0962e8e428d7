"""Drive one JupyterLab notebook in a Playwright page.

The page gets a small monitor (``MONITOR_JS``, added before JupyterLab
loads) that records, in page time (``performance.now()`` ms):

- every draw onto a visible canvas (ipympl paints its figure with
  ``drawImage``), per canvas;
- the last moment the notebook was busy: the status bar did not read
  "| Idle", or a cell prompt read "[*]";
- the last key press.

"Settled" means: idle, no queued cell, and no canvas draw, for a quiet
period. ipympl redraws in two kernel round trips (the slider's comm message,
then the front end's draw request), so the kernel goes idle in between;
waiting for a quiet period, not for the first idle, avoids judging an
in-between frame.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from playwright.sync_api import Locator, Page

MONITOR_JS = """
(() => {
  const m = { lastBusy: performance.now(), lastDraw: 0, lastKey: 0, lastMark: 0, busyReason: 'loading' };
  window.__artanim = m;
  const draw = CanvasRenderingContext2D.prototype.drawImage;
  CanvasRenderingContext2D.prototype.drawImage = function (...args) {
    const result = draw.apply(this, args);
    const canvas = this.canvas;
    if (canvas && canvas.isConnected) {
      const now = performance.now();
      canvas.__draws = (canvas.__draws || 0) + 1;
      canvas.__lastDraw = now;
      m.lastDraw = now;
    }
    return result;
  };
  document.addEventListener('keydown', () => { m.lastKey = performance.now(); }, true);
  const busy = () => {
    const bar = document.querySelector('#jp-main-statusbar');
    if (!bar || !bar.textContent.includes('| Idle')) return 'status bar not "| Idle"';
    for (const prompt of document.querySelectorAll('.jp-CodeCell .jp-InputArea-prompt')) {
      if (prompt.textContent.includes('[*]')) return 'a cell is queued or running';
    }
    return '';
  };
  setInterval(() => {
    const reason = busy();
    if (reason) { m.lastBusy = performance.now(); m.busyReason = reason; }
  }, 10);
  // A mark (set before an action) restarts the quiet period, so a kernel that has not yet
  // turned busy after a click or key press is not taken for a settled one.
  m.mark = () => { m.lastMark = performance.now(); return m.lastMark; };
  m.quietFor = () => performance.now() - Math.max(m.lastBusy, m.lastDraw, m.lastKey, m.lastMark);
})();
"""

#: Visible ipympl canvases: the first canvas of each figure (the second one is the zoom rubber band).
FIGURE_CANVAS = ".jupyter-matplotlib-canvas-div canvas:first-of-type"

#: Prompt texts of code cells that did not run: never executed, or cleared after an error.
UNRUN_PROMPT = re.compile(r"^\[\s*\]:?$")


class NotebookTimeout(AssertionError):
    """The notebook did not settle in time."""


@dataclass
class CellOutputProblem:
    """An output that must not appear in a course notebook."""

    cell: int
    kind: str
    text: str

    def __str__(self) -> str:
        return f"cell {self.cell} ({self.kind}): {self.text.strip()[:600]}"


@dataclass
class SliderMove:
    """What one slider move did: which canvases changed, and when the last one was drawn."""

    value_before: str
    value_after: str
    changed_canvases: list[int] = field(default_factory=list)
    latency_ms: float | None = None


class NotebookPage:
    """A notebook opened in JupyterLab; every wait is bounded and fails with a reason."""

    def __init__(self, page: Page, quiet_ms: float = 400.0):
        self.page = page
        self.quiet_ms = quiet_ms
        self._slider_keys: dict[int, str] = {}  # the arrow key each slider moves with next

    # -- opening and running ----------------------------------------------------------------

    def open(self, url: str, timeout_s: float = 90.0) -> None:
        """Load ``url`` (a ``/lab/tree/...`` URL) and wait until the kernel is idle."""
        self.page.goto(url, wait_until="domcontentloaded", timeout=timeout_s * 1000)
        self.page.wait_for_selector(".jp-NotebookPanel .jp-Notebook .jp-Cell", timeout=timeout_s * 1000)
        self.wait_settled(timeout_s)
        self._close_left_sidebar()

    def _close_left_sidebar(self) -> None:
        """Give the notebook the full width (for screenshots); the file browser is not needed."""
        tab = self.page.locator(".jp-SideBar.jp-mod-left .lm-TabBar-tab.lm-mod-current")
        if tab.count():
            tab.first.click()

    def run_all(self, timeout_s: float = 180.0) -> None:
        """Run > Run All Cells, through the menu a student would use, then wait until settled."""
        self.page.evaluate("() => window.__artanim.mark()")
        self.page.locator("#jp-MainMenu").get_by_role("menuitem", name="Run", exact=True).click()
        self.page.locator(".lm-Menu-content .lm-Menu-item:not(.lm-mod-disabled)").filter(
            has=self.page.locator(".lm-Menu-itemLabel", has_text=re.compile(r"^Run All Cells$"))
        ).click()
        self.page.evaluate("() => window.__artanim.mark()")
        self.wait_settled(timeout_s)

    def wait_settled(self, timeout_s: float = 60.0) -> float:
        """Wait until idle, nothing queued and no canvas drawn for ``quiet_ms``; return page time."""
        try:
            self.page.wait_for_function(
                f"() => window.__artanim && window.__artanim.quietFor() > {self.quiet_ms}",
                timeout=timeout_s * 1000,
                polling=20,
            )
        except Exception as exc:  # playwright's TimeoutError carries no notebook state
            reason = self.page.evaluate("() => window.__artanim && window.__artanim.busyReason")
            raise NotebookTimeout(f"notebook not settled after {timeout_s:.0f} s: {reason}") from exc
        return self.page.evaluate("() => performance.now()")

    # -- what the notebook shows ----------------------------------------------------------------

    def cells(self) -> Locator:
        return self.page.locator(".jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook .jp-Cell")

    def prompts(self) -> list[str]:
        """Execution prompts of the code cells, in order (``"[3]:"``, ``"[ ]:"``, ``"[*]:"``)."""
        return [t.strip() for t in self.page.locator(".jp-CodeCell .jp-InputArea-prompt").all_text_contents()]

    def unrun_code_cells(self) -> list[int]:
        """Indices (among code cells) of cells left without an execution count."""
        return [i for i, p in enumerate(self.prompts()) if UNRUN_PROMPT.match(p) or "*" in p]

    def output_problems(self) -> list[CellOutputProblem]:
        """Error outputs: exceptions, tracebacks on stderr, and widgets that failed to render."""
        found = self.page.evaluate(
            r"""() => {
              const problems = [];
              const EXCEPTION = /Traceback \(most recent call last\)|^\s*[A-Za-z_][\w.]*(Error|Exception|Interrupt)\b/m;
              const panel = '.jp-NotebookPanel:not(.lm-mod-hidden)';
              const cells = [...document.querySelectorAll(`${panel} .jp-Notebook .jp-Cell`)];
              cells.forEach((cell, index) => {
                for (const out of cell.querySelectorAll('.jp-OutputArea-output')) {
                  const mime = out.getAttribute('data-mime-type') || '';
                  const text = out.textContent || '';
                  if (mime === 'application/vnd.jupyter.error') problems.push([index, 'exception', text]);
                  // JupyterLab renders an exception as stderr text: the traceback, ending in
                  // a line such as "ZeroDivisionError: division by zero".
                  else if (mime === 'application/vnd.jupyter.stderr' && EXCEPTION.test(text))
                    problems.push([index, 'exception', text]);
                }
                for (const w of cell.querySelectorAll('.jupyter-widgets-error-widget'))
                  problems.push([index, 'widget error', w.textContent || '']);
                for (const out of cell.querySelectorAll('.jp-OutputArea-output')) {
                  const text = out.textContent || '';
                  if (/^\s*Error displaying widget/.test(text)) problems.push([index, 'widget error', text]);
                  if (/^\s*Loading widget\.\.\./.test(text)) problems.push([index, 'widget not rendered', text]);
                }
              });
              return problems;
            }"""
        )
        return [CellOutputProblem(cell, kind, text) for cell, kind, text in found]

    def cell_output_text(self, cell_index: int) -> str:
        """All output text of the cell at ``cell_index`` (index among all cells)."""
        # textContent, not innerText: innerText leaves out cells the browser has not laid out.
        return self.cells().nth(cell_index).locator(".jp-OutputArea").first.text_content() or ""

    def reveal_undrawn_figures(self) -> int:
        """Scroll each ipympl figure that has not drawn yet into view and signal a resize; how many there were.

        ipympl asks the kernel for a figure's image when its view is shown or resized;
        a request lost while the page was busy is asked again this way.
        """
        return self.page.evaluate(
            f"""() => {{
              const undrawn = [...document.querySelectorAll('.jupyter-matplotlib')].filter(figure => {{
                const c = figure.querySelector('{FIGURE_CANVAS}');
                return !(c && c.width > 0 && c.height > 0 && (c.__draws || 0) > 0);
              }});
              undrawn.forEach(figure => figure.scrollIntoView({{block: 'center'}}));
              if (undrawn.length) window.dispatchEvent(new Event('resize'));
              return undrawn.length;
            }}"""
        )

    def widget_counts(self) -> dict[str, int]:
        """How many sliders, ipympl figures and canvases with a drawn image are shown."""
        return self.page.evaluate(
            f"""() => {{
              const canvases = [...document.querySelectorAll('{FIGURE_CANVAS}')];
              return {{
                widgets: document.querySelectorAll('.jp-OutputArea-output .jupyter-widgets').length,
                sliders: document.querySelectorAll('.widget-slider .noUi-handle').length,
                figures: document.querySelectorAll('.jupyter-matplotlib').length,
                drawn_canvases: canvases.filter(c => c.width > 0 && c.height > 0 && (c.__draws || 0) > 0).length,
              }};
            }}"""
        )

    def canvas_images(self) -> list[str]:
        """A fingerprint of the pixels of every visible ipympl canvas, in document order.

        The fingerprint is the PNG data URL's length and a 32-bit FNV-1a hash of it,
        computed in the page so that large images do not cross to Python.
        """
        return self.page.evaluate(
            f"""() => [...document.querySelectorAll('{FIGURE_CANVAS}')].map(c => {{
                  const url = c.toDataURL();
                  let h = 0x811c9dc5;
                  for (let i = 0; i < url.length; i++) {{ h ^= url.charCodeAt(i); h = Math.imul(h, 0x01000193); }}
                  return `${{c.width}}x${{c.height}}:${{url.length}}:${{(h >>> 0).toString(16)}}`;
                }})"""
        )

    # -- sliders ----------------------------------------------------------------------------

    def sliders(self) -> list[dict]:
        """Every slider: its index, label, the cell (index among all cells) showing it, and state."""
        return self.page.evaluate(
            """() => {
              const panel = '.jp-NotebookPanel:not(.lm-mod-hidden)';
              const cells = [...document.querySelectorAll(`${panel} .jp-Notebook .jp-Cell`)];
              return [...document.querySelectorAll('.widget-slider')].map((s, index) => {
                const h = s.querySelector('.noUi-handle');
                const label = s.querySelector('.widget-label');
                return { index, label: label ? label.textContent.trim() : '',
                         cell: cells.indexOf(s.closest('.jp-Cell')),
                         enabled: !!h && !s.querySelector('[disabled]') && h.getAttribute('aria-disabled') !== 'true',
                         visible: !!h && h.getClientRects().length > 0,
                         now: h && h.getAttribute('aria-valuenow'), max: h && h.getAttribute('aria-valuemax') };
              });
            }"""
        )

    def move_slider(self, index: int, timeout_s: float = 30.0) -> SliderMove:
        """Press an arrow key on slider ``index``; wait until settled; report what changed.

        The slider keeps moving one way and turns back at an end: when a key press leaves
        the value unchanged, the opposite key is pressed instead. Returns which canvases
        changed and the latency: page time from the key press to the last draw of a
        changed canvas. Canvases are compared only after settling, so an intermediate
        frame never counts as the update.
        """
        slider = self.page.locator(".widget-slider").nth(index)
        handle = slider.locator(".noUi-handle").first
        handle.scroll_into_view_if_needed()
        self.wait_settled(timeout_s)
        key = self._slider_keys.get(index, "ArrowRight")
        move = self._press(slider, handle, key, timeout_s)
        if move.value_before == move.value_after:
            key = "ArrowLeft" if key == "ArrowRight" else "ArrowRight"
            move = self._press(slider, handle, key, timeout_s)
        self._slider_keys[index] = key
        return move

    def _slider_value(self, slider: Locator, handle: Locator) -> str:
        """The slider's value as shown: its readout (full precision) and the handle's aria value."""
        readout = slider.locator(".widget-readout")
        shown = readout.first.inner_text().strip() if readout.count() else ""
        return (
            f"{shown} (aria {handle.get_attribute('aria-valuenow')})"
            if shown
            else handle.get_attribute("aria-valuenow") or ""
        )

    def _press(self, slider: Locator, handle: Locator, key: str, timeout_s: float) -> SliderMove:
        before_value = self._slider_value(slider, handle)
        before = self.canvas_images()
        draws_before = [count for count, _ in self._draw_stamps()]
        handle.focus()
        self.page.keyboard.press(key)
        self.wait_settled(timeout_s)
        after = self.canvas_images()
        key_time = self.page.evaluate("() => window.__artanim.lastKey")
        draws_after = self._draw_stamps()
        move = SliderMove(before_value, self._slider_value(slider, handle))
        move.changed_canvases = [i for i, (old, new) in enumerate(zip(before, after, strict=False)) if old != new]
        changed_draws = [draws_after[i][1] for i in move.changed_canvases if draws_after[i][0] > draws_before[i]]
        if changed_draws:
            move.latency_ms = max(changed_draws) - key_time
        return move

    def _draw_stamps(self) -> list[tuple[int, float]]:
        """Per visible ipympl canvas: number of draws so far and page time of the last one."""
        stamps = self.page.evaluate(
            f"() => [...document.querySelectorAll('{FIGURE_CANVAS}')].map(c => [c.__draws || 0, c.__lastDraw || 0])"
        )
        return [(int(count), float(last)) for count, last in stamps]

    # -- pictures ---------------------------------------------------------------------------

    def screenshot(self, path: str, part_height: int = 3000, max_parts: int = 8) -> list[str]:
        """Save the whole notebook, not only the visible part, as PNGs; return their paths.

        The window is made up to ``part_height`` pixels tall; a longer notebook is saved in
        parts, scrolled one window at a time: ``name.png``, ``name_part2.png``, ...
        """
        viewport = self.page.viewport_size
        scroller = ".jp-NotebookPanel:not(.lm-mod-hidden) .jp-WindowedPanel-outer"
        content = self.page.evaluate(
            f"() => (document.querySelector('{scroller}') || {{scrollHeight: 0}}).scrollHeight"
        )
        chrome = 200  # menu bar, tabs, toolbar and status bar around the notebook
        tall = min(part_height, max(viewport["height"], content + chrome))
        self.page.set_viewport_size({"width": viewport["width"], "height": tall})
        saved = []
        try:
            self.page.wait_for_timeout(300)  # let JupyterLab lay out at the new size
            for part in range(max_parts):
                more = self.page.evaluate(
                    f"""(part) => {{ const n = document.querySelector('{scroller}');
                                    if (!n) return part === 0;
                                    const step = Math.max(100, n.clientHeight - 40);
                                    if (part > 0 && n.scrollTop + n.clientHeight >= n.scrollHeight - 1) return false;
                                    n.scrollTop = part * step;
                                    return true; }}""",
                    part,
                )
                if not more:
                    break
                self.page.wait_for_timeout(150)
                name = path if part == 0 else path.replace(".png", f"_part{part + 1}.png")
                self.page.screenshot(path=name)
                saved.append(name)
        finally:
            self.page.set_viewport_size(viewport)
        return saved
