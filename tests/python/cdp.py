"""A headless Chromium driven over the DevTools protocol through a pipe (--remote-debugging-pipe: the
browser reads commands from its fd 3 and writes answers and events to its fd 4, each a JSON text ended by a
NUL byte), with the standard library only; and a PNG decoder for its screenshots."""

import base64
import fcntl
import json
import os
import queue
import struct
import subprocess
import tempfile
import threading
import time
import zlib

# The flags of a headless browser on a machine with a closed network and no GPU: no background
# connections, no first-run work, a fresh profile; WebGL in software (SwiftShader), asked for explicitly.
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic",
         "--enable-unsafe-swiftshader", "--hide-scrollbars", "--remote-debugging-pipe"]


class Browser:
    """A browser with one page; `send` runs a command and returns its result; `events` collects the rest."""

    def __init__(self, chromium, width=1300, height=1500, timeout=60.0):
        self.profile = tempfile.mkdtemp(prefix="hexembed_chromium_")
        self.timeout = timeout
        to_browser_r, to_browser_w = os.pipe()
        from_browser_r, from_browser_w = os.pipe()
        # Above any fd the child might have, so that the dup2 onto 3 and 4 cannot overwrite one another.
        child_r = fcntl.fcntl(to_browser_r, fcntl.F_DUPFD, 10)
        child_w = fcntl.fcntl(from_browser_w, fcntl.F_DUPFD, 10)
        for fd in (to_browser_r, from_browser_w):
            os.close(fd)

        def plumb():
            os.dup2(child_r, 3)
            os.dup2(child_w, 4)

        self.log = open(os.path.join(self.profile, "stderr.log"), "w+")
        self.proc = subprocess.Popen([chromium] + FLAGS + [f"--user-data-dir={self.profile}/profile",
                                                           f"--window-size={width},{height}", "about:blank"],
                                     preexec_fn=plumb, close_fds=False, stdin=subprocess.DEVNULL,
                                     stdout=subprocess.DEVNULL, stderr=self.log)
        os.close(child_r)
        os.close(child_w)
        self.out = os.fdopen(to_browser_w, "wb", buffering=0)
        self.messages = queue.Queue()
        self.events = []
        self.next_id = 0
        self.input = os.fdopen(from_browser_r, "rb", buffering=0)
        self.reader = threading.Thread(target=self._read, args=(self.input,), daemon=True)
        self.reader.start()
        self.session = None

    def _read(self, stream):
        buf = b""
        while True:
            chunk = stream.read(1 << 16)
            if not chunk:
                self.messages.put(None)
                return
            buf += chunk
            while b"\0" in buf:
                msg, buf = buf.split(b"\0", 1)
                self.messages.put(json.loads(msg))

    def send(self, method, params=None, session=True):
        """Runs `method`; returns its result; raises RuntimeError for a protocol error or a timeout."""
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session and self.session:
            msg["sessionId"] = self.session
        self.out.write(json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + self.timeout
        while True:
            m = self._next(deadline, method)
            if m.get("id") == self.next_id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            if "method" in m:
                self.events.append(m)

    def _next(self, deadline, what):
        try:
            m = self.messages.get(timeout=max(0.01, deadline - time.monotonic()))
        except queue.Empty:
            raise RuntimeError(f"{what}: no answer from the browser in {self.timeout:.0f} s") from None
        if m is None:
            self.log.seek(0)
            raise RuntimeError(f"{what}: the browser closed the pipe: {self.log.read()[-2000:]}")
        return m

    def wait_event(self, method, timeout=None):
        """Waits for event `method` (returns its params), keeping the others in `events`."""
        for e in self.events:
            if e["method"] == method:
                return e["params"]
        deadline = time.monotonic() + (timeout or self.timeout)
        while True:
            m = self._next(deadline, method)
            if "method" in m:
                self.events.append(m)
                if m["method"] == method:
                    return m["params"]

    def open_page(self):
        """Attaches to the page the browser started with; enables the domains whose events we read."""
        targets = self.send("Target.getTargets", session=False)["targetInfos"]
        page = next(t for t in targets if t["type"] == "page")
        self.session = self.send("Target.attachToTarget", {"targetId": page["targetId"], "flatten": True},
                                 session=False)["sessionId"]
        for domain in ("Page", "Runtime", "Log"):
            self.send(domain + ".enable")

    def evaluate(self, expression):
        r = self.send("Runtime.evaluate", {"expression": expression, "returnByValue": True})
        if "exceptionDetails" in r:
            raise RuntimeError(f"{expression}: {r['exceptionDetails']}")
        return r["result"].get("value")

    def problems(self):
        """The page's errors: exceptions, console.error/assert, and log entries of level error."""
        out = []
        for e in self.events:
            p = e.get("params", {})
            if e["method"] == "Runtime.exceptionThrown":
                out.append("exception: " + json.dumps(p["exceptionDetails"])[:500])
            elif e["method"] == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append("console." + p["type"] + ": " + " ".join(str(a.get("value", a.get("description")))
                                                                  for a in p.get("args", [])))
            elif e["method"] == "Log.entryAdded" and p["entry"].get("level") == "error":
                out.append("log: " + p["entry"].get("text", ""))
        return out

    def close(self):
        try:
            self.send("Browser.close", session=False)
        except RuntimeError:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self.out.close()
        self.reader.join(timeout=10)
        self.input.close()
        self.log.close()
        subprocess.run(["rm", "-rf", self.profile])


def decode_png(data):
    """(width, height, rows of bytes, bytes per pixel) of an 8-bit non-interlaced grey/RGB/RGBA PNG."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    assert depth == 8 and interlace == 0 and colour in (0, 2, 6), header
    bpp = {0: 1, 2: 3, 6: 4}[colour]
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, rows, bpp


def colours(png_base64):
    """The distinct RGB colours of a screenshot (base64 PNG, as Page.captureScreenshot gives it)."""
    width, _, rows, bpp = decode_png(base64.b64decode(png_base64))
    seen = set()
    for row in rows:
        for x in range(width):
            seen.add(row[x * bpp:x * bpp + 3])
    return seen
