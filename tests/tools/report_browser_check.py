#!/usr/bin/python3
"""Opens an HTML page in headless Chromium, as a person would, and checks what they would see.

    report_browser_check.py PAGE.html --screenshot OUT.png [--min-images N] [--height PX]
                            [--expect-failure]

Chromium is driven over the DevTools protocol on a pipe (--remote-debugging-pipe: fd 3 carries
commands to it, fd 4 its replies and events, each a JSON message ended by a NUL byte), so no
driver and no network port is needed. The page is loaded at a desktop size (1280 x 900, or
--height) and at a phone's (390 x 844, mobile); the check fails when

  - the page logs a console error or warning, throws, or a resource fails to load;
  - an <img> has not loaded or has no pixels (naturalWidth 0), or there are fewer than N;
  - the screenshot is blank: nearly one colour;
  - on the phone, the page scrolls sideways (wide tables must scroll in their own box).

Exit 0 when every check holds, 1 when one fails (each failure printed), 77 (ctest's skip) when
no Chromium is installed. --expect-failure inverts the verdict: the checker's own test, on a
page with broken images, a console error and a fixed width, that each kind of check can fail.
"""

import argparse
import base64
import fcntl
import io
import json
import os
import select
import shutil
import subprocess
import sys
import tempfile
import time

SKIP = 77


class Browser:
    """Headless Chromium with one page, spoken to over the DevTools pipe."""

    def __init__(self, chromium, profile):
        self.to_chrome_r, self.to_chrome_w = os.pipe()
        self.from_chrome_r, self.from_chrome_w = os.pipe()
        args = [
            chromium, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
            "--no-default-browser-check", "--disable-extensions", "--disable-background-networking",
            "--disable-component-update", "--disable-sync", "--mute-audio", "--hide-scrollbars",
            "--remote-debugging-pipe", f"--user-data-dir={profile}", "about:blank",
        ]

        def child_fds():
            # above 3 and 4 first, so that neither dup2 overwrites the other's source
            high_r = fcntl.fcntl(self.to_chrome_r, fcntl.F_DUPFD, 10)
            high_w = fcntl.fcntl(self.from_chrome_w, fcntl.F_DUPFD, 10)
            os.dup2(high_r, 3)  # dup2's copy is inherited; every other fd here is close-on-exec
            os.dup2(high_w, 4)

        self.process = subprocess.Popen(args, preexec_fn=child_fds, close_fds=False,
                                        stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                        stderr=subprocess.PIPE)
        os.close(self.to_chrome_r)
        os.close(self.from_chrome_w)
        self.buffer = b""
        self.next_id = 0
        self.events = []
        self.session = None

    def _read_message(self, deadline):
        while b"\0" not in self.buffer:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self.from_chrome_r], [], [], left)[0]:
                raise TimeoutError("Chromium did not answer in time")
            chunk = os.read(self.from_chrome_r, 1 << 20)
            if not chunk:
                err = self.process.stderr.read().decode(errors="replace")[-2000:]
                raise RuntimeError(f"Chromium closed the DevTools pipe; its last output:\n{err}")
            self.buffer += chunk
        message, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(message)

    def send(self, method, params=None, session=True, timeout=60.0):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session and self.session:
            message["sessionId"] = self.session
        os.write(self.to_chrome_w, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            reply = self._read_message(deadline)
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self.events.append(reply)

    def wait_for(self, method, timeout=60.0):
        for i, event in enumerate(self.events):
            if event.get("method") == method:
                return self.events.pop(i)
        deadline = time.monotonic() + timeout
        while True:
            event = self._read_message(deadline)
            if event.get("method") == method:
                return event
            self.events.append(event)

    def close(self):
        try:
            self.send("Browser.close", session=False, timeout=10)
        except Exception:  # noqa: BLE001 - it may be gone already
            pass
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        for fd in (self.to_chrome_w, self.from_chrome_r):
            os.close(fd)


def problems_of(events):
    """Console errors and warnings, exceptions and failed loads among the events."""
    found = []
    for e in events:
        method, p = e.get("method"), e.get("params", {})
        if method == "Runtime.consoleAPICalled" and p.get("type") in ("error", "warning", "assert"):
            text = " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", []))
            found.append(f"console {p['type']}: {text}")
        elif method == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            found.append(f"exception: {d.get('exception', {}).get('description', d.get('text'))}")
        elif method == "Log.entryAdded" and p.get("entry", {}).get("level") in ("error", "warning"):
            entry = p["entry"]
            found.append(f"log {entry['level']}: {entry.get('text')} {entry.get('url', '')}".strip())
        elif method == "Network.loadingFailed" and not p.get("canceled"):
            found.append(f"failed to load: {p.get('errorText')} ({p.get('type')})")
    return found


def blank_reason(png):
    """Why the screenshot counts as blank, or None: fewer than 2 % of its pixels differ from
    its most common colour, or it has fewer than 16 colours."""
    import numpy as np
    from matplotlib import image

    pixels = image.imread(io.BytesIO(png), format="png")
    flat = (pixels[..., :3].reshape(-1, 3) * 255).round().astype(np.uint8)
    colours, counts = np.unique(flat, axis=0, return_counts=True)
    other = 1.0 - counts.max() / counts.sum()
    if other < 0.02 or len(colours) < 16:
        return f"{other:.1%} of the pixels differ from the background, {len(colours)} colours"
    return None


IMAGES_JS = """JSON.stringify({
  total: document.images.length,
  broken: Array.from(document.images).filter(i => !i.complete || i.naturalWidth === 0)
               .map(i => i.alt || i.src.slice(0, 60)),
  sideways: document.documentElement.scrollWidth - window.innerWidth,
  text: document.body ? document.body.innerText.length : 0
})"""


def load(browser, url, width, height, mobile):
    browser.send("Emulation.setDeviceMetricsOverride",
                 {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": mobile})
    browser.send("Page.navigate", {"url": url})
    browser.wait_for("Page.loadEventFired")  # after every image has loaded or failed
    reply = browser.send("Runtime.evaluate", {"expression": IMAGES_JS, "returnByValue": True})
    return json.loads(reply["result"]["value"])


def check(page, screenshot, min_images, height):
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        print("SKIP: no chromium on PATH (Debian's `chromium` package; tools/setup.sh installs it)")
        return None
    failures = []
    url = "file://" + os.path.abspath(page)
    with tempfile.TemporaryDirectory(prefix="twistbench-chromium-") as profile:
        browser = Browser(chromium, profile)
        try:
            target = browser.send("Target.createTarget", {"url": "about:blank"}, session=False)
            browser.session = browser.send("Target.attachToTarget",
                                           {"targetId": target["targetId"], "flatten": True},
                                           session=False)["sessionId"]
            for domain in ("Page", "Runtime", "Log", "Network"):
                browser.send(f"{domain}.enable")

            desktop = load(browser, url, 1280, height, False)
            shot = base64.b64decode(browser.send("Page.captureScreenshot", {"format": "png"})["data"])
            os.makedirs(os.path.dirname(os.path.abspath(screenshot)), exist_ok=True)
            with open(screenshot, "wb") as f:
                f.write(shot)
            print(f"desktop: {desktop['total']} images, {len(desktop['broken'])} not shown, "
                  f"{desktop['text']} characters of text; screenshot {screenshot}")
            if desktop["broken"]:
                failures.append(f"images not shown: {desktop['broken']}")
            if desktop["total"] < min_images:
                failures.append(f"{desktop['total']} images, expected at least {min_images}")
            if desktop["text"] < 200:
                failures.append(f"the page shows {desktop['text']} characters of text")
            if (why := blank_reason(shot)) is not None:
                failures.append(f"the screenshot is blank: {why}")

            phone = load(browser, url, 390, 844, True)
            print(f"phone: scrolls sideways by {phone['sideways']} px")
            if phone["sideways"] > 1:
                failures.append(f"on a phone (390 px) the page scrolls sideways by {phone['sideways']} px")
            for problem in problems_of(browser.events):  # each once, though the page loads twice
                if problem not in failures:
                    failures.append(problem)
        finally:
            browser.close()
    return failures


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("page")
    parser.add_argument("--screenshot", required=True)
    parser.add_argument("--min-images", type=int, default=0)
    parser.add_argument("--height", type=int, default=900, help="desktop viewport height, px")
    parser.add_argument("--expect-failure", action="store_true")
    args = parser.parse_args()
    if not os.path.isfile(args.page):
        print(f"{args.page}: no such file", file=sys.stderr)
        return 2
    failures = check(args.page, args.screenshot, args.min_images, args.height)
    if failures is None:
        return SKIP
    for f in failures:
        print(f"FAIL: {f}")
    if args.expect_failure:
        # tests/data/report/broken_page.html breaks each kind of check once
        kinds = ["images not shown", "console error", "failed to load", "scrolls sideways"]
        missed = [k for k in kinds if not any(k in f for f in failures)]
        if missed:
            print(f"FAIL: the broken page passed the checks for: {', '.join(missed)}")
            return 1
        print(f"ok: the broken page failed {len(failures)} check(s), each kind, as it must")
        return 0
    print("ok: every check holds" if not failures else f"{len(failures)} check(s) failed")
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
