#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Opens every kind of report.html in headless Chromium and checks what a reader would see.

Usage: check_reports.py VIBROIMPACT_CLI SOURCE_DIR WORK_DIR

Writes one report of each command (simulate, regime, sweep, design, identify) into WORK_DIR,
opens each in Debian's `chromium` (headless, a fresh profile, no network services) through the
DevTools protocol over --remote-debugging-pipe (standard library only), and checks:
  - every <img> has loaded (complete, naturalWidth > 0);
  - no request leaves the machine (only file:, data:, about: and blob: URLs);
  - no console error, no uncaught exception, no browser log entry of level "error";
  - the page has its title, summary table and at least one figure.
It saves a full-page screenshot of each report as WORK_DIR/<kind>.png (look at them).
Exit status 0 when every report passes, 1 otherwise, 77 (skipped) without chromium.
"""
import base64
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

LOCAL_SCHEMES = ("file:", "data:", "about:", "blob:", "chrome:", "devtools:")


class DevToolsPipe:
    """The DevTools protocol over the pipe pair Chromium opens on fds 3 (in) and 4 (out)."""

    def __init__(self, chromium, profile_dir):
        to_browser_r, self.to_browser = os.pipe()
        self.from_browser, from_browser_w = os.pipe()
        # The child sees them as fds 3 and 4 (copied high first: either may already be 3 or 4).
        def child_fds():
            read_end, write_end = os.dup(to_browser_r), os.dup(from_browser_w)
            os.dup2(read_end, 3)
            os.dup2(write_end, 4)

        args = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                "--disable-default-apps", "--disable-extensions", "--mute-audio", "--hide-scrollbars",
                "--window-size=1280,900", f"--user-data-dir={profile_dir}", "--remote-debugging-pipe",
                "about:blank"]
        self.process = subprocess.Popen(args, preexec_fn=child_fds, pass_fds=(3, 4),
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_browser_r)
        os.close(from_browser_w)
        self.next_id = 0
        self.buffer = b""
        self.events = []

    def _read_message(self, deadline):
        while b"\0" not in self.buffer:
            if time.monotonic() > deadline:
                raise TimeoutError("no answer from chromium")
            chunk = os.read(self.from_browser, 1 << 16)
            if not chunk:
                raise RuntimeError("chromium closed the pipe")
            self.buffer += chunk
        message, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(message)

    def call(self, method, params=None, session=None, timeout=60.0):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self.to_browser, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            answer = self._read_message(deadline)
            if answer.get("id") == self.next_id:
                if "error" in answer:
                    raise RuntimeError(f"{method}: {answer['error']}")
                return answer.get("result", {})
            self.events.append(answer)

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
            self.call("Browser.close", timeout=10.0)
        except Exception:  # the browser may already be gone
            pass
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        os.close(self.to_browser)
        os.close(self.from_browser)


IMAGE_CHECK = """
(() => {
  const images = Array.from(document.images).map(i => ({src: i.src.slice(0, 40), complete: i.complete,
                                                         width: i.naturalWidth}));
  return {title: document.title, images: images, tables: document.querySelectorAll('table').length,
          figures: document.querySelectorAll('figure').length, text: document.body.innerText.length};
})()
"""


def check_report(chromium, html, screenshot):
    """Returns the list of problems of one report (empty: it passes)."""
    problems = []
    with tempfile.TemporaryDirectory(prefix="vibroimpact_chromium_") as profile:
        browser = DevToolsPipe(chromium, profile)
        try:
            targets = browser.call("Target.getTargets")["targetInfos"]
            page = next(t for t in targets if t["type"] == "page")
            session = browser.call("Target.attachToTarget", {"targetId": page["targetId"], "flatten": True})["sessionId"]
            for domain in ("Page", "Runtime", "Log", "Network"):
                browser.call(f"{domain}.enable", session=session)
            browser.call("Page.navigate", {"url": "file://" + os.path.abspath(html)}, session=session)
            browser.wait_for("Page.loadEventFired")
            time.sleep(0.5)  # late console messages
            state = browser.call("Runtime.evaluate", {"expression": IMAGE_CHECK, "returnByValue": True},
                                 session=session)["result"]["value"]
            shot = browser.call("Page.captureScreenshot", {"format": "png", "captureBeyondViewport": True},
                                session=session, timeout=120.0)
            with open(screenshot, "wb") as f:
                f.write(base64.b64decode(shot["data"]))
            events = list(browser.events)
        finally:
            browser.close()
    for event in events:
        method, params = event.get("method"), event.get("params", {})
        if method == "Network.requestWillBeSent":
            url = params.get("request", {}).get("url", "")
            if not url.startswith(LOCAL_SCHEMES):
                problems.append(f"network request: {url[:120]}")
        elif method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            problems.append(f"console {params.get('type')}: {json.dumps(params.get('args'))[:200]}")
        elif method == "Runtime.exceptionThrown":
            problems.append(f"uncaught exception: {json.dumps(params.get('exceptionDetails'))[:200]}")
        elif method == "Log.entryAdded" and params.get("entry", {}).get("level") == "error":
            problems.append(f"log error: {params['entry'].get('text', '')[:200]}")
    if not state["title"]:
        problems.append("no <title>")
    if state["tables"] < 1:
        problems.append("no summary table")
    if state["figures"] < 1 or not state["images"]:
        problems.append("no figure")
    for image in state["images"]:
        if not image["complete"] or image["width"] <= 0:
            problems.append(f"image not loaded: {image['src']}")
    return problems, state


def run(cli, args, cwd):
    result = subprocess.run([cli] + args + ["--quiet"], cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, timeout=600)
    if result.returncode not in (0, 1):
        raise RuntimeError(f"vibroimpact {' '.join(args)}: exit {result.returncode}\n{result.stderr}")


def make_reports(cli, source, work):
    ex = os.path.join(source, "examples")
    short_design = os.path.join(work, "design_spec.toml")
    # A design spec of the example, small enough for a test: few envelope points, a 2 x 2 grid.
    with open(os.path.join(ex, "paper_design.toml")) as f:
        spec = f.read()
    spec = spec.replace('case = "paper_design_machine.toml"', f'case = "{os.path.join(ex, "paper_design_machine.toml")}"')
    spec = spec.replace("mass_points = 16", "mass_points = 2").replace("frequency_points = 5", "frequency_points = 2")
    spec = spec.replace("mass_points = 6", "mass_points = 2").replace("frequency_points = 3", "frequency_points = 2")
    spec = spec.replace("points = 16", "points = 2").replace("points = 5\n", "points = 2\n")
    with open(short_design, "w") as f:
        f.write(spec)
    reports = {
        "simulate": (["simulate", os.path.join(ex, "paper_dual_spring.toml"), "-o", "simulate"], "simulate"),
        "regime": (["regime", os.path.join(ex, "paper_dual_spring.toml"), "-o", "regime"], "regime"),
        "sweep": (["sweep", os.path.join(ex, "paper_dual_spring.toml"), "--vary", "support.offset=20mm:40mm:3",
                   "--vary", "support.extra_stiffness=15840kN/m:31680kN/m:2", "--starts", "2", "-o", "sweep"],
                  "sweep"),
        "design": (["design", short_design, "--no-loads", "-o", "design"], "design"),
        "identify": (["identify", os.path.join(ex, "paper_taylor_contact.toml"), "--measured",
                      os.path.join(ex, "measured_paper_motion.csv"), "--fit", "contact.alpha_10,contact.alpha_01",
                      "-o", "identify"], "identify"),
    }
    for kind, (args, folder) in reports.items():
        run(cli, args, work)
    return {kind: os.path.join(work, folder, "report.html") for kind, (args, folder) in reports.items()}


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    cli, source, work = sys.argv[1:]
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        print("chromium not installed (scripts/install-deps.sh installs it): skipped")
        return 77
    if os.path.isdir(work):
        shutil.rmtree(work)
    os.makedirs(work)
    failed = 0
    # The checker must see what it checks: a page with a missing image, a console error and a
    # request to the network fails on all three.
    bad = os.path.join(work, "broken.html")
    with open(bad, "w") as f:
        f.write('<!DOCTYPE html><html><head><title>broken</title></head><body><table></table><figure>'
                '<img src="missing.png"></figure><script>console.error("deliberate");'
                'fetch("http://192.0.2.1/").catch(() => {});</script></body></html>')
    problems, _ = check_report(chromium, bad, os.path.join(work, "broken.png"))
    seen = {"image": any("image not loaded" in p for p in problems),
            "console": any("console error" in p for p in problems),
            "network": any("network request" in p for p in problems)}
    print(f"self-check on a broken page: {seen}")
    if not all(seen.values()):
        print("the checker does not see every kind of failure")
        return 1
    for kind, html in make_reports(cli, source, work).items():
        if not os.path.isfile(html):
            print(f"{kind}: no report.html at {html}")
            failed += 1
            continue
        problems, state = check_report(chromium, html, os.path.join(work, f"{kind}.png"))
        print(f"{kind}: {len(state['images'])} images, {state['tables']} tables, "
              f"{'ok' if not problems else 'FAILED'} (screenshot {os.path.join(work, kind + '.png')})")
        for p in problems:
            print(f"  {p}")
        failed += bool(problems)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
