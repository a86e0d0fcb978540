#!/usr/bin/env python3
"""Checks a forager report page in a running headless Chromium.

Usage: check_page.py PORT DIR SCREENSHOT

Talks to the browser over the DevTools protocol (a WebSocket on
127.0.0.1:PORT; the client below uses the standard library only), opens
DIR/index.html and fails (exit 1, one line per problem) when
- a figure is missing: an SVG file of DIR that the page does not show, or a
  <figure> without an image;
- a figure is not rendered with a non-zero size, or an image is broken
  (not loaded, no natural size) or has no alt text;
- a link is broken: an anchor "#id" without its element, a relative link
  to a file that does not exist, or any link or request outside DIR;
- the console shows an error (console.error, an uncaught exception, a
  failed load).
Then it writes a PNG of the whole page to SCREENSHOT.
"""

import base64
import json
import os
import socket
import struct
import sys
import time
import urllib.parse
import urllib.request

TIMEOUT_S = 30.0


class DevTools:
    """A minimal WebSocket (RFC 6455) client speaking the DevTools protocol."""

    def __init__(self, ws_url):
        u = urllib.parse.urlparse(ws_url)
        self.sock = socket.create_connection((u.hostname, u.port), timeout=TIMEOUT_S)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall(
            (
                f"GET {u.path} HTTP/1.1\r\nHost: {u.hostname}:{u.port}\r\n"
                "Upgrade: websocket\r\nConnection: Upgrade\r\n"
                f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n"
            ).encode()
        )
        head = b""
        while b"\r\n\r\n" not in head:
            chunk = self.sock.recv(4096)
            if not chunk:
                raise RuntimeError("the browser closed the DevTools connection")
            head += chunk
        head, self.buf = head.split(b"\r\n\r\n", 1)
        if b" 101 " not in head.split(b"\r\n")[0]:
            raise RuntimeError(f"no WebSocket upgrade: {head.decode(errors='replace')}")
        self.next_id = 0
        self.events = []

    def _read(self, n):
        while len(self.buf) < n:
            chunk = self.sock.recv(1 << 20)
            if not chunk:
                raise RuntimeError("the browser closed the DevTools connection")
            self.buf += chunk
        out, self.buf = self.buf[:n], self.buf[n:]
        return out

    def _message(self):
        data = b""
        while True:
            b0, b1 = self._read(2)
            n = b1 & 0x7F
            if n == 126:
                (n,) = struct.unpack(">H", self._read(2))
            elif n == 127:
                (n,) = struct.unpack(">Q", self._read(8))
            payload = self._read(n)
            opcode = b0 & 0x0F
            if opcode == 8:
                raise RuntimeError("the browser closed the DevTools connection")
            if opcode in (0, 1, 2):
                data += payload
                if b0 & 0x80:
                    return json.loads(data)

    def send(self, method, **params):
        """Calls `method` and returns its result; events that arrive meanwhile are kept."""
        self.next_id += 1
        mid = self.next_id
        payload = json.dumps({"id": mid, "method": method, "params": params}).encode()
        header = bytes([0x81])
        n = len(payload)
        if n < 126:
            header += bytes([0x80 | n])
        elif n < 1 << 16:
            header += bytes([0x80 | 126]) + struct.pack(">H", n)
        else:
            header += bytes([0x80 | 127]) + struct.pack(">Q", n)
        mask = os.urandom(4)
        self.sock.sendall(header + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))
        while True:
            m = self._message()
            if m.get("id") == mid:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            self.events.append(m)

    def wait_for(self, method, deadline):
        """Waits for event `method` (kept events first)."""
        while True:
            for e in self.events:
                if e.get("method") == method:
                    return e
            if time.time() > deadline:
                raise RuntimeError(f"timed out waiting for {method}")
            self.sock.settimeout(max(0.1, deadline - time.time()))
            self.events.append(self._message())


# Runs in the page: every figure, image and link, as the browser laid them out.
PAGE_CHECK = r"""
(() => {
  const out = {figures: 0, images: [], problems: [], links: []};
  for (const f of document.querySelectorAll('figure')) {
    out.figures += 1;
    const el = f.querySelector('img, svg');
    if (!el) { out.problems.push(`figure ${f.id}: no image`); continue; }
    const r = el.getBoundingClientRect();
    if (!(r.width > 0 && r.height > 0)) {
      out.problems.push(`figure ${f.id}: rendered ${r.width} x ${r.height} px`);
    }
  }
  for (const img of document.images) {
    const src = img.getAttribute('src');
    out.images.push(src);
    if (!(img.complete && img.naturalWidth > 0 && img.naturalHeight > 0)) {
      out.problems.push(`image ${src}: broken (not loaded or no size)`);
    }
    if (!img.alt) out.problems.push(`image ${src}: no alt text`);
  }
  for (const a of document.querySelectorAll('a[href]')) {
    const h = a.getAttribute('href');
    if (h.startsWith('#')) {
      if (!document.getElementById(decodeURIComponent(h.slice(1)))) out.problems.push(`link ${h}: no such anchor`);
    } else {
      out.links.push(h);
    }
  }
  return JSON.stringify(out);
})()
"""


def main():
    port, folder, shot = int(sys.argv[1]), os.path.abspath(sys.argv[2]), sys.argv[3]
    page = os.path.join(folder, "index.html")
    deadline = time.time() + TIMEOUT_S
    targets = None
    while targets is None:
        try:
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=2) as r:
                targets = [t for t in json.load(r) if t.get("type") == "page"]
        except OSError:
            if time.time() > deadline:
                raise
            time.sleep(0.1)
    dt = DevTools(targets[0]["webSocketDebuggerUrl"])
    for domain in ("Page", "Runtime", "Log", "Network"):
        dt.send(f"{domain}.enable")
    dt.send("Emulation.setDeviceMetricsOverride", width=1400, height=1000, deviceScaleFactor=1, mobile=False)
    url = "file://" + urllib.parse.quote(page)
    dt.send("Page.navigate", url=url)
    dt.wait_for("Page.loadEventFired", deadline)
    found = json.loads(dt.send("Runtime.evaluate", expression=PAGE_CHECK, returnByValue=True)["result"]["value"])
    problems = list(found["problems"])

    svgs = sorted(f for f in os.listdir(folder) if f.endswith(".svg"))
    shown = set(found["images"])
    problems += [f"figure {f}: in the folder, not on the page" for f in svgs if f not in shown]
    if not svgs:
        problems.append(f"no figures in {folder}")
    for h in found["links"]:
        target = urllib.parse.urlparse(h)
        if target.scheme or target.netloc or h.startswith("/"):
            problems.append(f"link {h}: leaves the report folder")
        elif not os.path.exists(os.path.join(folder, urllib.parse.unquote(target.path))):
            problems.append(f"link {h}: no such file")

    for e in dt.events:
        m, p = e.get("method"), e.get("params", {})
        if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            text = " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", []))
            problems.append(f"console {p['type']}: {text}")
        elif m == "Runtime.exceptionThrown":
            problems.append(f"uncaught exception: {p['exceptionDetails'].get('text')}")
        elif m == "Log.entryAdded" and p["entry"].get("level") == "error":
            problems.append(f"console error: {p['entry'].get('text')} {p['entry'].get('url', '')}".rstrip())
        elif m == "Network.loadingFailed":
            problems.append(f"load failed: {p.get('errorText')} ({p.get('type')})")
        elif m == "Network.requestWillBeSent":
            u = p["request"]["url"]
            if not (u.startswith("file://") or u.startswith("data:")):
                problems.append(f"request outside the folder: {u}")

    size = dt.send("Page.getLayoutMetrics")["cssContentSize"]
    width, height = int(size["width"]), int(size["height"])
    png = dt.send(
        "Page.captureScreenshot",
        format="png",
        captureBeyondViewport=True,
        clip={"x": 0, "y": 0, "width": width, "height": height, "scale": 1},
    )["data"]
    with open(shot, "wb") as f:
        f.write(base64.b64decode(png))

    print(f"{found['figures']} figures, {len(found['images'])} images, {len(found['links'])} file links checked; "
          f"page {width} x {height} px")
    for p in problems:
        print(f"FAIL {p}")
    return 1 if problems else 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Exception as e:  # one line, not a traceback: the shell script says what failed
        print(f"FAIL {type(e).__name__}: {e}")
        sys.exit(1)
