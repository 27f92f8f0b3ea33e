#!/usr/bin/env python3
"""Opens a page in headless Chromium, driven over its DevTools protocol on a pipe
(--remote-debugging-pipe: no port, no WebSocket library), as a person's browser would load it.

Prints JSON: the console's errors and warnings, uncaught exceptions, failed requests, the values of
--eval expressions, and exits 1 if the page logged an error, threw, or failed to load anything.
--screenshot saves a PNG of the page (its top --height pixels at --width).

  page_check.py file:///tmp/fleet.html --eval "document.querySelectorAll('svg').length" --screenshot fleet.png

Every wait is bounded (--timeout, 30 s by default).
"""
import argparse
import json
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from devtools import DevTools, Page  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("url")
    parser.add_argument("--eval", action="append", default=[], help="a JavaScript expression whose value to report")
    parser.add_argument("--screenshot", help="save a PNG of the page here")
    parser.add_argument("--width", type=int, default=1280)
    parser.add_argument("--height", type=int, default=800)
    parser.add_argument("--timeout", type=float, default=30.0)
    parser.add_argument("--chromium", default=shutil.which("chromium") or "chromium")  # Debian's wrapper execs the browser
    a = parser.parse_args()

    browser = DevTools(a.chromium, a.width, a.height, a.timeout)
    try:
        page = Page(browser, a.width, a.height)
        page.navigate(a.url)
        values = {}
        for expression in a.eval:
            try:
                values[expression] = page.evaluate(expression)
            except RuntimeError as e:
                values[expression] = str(e)
        if a.screenshot:
            page.screenshot(a.screenshot)
        report = {"url": a.url, **page.problems(), "values": values}
        report["failed_requests"] = [f["error"] for f in report["failed_requests"]]
        report["console"] = [{"type": c["type"], "text": c["text"]} for c in report["console"]]
    finally:
        browser.close()
    print(json.dumps(report, indent=2))
    errors = [c for c in report["console"] if c["type"] in ("error", "assert")]
    return 1 if errors or report["exceptions"] or report["failed_requests"] else 0


if __name__ == "__main__":
    sys.exit(main())
