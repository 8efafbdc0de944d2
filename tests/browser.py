"""A small Chrome DevTools protocol driver for the browser tests (stdlib only).

Headless Chromium is started with ``--remote-debugging-pipe``: the protocol's JSON messages,
each ended by a NUL byte, are read by Chromium from file descriptor 3 and written to 4, so no
port is opened and no websocket library is needed.  Each page is a target attached in
"flat" mode (commands carry its session id).  A page records what the tests judge: console
errors and uncaught exceptions, log entries of level error, and the URL of every request
(``Network.requestWillBeSent``).

    with Browser() as browser:
        page = browser.new_page()
        page.goto("file:///tmp/report/index.html")
        png = page.screenshot()
"""
import base64
import fcntl
import json
import os
import queue
import shutil
import subprocess
import tempfile
import threading
import time

#: Flags for this machine (no GPU, no network services, a fresh profile each time).
FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--hide-scrollbars", "--mute-audio", "--enable-unsafe-swiftshader", "--use-angle=swiftshader")
CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "chrome")


class CDPError(RuntimeError):
    pass


def find_chromium():
    """Path of a Chromium executable, or None."""
    env = os.environ.get("SQUEEZEROLL_CHROMIUM")
    if env and shutil.which(env):
        return shutil.which(env)
    for name in CANDIDATES:
        path = shutil.which(name)
        if path:
            return path
    return None


class Browser:
    """A headless Chromium driven through the DevTools pipe."""

    def __init__(self, executable=None, *, window=(1280, 1400), timeout_s=30.0):
        self.executable = executable or find_chromium()
        if not self.executable:
            raise CDPError("no chromium executable found")
        self.timeout_s = timeout_s
        self.profile = tempfile.mkdtemp(prefix="squeezeroll-chromium-")
        to_child_r, self._to_child = os.pipe()
        self._from_child, from_child_w = os.pipe()

        def wire():  # in the child: the pipe ends become fds 3 (commands) and 4 (replies), inheritable
            a = fcntl.fcntl(to_child_r, fcntl.F_DUPFD, 10)  # above 4 first: the ends may be 3 or 4 themselves
            b = fcntl.fcntl(from_child_w, fcntl.F_DUPFD, 10)
            os.dup2(a, 3)
            os.dup2(b, 4)

        args = [self.executable, *FLAGS, f"--user-data-dir={self.profile}", "--remote-debugging-pipe",
                f"--window-size={window[0]},{window[1]}", "about:blank"]
        self.proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.PIPE, close_fds=False, preexec_fn=wire)
        os.close(to_child_r)
        os.close(from_child_w)
        self._next_id = 0
        self._lock = threading.Lock()
        self._waiting = {}
        self._listeners = []
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        self._stderr = []
        threading.Thread(target=self._drain_stderr, daemon=True).start()
        self.version = self.send("Browser.getVersion")

    # ------------------------------------------------------------------ plumbing
    def _drain_stderr(self):
        for line in self.proc.stderr:
            self._stderr.append(line.decode(errors="replace"))

    def _read(self):
        buf = b""
        while True:
            try:
                chunk = os.read(self._from_child, 1 << 16)
            except OSError:
                chunk = b""
            if not chunk:
                for q in list(self._waiting.values()):
                    q.put({"error": {"message": "chromium closed the DevTools pipe"}})
                return
            buf += chunk
            while b"\0" in buf:
                raw, buf = buf.split(b"\0", 1)
                msg = json.loads(raw)
                if "id" in msg:
                    q = self._waiting.pop(msg["id"], None)
                    if q is not None:
                        q.put(msg)
                else:
                    for listener in list(self._listeners):
                        listener(msg)

    def send(self, method, params=None, *, session=None, timeout_s=None):
        """Send a command and wait for its result (a dict); CDPError on a protocol error."""
        with self._lock:
            self._next_id += 1
            mid = self._next_id
            q = queue.Queue()
            self._waiting[mid] = q
            msg = {"id": mid, "method": method, "params": params or {}}
            if session:
                msg["sessionId"] = session
            os.write(self._to_child, json.dumps(msg).encode() + b"\0")
        try:
            reply = q.get(timeout=timeout_s or self.timeout_s)
        except queue.Empty:
            raise CDPError(f"{method}: no reply in {timeout_s or self.timeout_s} s") from None
        if "error" in reply:
            raise CDPError(f"{method}: {reply['error'].get('message')}")
        return reply.get("result", {})

    def new_page(self):
        target = self.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = self.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        return Page(self, target, session)

    def close(self):
        try:
            if self.proc.poll() is None:
                try:
                    self.send("Browser.close", timeout_s=5)
                except CDPError:
                    pass
                try:
                    self.proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    self.proc.kill()
                    self.proc.wait(timeout=10)
        finally:
            for fd in (self._to_child, self._from_child):
                try:
                    os.close(fd)
                except OSError:
                    pass
            shutil.rmtree(self.profile, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class Page:
    """One tab: navigation, evaluation, screenshots, and what it logged and requested."""

    def __init__(self, browser, target, session):
        self.browser, self.target, self.session = browser, target, session
        self.events = []
        self.requests = []       # URLs of every request, in order
        self.errors = []         # console errors, uncaught exceptions, error log entries
        self._event = threading.Condition()
        browser._listeners.append(self._on_message)
        for domain in ("Page", "Runtime", "Log", "Network"):
            self.send(f"{domain}.enable")

    def send(self, method, params=None, **kw):
        return self.browser.send(method, params, session=self.session, **kw)

    def _on_message(self, msg):
        if msg.get("sessionId") != self.session:
            return
        method, p = msg.get("method"), msg.get("params", {})
        if method == "Network.requestWillBeSent":
            self.requests.append(p["request"]["url"])
        elif method == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            self.errors.append("console." + p["type"] + ": " + " ".join(
                str(a.get("value", a.get("description", ""))) for a in p.get("args", [])))
        elif method == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            self.errors.append("exception: " + str(d.get("exception", {}).get("description", d.get("text"))))
        elif method == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            e = p["entry"]
            self.errors.append(f"log ({e.get('source')}): {e.get('text')} {e.get('url', '')}".strip())
        with self._event:
            self.events.append((time.monotonic(), method, p))
            self._event.notify_all()

    def wait_for(self, method, *, after=0, timeout_s=30.0):
        """Wait for the first event ``method`` at index >= ``after``; returns its params."""
        end = time.monotonic() + timeout_s
        with self._event:
            while True:
                for _, m, p in self.events[after:]:
                    if m == method:
                        return p
                left = end - time.monotonic()
                if left <= 0:
                    raise CDPError(f"no {method} in {timeout_s} s")
                self._event.wait(left)

    def goto(self, url, *, settle_s=0.5, timeout_s=30.0):
        """Navigate, wait for the load event, then until no request started for ``settle_s``."""
        mark = len(self.events)
        self.send("Page.navigate", {"url": url})
        self.wait_for("Page.loadEventFired", after=mark, timeout_s=timeout_s)
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            n = len(self.requests)
            time.sleep(settle_s)
            if len(self.requests) == n:
                break

    def evaluate(self, expression):
        """Value of a JavaScript expression (promises awaited)."""
        r = self.send("Runtime.evaluate", {"expression": expression, "returnByValue": True, "awaitPromise": True})
        if "exceptionDetails" in r:
            raise CDPError(f"evaluate: {r['exceptionDetails'].get('text')}")
        return r["result"].get("value")

    def set_viewport(self, width, height):
        """Lay the page out in a viewport of ``width`` x ``height`` CSS pixels."""
        self.send("Emulation.setDeviceMetricsOverride",
                  {"width": int(width), "height": int(height), "deviceScaleFactor": 1, "mobile": False})

    def overflowing(self):
        """Elements whose box reaches past the right edge of the viewport: [{tag, id, right, text}],
        with the viewport's and the document's widths (CSS pixels)."""
        return self.evaluate("""(() => { const W = document.documentElement.clientWidth; const out = [];
            document.querySelectorAll('body *').forEach(e => { const r = e.getBoundingClientRect();
                if (r.width > 0 && r.right > W + 0.5) out.push({tag: e.tagName, id: e.id || e.className,
                    right: Math.round(r.right), text: (e.textContent || '').trim().slice(0, 60)}); });
            return {viewport: W, document: document.documentElement.scrollWidth, elements: out}; })()""")

    def screenshot(self, *, full_page=True):
        """PNG bytes of the page (the whole page when ``full_page``)."""
        params = {"format": "png"}
        if full_page:
            size = self.send("Page.getLayoutMetrics")["cssContentSize"]
            params.update(captureBeyondViewport=True,
                          clip={"x": 0, "y": 0, "width": size["width"], "height": size["height"], "scale": 1})
        return base64.b64decode(self.send("Page.captureScreenshot", params)["data"])

    def close(self):
        self.browser._listeners.remove(self._on_message)
        self.browser.send("Target.closeTarget", {"targetId": self.target})
