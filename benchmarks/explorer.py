"""Benchmark: an explorer slider change until the panel is redrawn, before and after, side by side.

Run: ``.venv/bin/python benchmarks/explorer.py`` (``--smoke``: three changes, for CI).

*Live* (Python): ``explorer(design_mismatch=True)`` with every registered method, its panel
built, then 26 plant-mass changes and 26 motion-time changes through ``.set(...)``; each is
timed until the panel holds the new figure.  "before" is the explorer of commit
``707ab40`` (matplotlib figure re-rendered to PNG for each change, 1 ms simulation grid), loaded
from git; "after" is today's (one batched residual call, the plotted samples only, designs from
a bounded cache, one batched update of a Plotly FigureWidget whose drawing the browser does).
Medians, their ratio and the target (<= 50 ms) are printed, with the machine's load.

*Static* (Chromium, if the book is built and ``/usr/bin/chromium`` exists): every slider of
each explorer page of ``_build/html`` moved through all its positions; the redraw time the page
measures (lookup + Plotly.react) is printed against the target (<= 100 ms).
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from elastolab.presentation.widgets import explorer

ROOT = Path(__file__).resolve().parent.parent
BEFORE = "707ab40"
TARGET_LIVE_MS = 50.0
TARGET_STATIC_MS = 100.0


def _explorer_before():
    """The explorer module of commit BEFORE, imported as elastolab.presentation._widgets_before."""
    source = subprocess.run(["git", "show", f"{BEFORE}:elastolab/presentation/widgets.py"], cwd=ROOT,
                            capture_output=True, text=True, check=True).stdout
    spec = importlib.util.spec_from_loader("elastolab.presentation._widgets_before", loader=None)
    module = importlib.util.module_from_spec(spec)
    module.__package__ = "elastolab.presentation"
    sys.modules[spec.name] = module  # dataclasses look their module up
    exec(compile(source, f"{BEFORE}:widgets.py", "exec"), module.__dict__)
    return module


def _median_ms(panel, name, values) -> float:
    times = []
    for value in values:
        began = time.perf_counter()
        panel.set(name, float(value))
        times.append(time.perf_counter() - began)
    return 1e3 * statistics.median(times)


def live(changes: int) -> None:
    cases = {"mass": np.linspace(0.06, 0.9, changes), "duration": np.round(np.linspace(0.3, 1.5, changes), 2)}
    before = _explorer_before().explorer(design_mismatch=True)
    after = explorer(design_mismatch=True)
    after.widget  # the live panel, as a notebook shows it
    print(f"live explorer, methods {', '.join(after.methods)}, {changes} changes a control "
          f"(load average {os.getloadavg()[0]:.1f}, {os.cpu_count()} cores)")
    print(f"{'change':10s} {'before (' + BEFORE + ')':>18s} {'after':>10s} {'ratio':>7s}   target <= {TARGET_LIVE_MS:g} ms")
    for name, values in cases.items():
        old, new = _median_ms(before, name, values), _median_ms(after, name, values)
        verdict = "met" if new <= TARGET_LIVE_MS else "MISSED"
        print(f"{name:10s} {old:15.1f} ms {new:7.1f} ms {old / new:6.1f}x   {verdict}")
        before.set(name, float(values[0]) if name == "mass" else 0.4)
        after.set(name, float(values[0]) if name == "mass" else 0.4)
    print(f"designs cached: {len(after.designs)} (bound {after.designs.size})")


def static() -> None:
    site = ROOT / "_build" / "html"
    if not (site / "index.html").is_file() or not Path("/usr/bin/chromium").exists():
        print("static explorer: skipped (no built book in _build/html or no /usr/bin/chromium)")
        return
    import functools
    import http.server
    import threading

    from playwright.sync_api import sync_playwright

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):  # one line per request would bury the results
            pass

    handler = functools.partial(Quiet, directory=str(site))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_address[1]}"
    pages = sorted(p.relative_to(site).as_posix() for p in site.glob("chapters/*.html")
                   if 'class="elastolab-explorer"' in p.read_text(encoding="utf-8"))
    print(f"static explorer in Chromium (load average {os.getloadavg()[0]:.1f}); target <= {TARGET_STATIC_MS:g} ms")
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path="/usr/bin/chromium",
                                             args=["--headless", "--no-sandbox", "--disable-gpu"])
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        page.route("**/*", lambda r: r.continue_() if r.request.url.startswith(url) else r.abort())
        for path in pages:
            page.goto(f"{url}/{path}", wait_until="load")
            page.wait_for_function("() => document.querySelector('.elastolab-explorer[data-ready]')")
            times = page.evaluate("""async () => {
                const root = document.querySelector('.elastolab-explorer'), out = [];
                for (const slider of root.querySelectorAll('input[type=range]')) {
                    for (let k = 0; k <= +slider.max; k++) {
                        slider.value = String(k); slider.dispatchEvent(new Event('input'));
                        out.push(+root.dataset.redrawMs);
                        await new Promise(r => setTimeout(r, 5));
                    }
                }
                return out; }""")
            median = statistics.median(times)
            verdict = "met" if median <= TARGET_STATIC_MS else "MISSED"
            print(f"  {path}: {len(times)} changes, redraw median {median:.1f} ms, 90th percentile "
                  f"{np.percentile(times, 90):.1f} ms   {verdict}")
        browser.close()
    server.shutdown()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--smoke", action="store_true", help="three changes a control, no browser (CI)")
    args = parser.parse_args(argv)
    live(3 if args.smoke else 26)
    if not args.smoke:
        static()
    return 0


if __name__ == "__main__":
    sys.exit(main())
