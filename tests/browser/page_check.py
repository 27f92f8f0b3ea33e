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
import base64
import fcntl
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time


class DevTools:
    """The browser end of the pipe: commands by id, events queued."""

    def __init__(self, binary, width, height, timeout):
        self.timeout = timeout
        to_browser_r, self.to_browser = os.pipe()
        self.from_browser, from_browser_w = os.pipe()
        self.profile = tempfile.mkdtemp(prefix="page-check-")

        def fds_3_and_4():  # the pipe's ends where Chromium looks for them (moved up first: either may be 3 or 4)
            high = [fcntl.fcntl(fd, fcntl.F_DUPFD, 10) for fd in (to_browser_r, from_browser_w)]
            for fd, target in zip(high, (3, 4)):
                os.dup2(fd, target)
                os.set_inheritable(target, True)

        self.proc = subprocess.Popen(
            [binary, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run", "--remote-debugging-pipe",
             f"--user-data-dir={self.profile}", f"--window-size={width},{height}", "about:blank"],
            preexec_fn=fds_3_and_4, close_fds=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_browser_r)
        os.close(from_browser_w)
        self.buffer = b""
        self.next_id = 0
        self.events = []

    def _read_message(self, deadline):
        while b"\0" not in self.buffer:
            if time.monotonic() > deadline:
                raise TimeoutError("Chromium did not answer in time")
            chunk = os.read(self.from_browser, 65536)
            if not chunk:
                raise RuntimeError("Chromium closed its DevTools pipe")
            self.buffer += chunk
        message, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(message)

    def send(self, method, params=None, session=None):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self.to_browser, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + self.timeout
        while True:
            reply = self._read_message(deadline)
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self.events.append(reply)

    def wait_for(self, method, session):
        deadline = time.monotonic() + self.timeout
        for i, event in enumerate(self.events):
            if event.get("method") == method and event.get("sessionId") == session:
                return self.events.pop(i)
        while True:
            event = self._read_message(deadline)
            if event.get("method") == method and event.get("sessionId") == session:
                return event
            self.events.append(event)

    def close(self):
        try:
            self.send("Browser.close")
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        shutil.rmtree(self.profile, ignore_errors=True)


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
        target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Page", "Runtime", "Log", "Network"):
            browser.send(f"{domain}.enable", session=session)
        browser.send("Emulation.setDeviceMetricsOverride",
                     {"width": a.width, "height": a.height, "deviceScaleFactor": 1, "mobile": False}, session)
        navigated = browser.send("Page.navigate", {"url": a.url}, session)
        if navigated.get("errorText"):
            raise RuntimeError(f"{a.url}: {navigated['errorText']}")
        browser.wait_for("Page.loadEventFired", session)
        values = {}
        for expression in a.eval:
            r = browser.send("Runtime.evaluate", {"expression": expression, "returnByValue": True}, session)
            values[expression] = r.get("exceptionDetails", {}).get("text") if "exceptionDetails" in r else r["result"].get("value")
        if a.screenshot:
            shot = browser.send("Page.captureScreenshot", {"format": "png"}, session)
            with open(a.screenshot + ".tmp", "wb") as f:
                f.write(base64.b64decode(shot["data"]))
            os.replace(a.screenshot + ".tmp", a.screenshot)
        report = {"url": a.url, "console": [], "exceptions": [], "failed_requests": [], "values": values}
        for e in browser.events:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert", "warning"):
                report["console"].append({"type": p["type"], "text": " ".join(str(x.get("value", x.get("description", ""))) for x in p.get("args", []))})
            elif m == "Log.entryAdded" and p.get("entry", {}).get("level") in ("error", "warning"):
                report["console"].append({"type": p["entry"]["level"], "text": p["entry"].get("text", "")})
            elif m == "Runtime.exceptionThrown":
                report["exceptions"].append(p.get("exceptionDetails", {}).get("exception", {}).get("description")
                                            or p.get("exceptionDetails", {}).get("text"))
            elif m == "Network.loadingFailed":
                report["failed_requests"].append(p.get("errorText"))
    finally:
        browser.close()
    print(json.dumps(report, indent=2))
    errors = [c for c in report["console"] if c["type"] in ("error", "assert")]
    return 1 if errors or report["exceptions"] or report["failed_requests"] else 0


if __name__ == "__main__":
    sys.exit(main())
