#!/usr/bin/python3
"""The dashboard in a real browser (issue 17).

Starts `bondline serve` on 127.0.0.1 (a scratch journal, a bearer token, the
bridge scenario with a short resin cure, a fast real-time factor), loads the
page in Debian's headless Chromium through chromedriver, and drives it as an
operator would: types the token, submits a mission with the page's form, sees
it reach the cure with the manipulator's force in the chart, pauses and
resumes it with the page's buttons, and sees it complete; then aborts a
second mission from the page. Fails on any browser
console error, on any request the page makes outside its origin, and when a
step does not happen within its bound (explicit waits, no sleeps).

Chromium runs as root (CI): --no-sandbox, --headless=new,
--disable-dev-shm-usage; it sends nothing off the host (no background
networking, component updates, sync, metrics, and no host name resolves but
127.0.0.1).
"""

import argparse
import json
import os
import queue
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import urllib.error
import urllib.request

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.common.exceptions import StaleElementReferenceException
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

ARGUMENTS = None

TOKEN = "dashboard-test-token"
MISSION_ID = "browser-1"
CURE_S = 60.0          # the mission's cure and the test resin's (mission time)
FORCE_N = 5.0          # the mission's reference force
FORCE_MARGIN_N = 1.0   # the held force's median within this of the reference
START_TIMEOUT_S = 60   # wall time: serve listening and its fleet connected
STEP_TIMEOUT_S = 90    # wall time: any one step of the mission (reaching the cure, completing)
UI_TIMEOUT_S = 10      # wall time: the page reacting to a click


def short_cure_scenario(source_dir, path):
    """bridge_mission.yaml with the resin's (and its own mission's) cure shortened."""
    with open(os.path.join(source_dir, "configs", "scenarios", "bridge_mission.yaml"), encoding="utf-8") as source:
        text = source.read()
    if "cure_s: 300" not in text:
        raise RuntimeError("bridge_mission.yaml has no 'cure_s: 300' any more")
    with open(path, "w", encoding="utf-8") as target:
        target.write(text.replace("cure_s: 300", f"cure_s: {CURE_S:g}"))
    return path


class ServeProcess:
    """`bondline serve` on a free port of 127.0.0.1; stderr to a log file."""

    def __init__(self, bondline, directory, scenario, real_time_factor):
        self.log_path = os.path.join(directory, "serve.log")
        self.log = open(self.log_path, "wb")
        self.process = subprocess.Popen(
            [bondline, "serve", "--listen", "127.0.0.1:0", "--journal", os.path.join(directory, "journal.sqlite"),
             "--scenario", scenario, "--rtf", str(real_time_factor), "--token", TOKEN, "--quiet"],
            stdout=subprocess.PIPE, stderr=self.log, stdin=subprocess.DEVNULL)
        lines = queue.Queue()
        threading.Thread(target=lambda: [lines.put(line) for line in self.process.stdout], daemon=True).start()
        prefix = b"bondline serve: listening on 127.0.0.1:"
        deadline = time.monotonic() + START_TIMEOUT_S
        self.port = None
        while self.port is None and time.monotonic() < deadline:
            try:
                line = lines.get(timeout=max(0.01, deadline - time.monotonic()))
            except queue.Empty:
                break
            if line.startswith(prefix):
                self.port = int(line[len(prefix):].strip())
        if self.port is None:
            self.stop()
            raise RuntimeError(f"bondline serve did not listen within {START_TIMEOUT_S} s:\n{self.stderr()}")
        self.base = f"http://127.0.0.1:{self.port}"

    def request(self, method, path, body=None, token=None):
        """(status, parsed JSON body) of one request to the server."""
        headers = {"Content-Type": "application/json"} if body is not None else {}
        if token:
            headers["Authorization"] = f"Bearer {token}"
        data = json.dumps(body).encode() if body is not None else None
        request = urllib.request.Request(self.base + path, data=data, headers=headers, method=method)
        try:
            with urllib.request.urlopen(request, timeout=10) as response:
                return response.status, json.loads(response.read() or b"null")
        except urllib.error.HTTPError as error:
            return error.code, json.loads(error.read() or b"null")

    def wait_until_ready(self):
        deadline = time.monotonic() + START_TIMEOUT_S
        while time.monotonic() < deadline:
            if self.request("GET", "/v1/health")[0] == 200:
                return
            if self.process.poll() is not None:
                break
            time.sleep(0.1)  # polling the server's readiness, not a correctness wait
        raise RuntimeError(f"bondline serve's fleet did not connect within {START_TIMEOUT_S} s:\n{self.stderr()}")

    def stderr(self):
        self.log.flush()
        with open(self.log_path, encoding="utf-8", errors="replace") as log:
            return log.read()[-4000:]

    def stop(self):
        """SIGTERM; the exit code (serve exits 0 on a clean stop)."""
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self.log.close()
        self.process.stdout.close()
        return self.process.returncode


def start_browser(directory):
    options = webdriver.ChromeOptions()
    options.binary_location = ARGUMENTS.chromium
    for flag in [
        "--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--disable-gpu",
        "--window-size=1500,1100", f"--user-data-dir={os.path.join(directory, 'chromium-profile')}",
        # Nothing off the host: no background traffic, and no name resolves but loopback.
        "--disable-background-networking", "--disable-component-update", "--disable-sync",
        "--disable-default-apps", "--disable-extensions", "--disable-domain-reliability",
        "--disable-client-side-phishing-detection", "--disable-breakpad", "--metrics-recording-only",
        "--no-first-run", "--no-default-browser-check", "--no-pings", "--password-store=basic",
        "--no-proxy-server", "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
        "--disable-features=Translate,OptimizationHints,MediaRouter,DialMediaRouteProvider,"
        "AutofillServerCommunication,CertificateTransparencyComponentUpdater",
    ]:
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    # The driver named explicitly: Selenium never looks for (or downloads) one.
    service = Service(executable_path=ARGUMENTS.chromedriver, log_path=os.path.join(directory, "chromedriver.log"))
    driver = webdriver.Chrome(service=service, options=options)
    driver.set_page_load_timeout(30)
    driver.set_script_timeout(10)
    return driver


class DashboardInABrowser(unittest.TestCase):
    def setUp(self):
        self.scratch = tempfile.mkdtemp(prefix="bondline-dashboard-browser-")
        directory = self.scratch
        scenario = short_cure_scenario(ARGUMENTS.source_dir, os.path.join(directory, "short_cure.yaml"))
        self.serve = ServeProcess(ARGUMENTS.bondline, directory, scenario, ARGUMENTS.rtf)
        self.addCleanup(self.stop_serve)
        self.serve.wait_until_ready()
        self.driver = start_browser(directory)
        self.addCleanup(self.driver.quit)
        self.console = []

    def stop_serve(self):
        code = self.serve.stop()
        if os.environ.get("BONDLINE_KEEP_SCRATCH") == "1":
            print(f"  kept {self.scratch} (serve.log, chromedriver.log, the journal)")
        else:
            shutil.rmtree(self.scratch, ignore_errors=True)
        self.assertEqual(code, 0, "bondline serve did not stop cleanly")

    # --- the page ---

    def script(self, text, *arguments):
        return self.driver.execute_script(text, *arguments)

    def wait_for(self, what, condition, timeout):
        """Waits for condition(driver) to be truthy; fails naming `what` and the page's state."""
        started = time.monotonic()
        try:
            # The page re-renders its tables: an element read while it is replaced is read again.
            value = WebDriverWait(self.driver, timeout, poll_frequency=0.1,
                                  ignored_exceptions=[StaleElementReferenceException]).until(condition)
        except Exception:  # the timeout, or the page gone
            self.fail(f"{what}: not within {timeout} s; page: {self.page_state()}\nserve:\n{self.serve.stderr()}")
        self.collect_console()
        print(f"  {what}: {time.monotonic() - started:.1f} s", flush=True)
        return value

    def text_of(self, element_id):
        return self.driver.find_element(By.ID, element_id).text

    def force_samples(self):
        return self.script("const chart = Chart.getChart('force-chart');"
                           "return chart.data.datasets.find(d => d.label === 'force').data.map(p => [p.x, p.y]);")

    def page_state(self):
        try:
            return json.dumps({"state": self.text_of("mission-state"), "outcome": self.text_of("mission-outcome"),
                               "countdown": self.text_of("cure-countdown"), "samples": len(self.force_samples()),
                               "submit": self.text_of("submit-result"), "command": self.text_of("command-result"),
                               "service": self.text_of("service-status"), "stream": self.text_of("stream-status")})
        except Exception as error:  # the page itself failed
            return f"unreadable ({error})"

    def collect_console(self):
        self.console.extend(self.driver.get_log("browser"))

    def click(self, element_id):
        button = self.driver.find_element(By.ID, element_id)
        self.wait_for(f"#{element_id} enabled", lambda driver: button.is_enabled(), UI_TIMEOUT_S)
        button.click()

    def fill(self, name, value):
        field = self.driver.find_element(By.CSS_SELECTOR, f"#submit-form [name={name}]")
        field.clear()
        field.send_keys(value)

    # --- the test ---

    def test_missions_submitted_paused_resumed_completed_and_aborted_through_the_page(self):
        serve = self.serve
        # The token is enforced: without it the service refuses the submission.
        status, _ = serve.request("POST", "/v1/missions", {"site": "pier-wall"})
        self.assertEqual(status, 401)

        self.driver.get(serve.base + "/")
        self.wait_for("the page built its views", lambda driver: self.script(
            "return window.bondlineDashboard !== undefined && Chart.getChart('top-view') !== undefined &&"
            " document.querySelectorAll('#submit-form select[name=site] option').length > 0"), UI_TIMEOUT_S)
        self.wait_for("the event stream is live", lambda driver: self.text_of("stream-status") == "events: live",
                      UI_TIMEOUT_S)
        self.wait_for("the fleet is shown", lambda driver: len(self.driver.find_elements(
            By.CSS_SELECTOR, "#fleet-table tbody tr")) == 2 and "alive" in self.text_of("fleet-table"), UI_TIMEOUT_S)
        # The bridge views hold the three elements of the reference bridge and the two sites.
        top = self.script("return Chart.getChart('top-view').data.datasets.map(d => [d.kind, d.label, d.data.length]);")
        self.assertEqual(sorted(label for kind, label, _ in top if kind == "bridge"), ["deck", "girder", "pier_wall"])
        self.assertIn(["sites", "sites", 2], top)

        self.driver.find_element(By.ID, "token").send_keys(TOKEN)
        self.fill("id", MISSION_ID)
        self.fill("cure_s", f"{CURE_S:g}")
        self.fill("force_n", f"{FORCE_N:g}")
        self.driver.find_element(By.ID, "submit-button").click()
        self.wait_for("the submission answered", lambda driver: f"submitted {MISSION_ID}" in self.text_of("submit-result"),
                      UI_TIMEOUT_S)
        self.wait_for("the mission is listed", lambda driver: MISSION_ID in self.text_of("mission-table"), UI_TIMEOUT_S)
        self.assertEqual(self.text_of("selected-id"), MISSION_ID)

        # The cure: the manipulator's force in the chart, near the reference and inside the resin's window.
        self.wait_for("the cure", lambda driver: self.text_of("mission-state").startswith("cure"), STEP_TIMEOUT_S)
        self.wait_for("force data in the chart", lambda driver: len(self.force_samples()) >= 4, STEP_TIMEOUT_S)
        reference = self.script("return Chart.getChart('force-chart').data.datasets[1].data.map(p => p.y);")
        self.assertEqual(reference, [FORCE_N, FORCE_N])
        window = self.script("return Chart.getChart('force-chart').data.datasets.slice(2).map(d => d.data[0].y);")
        self.assertEqual(window, [1.0, 25.0])  # bridge_mission.yaml's resin

        self.click("pause-button")
        self.wait_for("paused", lambda driver: self.text_of("mission-state") == "paused", UI_TIMEOUT_S)
        self.assertIn("pause: browser-1 is paused", self.text_of("command-result"))
        self.assertIn("paused", self.text_of("cure-countdown"))
        # Paused in the cure, the sensor is still pressed: the force keeps coming.
        paused_samples = len(self.force_samples())
        self.wait_for("force while paused", lambda driver: len(self.force_samples()) >= paused_samples + 3,
                      STEP_TIMEOUT_S)
        self.wait_for("the pause in the state path",
                      lambda driver: "command: pause" in self.text_of("state-path"), UI_TIMEOUT_S)
        self.click("resume-button")
        # The cure counts on while paused (the sensor stays pressed): resumed, it may be owed nothing more.
        self.wait_for("resumed", lambda driver: self.text_of("mission-state") != "paused", UI_TIMEOUT_S)
        self.assertIn("resume: browser-1 is ", self.text_of("command-result"))

        self.wait_for("completed", lambda driver: self.text_of("mission-outcome") == "completed", STEP_TIMEOUT_S)
        samples = self.force_samples()
        print("  samples (s into the cure, N): " + ", ".join(f"({t:.2f}, {f:.2f})" for t, f in samples))
        forces = [force for _, force in samples]
        held = statistics.median(forces)
        print(f"  {len(forces)} force samples, median {held:.2f} N, min {min(forces):.2f} N, max {max(forces):.2f} N")
        self.assertLess(abs(held - FORCE_N), FORCE_MARGIN_N)
        self.assertTrue(all(1.0 <= force <= 25.0 for force in forces), "a sample outside the resin's window")
        self.wait_for("the timeline holds every phase", lambda driver: self.script(
            "return Chart.getChart('phase-chart').data.labels.filter(l => !l.startsWith('paused')).join(' ');")
            == "preflight spray detect approach contact cure detach", UI_TIMEOUT_S)
        path = self.text_of("state-path")
        for step in ["submitted", "cure/hold", "command: resume", "finished: completed"]:
            self.assertIn(step, path)
        self.wait_for("the list shows it completed", lambda driver: "completed" in self.script(
            "const row = document.querySelector(`#mission-table tr[data-id='${arguments[0]}']`);"
            "return row ? row.textContent : '';", MISSION_ID), UI_TIMEOUT_S)
        status, view = serve.request("GET", f"/v1/missions/{MISSION_ID}")
        self.assertEqual((status, view["outcome"], len(view["pauses"])), (200, "completed", 1))

        # A second mission, aborted from the page with a reason while it flies.
        self.fill("id", "browser-2")
        self.driver.find_element(By.ID, "submit-button").click()
        self.wait_for("the second mission selected", lambda driver: self.text_of("selected-id") == "browser-2",
                      UI_TIMEOUT_S)
        self.wait_for("the second mission flies", lambda driver: self.text_of("mission-state").startswith("spray"),
                      STEP_TIMEOUT_S)
        self.driver.find_element(By.ID, "abort-reason").send_keys("operator test")
        self.click("abort-button")
        self.wait_for("aborted", lambda driver: self.text_of("mission-outcome") == "aborted", UI_TIMEOUT_S)
        self.assertIn("operator test", self.text_of("mission-reason"))
        self.wait_for("the abort in the state path",
                      lambda driver: "command: abort (operator test)" in self.text_of("state-path"), UI_TIMEOUT_S)
        self.assertTrue(self.driver.find_element(By.ID, "abort-button").get_attribute("disabled"))
        self.assertEqual(self.text_of("mission-outcome"), "aborted", "an older answer shown over the abort's")
        status, view = serve.request("GET", "/v1/missions/browser-2")
        self.assertEqual((status, view["outcome"]), (200, "aborted"))

        # Everything the page loaded came from its own origin.
        origins = self.script("return performance.getEntriesByType('resource').map(e => new URL(e.name).origin);")
        self.assertEqual(set(origins), {serve.base})
        self.collect_console()
        errors = [entry for entry in self.console if entry.get("level") == "SEVERE"]
        self.assertEqual(errors, [], "console errors")


def main():
    global ARGUMENTS
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bondline", required=True)
    parser.add_argument("--source-dir", required=True)
    parser.add_argument("--chromium", default="/usr/bin/chromium")
    parser.add_argument("--chromedriver", default="/usr/bin/chromedriver")
    parser.add_argument("--rtf", type=float, default=10.0)
    ARGUMENTS, rest = parser.parse_known_args()
    for program in (ARGUMENTS.bondline, ARGUMENTS.chromium, ARGUMENTS.chromedriver):
        if not os.access(program, os.X_OK):
            sys.exit(f"dashboard_browser_test: {program} is not there (scripts/setup.sh installs chromium and "
                     "chromium-driver)")
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)


if __name__ == "__main__":
    main()
