"""Headless Chromium driven over the Chrome DevTools Protocol (CDP), for p3view's page tests.

The browser talks CDP on a pair of pipes (--remote-debugging-pipe: it reads commands on fd 3
and writes answers and events on fd 4, each a JSON text ended by a NUL byte), so no port is
opened and nothing beyond the Python standard library is needed. Clicks go through
Input.dispatchMouseEvent: the page gets the same pointer events a user's mouse makes.
Protocol reference: https://chromedevtools.github.io/devtools-protocol/
"""

import base64
import json
import os
import select
import subprocess
import time


class CdpError(RuntimeError):
    pass


class Browser:
    """One headless Chromium with one page of WIDTH x HEIGHT CSS pixels."""

    def __init__(self, chromium, profile_dir, width=900, height=700, log=None):
        to_browser_r, self._to_browser = os.pipe()
        self._from_browser, from_browser_w = os.pipe()

        def child_fds():  # the browser's fd 3 reads our commands, fd 4 writes its answers
            os.dup2(to_browser_r, 3)
            os.dup2(from_browser_w, 4)

        self._proc = subprocess.Popen(
            [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
             "--no-default-browser-check", "--user-data-dir=" + profile_dir,
             "--window-size=%d,%d" % (width, height), "--remote-debugging-pipe",
             "about:blank"],
            stdin=subprocess.DEVNULL, stdout=log or subprocess.DEVNULL,
            stderr=log or subprocess.DEVNULL, preexec_fn=child_fds, close_fds=False)
        os.close(to_browser_r)
        os.close(from_browser_w)
        self._buffer = b""
        self._next_id = 1
        self.events = []
        target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        self._session = self.call("Target.attachToTarget",
                                  {"targetId": target, "flatten": True})["sessionId"]
        self.call("Emulation.setDeviceMetricsOverride",
                  {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False},
                  page=True)
        self.call("Page.enable", page=True)

    def close(self):
        try:
            self.call("Browser.close", timeout=10)
        except (CdpError, OSError):
            pass
        try:
            self._proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait()
        os.close(self._to_browser)
        os.close(self._from_browser)

    def _read_message(self, deadline):
        while b"\0" not in self._buffer:
            if time.monotonic() > deadline:
                raise CdpError("no answer from chromium in time")
            if self._proc.poll() is not None:
                raise CdpError("chromium exited with status %d" % self._proc.returncode)

            ready, _, _ = select.select([self._from_browser], [], [], 0.2)
            if ready:
                chunk = os.read(self._from_browser, 1 << 16)
                if not chunk:
                    raise CdpError("chromium closed its pipe")
                self._buffer += chunk
        text, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(text)

    def call(self, method, params=None, page=False, timeout=30):
        """Sends one command (to the page's session when PAGE) and returns its result."""
        message = {"id": self._next_id, "method": method, "params": params or {}}
        self._next_id += 1
        if page:
            message["sessionId"] = self._session
        os.write(self._to_browser, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            answer = self._read_message(deadline)
            if answer.get("id") == message["id"]:
                if "error" in answer:
                    raise CdpError("%s: %s" % (method, answer["error"].get("message")))
                return answer.get("result", {})
            self.events.append(answer)

    def goto(self, url):
        self.call("Page.navigate", {"url": url}, page=True)

    def evaluate(self, expression):
        """The value of a JavaScript expression in the page (JSON-serialisable)."""
        r = self.call("Runtime.evaluate",
                      {"expression": expression, "returnByValue": True, "awaitPromise": True},
                      page=True)
        if "exceptionDetails" in r:
            raise CdpError("%s: %s" % (expression, r["exceptionDetails"].get("text")))
        return r["result"].get("value")

    def wait_for(self, expression, timeout, what):
        """Polls EXPRESSION until it is truthy; its value. CdpError naming WHAT when it never is."""
        deadline = time.monotonic() + timeout
        last = None
        while time.monotonic() < deadline:
            try:
                last = self.evaluate(expression)
            except CdpError as e:  # the page may be between two documents
                last = str(e)
            else:
                if last:
                    return last
            time.sleep(0.2)
        raise CdpError("%s: not within %g s (last: %r)" % (what, timeout, last))

    def _mouse(self, kind, x, y, buttons):
        self.call("Input.dispatchMouseEvent",
                  {"type": kind, "x": x, "y": y, "button": "left", "buttons": buttons,
                   "clickCount": 1}, page=True)

    def click(self, x, y):
        self._mouse("mouseMoved", x, y, 0)
        self._mouse("mousePressed", x, y, 1)
        self._mouse("mouseReleased", x, y, 0)

    def drag(self, x0, y0, x1, y1, steps=8):
        self._mouse("mouseMoved", x0, y0, 0)
        self._mouse("mousePressed", x0, y0, 1)
        for i in range(1, steps + 1):
            self._mouse("mouseMoved", x0 + (x1 - x0) * i / steps, y0 + (y1 - y0) * i / steps, 1)
        self._mouse("mouseReleased", x1, y1, 0)

    def click_element(self, selector):
        """Clicks the centre of the first element matching the CSS SELECTOR."""
        box = self.evaluate(
            "(() => { const r = document.querySelector(%s).getBoundingClientRect();"
            " return [r.x + r.width / 2, r.y + r.height / 2]; })()" % json.dumps(selector))
        self.click(box[0], box[1])

    def screenshot(self, path):
        data = self.call("Page.captureScreenshot", {"format": "png"}, page=True)["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))
