"""Headless Chromium driven over its DevTools protocol on a pipe (--remote-debugging-pipe: no port,
no WebSocket library, nothing from npm), for the tests that open ldvrig's pages as a person would:
load a page, type into it as a keyboard or a barcode scanner does, tap it, wait for what it shows,
save screenshots, and collect what went wrong (console errors, uncaught exceptions, failed requests).

Every wait is bounded (the timeout given, in seconds).
"""
import base64
import fcntl
import json
import os
import shutil
import subprocess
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



class Page:
    """One tab of the browser, at a fixed window size (a 1280x800 touch screen by default)."""

    def __init__(self, browser, width=1280, height=800, touch=False):
        self.browser = browser
        target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        self.session = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Page", "Runtime", "Log", "Network"):
            browser.send(f"{domain}.enable", session=self.session)
        browser.send("Emulation.setDeviceMetricsOverride",
                     {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False}, self.session)
        if touch:
            browser.send("Emulation.setTouchEmulationEnabled", {"enabled": True, "maxTouchPoints": 5}, self.session)

    def navigate(self, url):
        navigated = self.browser.send("Page.navigate", {"url": url}, self.session)
        if navigated.get("errorText"):
            raise RuntimeError(f"{url}: {navigated['errorText']}")
        self.browser.wait_for("Page.loadEventFired", self.session)

    def evaluate(self, expression):
        r = self.browser.send("Runtime.evaluate", {"expression": expression, "returnByValue": True}, self.session)
        if "exceptionDetails" in r:
            raise RuntimeError(f"{expression}: {r['exceptionDetails'].get('text')}")
        return r["result"].get("value")

    def wait_until(self, expression, timeout, what=None):
        """Polls a JavaScript expression until it is true; returns the time it took."""
        start = time.monotonic()
        while not self.evaluate(expression):
            if time.monotonic() - start > timeout:
                raise TimeoutError(f"not within {timeout:.0f} s: {what or expression}")
            time.sleep(0.1)
        return time.monotonic() - start

    def tap(self, selector):
        """A finger (or the mouse) on the middle of the element, as the screen sees it."""
        box = self.evaluate(f"(() => {{ const r = document.querySelector({json.dumps(selector)}).getBoundingClientRect();"
                            " return [r.x + r.width / 2, r.y + r.height / 2]; })()")
        for kind in ("mousePressed", "mouseReleased"):
            self.browser.send("Input.dispatchMouseEvent", {"type": kind, "x": box[0], "y": box[1], "button": "left", "clickCount": 1},
                              self.session)

    def type_keys(self, text):
        """Key by key into the focused element, as a keyboard or a barcode scanner types."""
        for ch in text:
            self.browser.send("Input.dispatchKeyEvent", {"type": "keyDown", "key": ch, "text": ch}, self.session)
            self.browser.send("Input.dispatchKeyEvent", {"type": "keyUp", "key": ch}, self.session)

    def press_enter(self):
        self.browser.send("Input.dispatchKeyEvent", {"type": "keyDown", "key": "Enter", "code": "Enter", "windowsVirtualKeyCode": 13,
                                                     "text": "\r"}, self.session)
        self.browser.send("Input.dispatchKeyEvent", {"type": "keyUp", "key": "Enter", "code": "Enter", "windowsVirtualKeyCode": 13},
                          self.session)

    def screenshot(self, path):
        """A PNG of the window, written whole (a temporary name, then renamed)."""
        shot = self.browser.send("Page.captureScreenshot", {"format": "png"}, self.session)
        with open(path + ".tmp", "wb") as f:
            f.write(base64.b64decode(shot["data"]))
        os.replace(path + ".tmp", path)

    def problems(self):
        """What the page reported so far: console errors and warnings, exceptions, failed requests."""
        report = {"console": [], "exceptions": [], "failed_requests": []}
        for e in self.browser.events:
            m, p = e.get("method"), e.get("params", {})
            if e.get("sessionId") != self.session:
                continue
            if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert", "warning"):
                report["console"].append({"type": p["type"], "text": " ".join(str(x.get("value", x.get("description", ""))) for x in p.get("args", []))})
            elif m == "Log.entryAdded" and p.get("entry", {}).get("level") in ("error", "warning"):
                entry = p["entry"]
                report["console"].append({"type": entry["level"], "text": entry.get("text", ""), "source": entry.get("source"), "url": entry.get("url")})
            elif m == "Runtime.exceptionThrown":
                report["exceptions"].append(p.get("exceptionDetails", {}).get("exception", {}).get("description")
                                            or p.get("exceptionDetails", {}).get("text"))
            elif m == "Network.loadingFailed":
                report["failed_requests"].append({"error": p.get("errorText"), "request": p.get("requestId"), "type": p.get("type")})
        return report
