"""The dashboard of `sphd --http` in a real browser (headless Chromium through chromium-driver and
python3-selenium, which scripts/test.sh installs), and its API and WebSocket without one.

It checks that the API and the WebSocket refuse requests without the token (401), logs in
through the form, sees a running job in the list, watches its C_D and t change on its page,
restarts sphd and sees the plot resume with neither a gap nor a duplicate point (against the
daemon's stored stream), submits a bad case and sees the error's JSON Pointer, cancels the job
with the page's button, keeps 64 WebSockets subscribed at once, and lays out at phone width.
Screenshots go to $SPH_SCREENSHOTS (default: a temp folder, printed at the end).

Usage: dashboard_test.py SPHD   (from the project root). Without the browser it checks the API
and the WebSockets, then exits 77 (skipped).
"""

from __future__ import annotations

import base64
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from pathlib import Path

SKIP = 77
ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "client" / "python"))
from sph_client import Client  # noqa: E402

CHROMIUM, DRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"
try:
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By
except ImportError:
    webdriver = None
HAVE_BROWSER = webdriver is not None and os.path.exists(CHROMIUM) and os.path.exists(DRIVER)

SPHD = sys.argv[1]
work = Path(tempfile.mkdtemp(prefix="sph-dashboard."))
shots = Path(os.environ.get("SPH_SCREENSHOTS") or work / "screenshots")
shots.mkdir(parents=True, exist_ok=True)
data = work / "data"
procs: list[subprocess.Popen[bytes]] = []


def fail(msg: str) -> None:
    for p in procs:
        if p.poll() is None:
            p.kill()
    print("FAIL:", msg)
    log = data / "sphd.log"
    if log.exists():
        print(log.read_text()[-2000:])
    sys.exit(1)


def check(cond: bool, msg: str) -> None:
    if not cond:
        fail(msg)


def free_port() -> int:
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


HTTP = free_port()
BASE = f"http://127.0.0.1:{HTTP}"


def start_sphd() -> subprocess.Popen[bytes]:
    ep = data / "endpoint"
    if ep.exists():
        ep.unlink()
    data.mkdir(parents=True, exist_ok=True)
    p = subprocess.Popen([SPHD, "--listen", "127.0.0.1:0", "--data", str(data), "--threads", "1",
                          "--checkpoint-interval", "5", "--http", f"127.0.0.1:{HTTP}"],
                         stdout=open(work / "sphd.out", "ab"), stderr=subprocess.STDOUT)
    procs.append(p)
    for _ in range(400):
        if ep.exists() and ep.read_text().strip():
            return p
        check(p.poll() is None, "sphd --http exited at start: " + (work / "sphd.out").read_text()[-400:])
        time.sleep(0.05)
    fail("sphd did not write its endpoint")


def stop_sphd(p: subprocess.Popen[bytes]) -> None:
    p.send_signal(signal.SIGTERM)
    check(p.wait(timeout=60) == 0, "sphd did not stop cleanly")


def http(path: str, token: str | None = None, method: str = "GET", body=None):
    req = urllib.request.Request(BASE + path, method=method,
                                 data=None if body is None else json.dumps(body).encode())
    if token:
        req.add_header("Authorization", "Bearer " + token)
    if body is not None:
        req.add_header("Content-Type", "application/json")
    try:
        with urllib.request.urlopen(req, timeout=10) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


def ws_upgrade(protocols: str | None) -> tuple[socket.socket, int, bytes]:
    """A WebSocket handshake on /ws by hand: the socket, the status and what came after."""
    s = socket.create_connection(("127.0.0.1", HTTP), timeout=10)
    key = base64.b64encode(os.urandom(16)).decode()
    lines = [f"GET /ws HTTP/1.1", f"Host: 127.0.0.1:{HTTP}", "Upgrade: websocket",
             "Connection: Upgrade", f"Sec-WebSocket-Key: {key}", "Sec-WebSocket-Version: 13"]
    if protocols:
        lines.append(f"Sec-WebSocket-Protocol: {protocols}")
    s.sendall(("\r\n".join(lines) + "\r\n\r\n").encode())
    buf = b""
    while b"\r\n\r\n" not in buf:
        chunk = s.recv(4096)
        if not chunk:
            break
        buf += chunk
    head, _, rest = buf.partition(b"\r\n\r\n")
    return s, int(head.split()[1]), rest


def ws_send(s: socket.socket, obj) -> None:
    payload = json.dumps(obj).encode()
    mask = os.urandom(4)
    n = len(payload)
    header = bytes([0x81]) + (bytes([0x80 | n]) if n < 126 else bytes([0x80 | 126]) + n.to_bytes(2, "big"))
    s.sendall(header + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))


def ws_messages(s: socket.socket, rest: bytes, want: int, timeout: float) -> list[dict]:
    """Reads text frames (server frames are unmasked) until `want` messages or the timeout."""
    buf, out = bytearray(rest), []
    deadline = time.monotonic() + timeout
    while len(out) < want and time.monotonic() < deadline:
        while len(buf) >= 2:
            n, off = buf[1] & 0x7F, 2
            if n == 126:
                if len(buf) < 4:
                    break
                n, off = int.from_bytes(buf[2:4], "big"), 4
            elif n == 127:
                if len(buf) < 10:
                    break
                n, off = int.from_bytes(buf[2:10], "big"), 10
            if len(buf) < off + n:
                break
            op, payload = buf[0] & 0x0F, bytes(buf[off:off + n])
            del buf[:off + n]
            if op == 1:
                out.append(json.loads(payload))
        s.settimeout(max(0.05, deadline - time.monotonic()))
        try:
            chunk = s.recv(65536)
        except TimeoutError:
            break
        if not chunk:
            break
        buf += chunk
    return out


p = start_sphd()
token = (data / "token").read_text().strip()
cli = Client(server=(data / "endpoint").read_text().strip(), token=token)

# ---- the door is locked without the token ----
status, page = http("/")
check(status == 200 and b"<html" in page, f"GET / answered {status}")
for path in ("/api/jobs", "/api/jobs/job-1", "/api/server"):
    for t in (None, "0" * 64):
        status, _ = http(path, t)
        check(status == 401, f"GET {path} with token {t!r} answered {status}, not 401")
status, _ = http("/api/jobs?token=" + token)
check(status == 401, "a token in the query string must not be accepted")
for protocols in (None, "sph.jsonrpc", "sph.jsonrpc, bearer." + "0" * 64):
    s, status, _ = ws_upgrade(protocols)
    s.close()
    check(status == 401, f"a WebSocket upgrade offering {protocols!r} answered {status}, not 401")
status, body = http("/api/jobs", token)
check(status == 200 and json.loads(body) == {"jobs": []}, f"GET /api/jobs with the token: {status}")

# ---- the API: the same handlers and errors as JSON-RPC ----
bad = json.loads((ROOT / "cases" / "taylor_green.json").read_text())
bad["dx"] = -1
status, body = http("/api/jobs", token, "POST", {"case": bad})
err = json.loads(body)["error"]
check(status == 400 and err["code"] == 1004 and err["message"] == "/dx: must be > 0"
      and err["data"] == {"path": "/dx"}, f"POST /api/jobs with a bad case: {status} {err}")
status, body = http("/api/jobs/job-99", token)
check(status == 404 and json.loads(body)["error"]["code"] == 1002, f"an unknown job: {status}")

cyl = json.loads((ROOT / "cases" / "cylinder_re100.json").read_text())
cyl["dx"] = 0.2
cyl["end_time"] = 40.0
cyl["output"] = {"every": 0.1, "snapshot_every": 0.5}
status, body = http("/api/jobs", token, "POST", {"case": cyl, "priority": 2})
check(status == 200, f"POST /api/jobs: {status} {body[:200]}")
job = json.loads(body)["job_id"]
for _ in range(600):
    if cli.get(job)["state"] == "running" and cli.get(job)["latest_seq"] > 3:
        break
    time.sleep(0.2)
check(cli.get(job)["state"] == "running", f"{job} is not running")

# ---- the WebSocket speaks the same JSON-RPC, and bad input gets errors, not a dead server ----
s, status, rest = ws_upgrade("sph.jsonrpc, bearer." + token)
check(status == 101, f"an authorised WebSocket upgrade answered {status}")
ws_send(s, {"jsonrpc": "2.0", "id": 7, "method": "job.get", "params": {"job_id": "job-99"}})
ws_send(s, {"jsonrpc": "2.0", "id": 8, "method": "job.subscribe", "params": {"after_seq": -1}})
ws_send(s, "not an object")
msgs = ws_messages(s, rest, 3, 10)
check([m.get("id") for m in msgs] == [7, 8, None], f"WebSocket replies {msgs}")
check(msgs[0]["error"]["code"] == 1002 and msgs[1]["error"]["code"] == -32602
      and msgs[2]["error"]["code"] == -32600, f"WebSocket errors {msgs}")
s.close()
s, status, rest = ws_upgrade("sph.jsonrpc, bearer." + token)
ws_send(s, {"jsonrpc": "2.0", "id": 1, "method": "x", "params": {"pad": "x" * 60000}})
s.close()  # (a frame below the limit: answered, then the peer leaves mid-reply)
status, _ = http("/api/server", token)
check(status == 200 and p.poll() is None, "sphd stopped answering after a WebSocket went away")

# ---- 64 WebSockets subscribed at once, the pages still served ----
sockets = []
for i in range(64):
    s, status, rest = ws_upgrade("sph.jsonrpc, bearer." + token)
    check(status == 101, f"WebSocket {i} answered {status}")
    ws_send(s, {"jsonrpc": "2.0", "id": 1, "method": "job.subscribe", "params": {"job_id": job}})
    sockets.append((s, rest))
status, _ = http("/api/jobs", token)
check(status == 200, "the API stops answering with 64 WebSockets open")
for i, (s, rest) in enumerate(sockets):
    msgs = ws_messages(s, rest, 4, 20)
    check(len(msgs) >= 4 and msgs[0].get("id") == 1 and "latest_seq" in msgs[0].get("result", {}),
          f"WebSocket {i} got {msgs[:2]}")
    events = [m["params"]["seq"] for m in msgs[1:] if m.get("method") == "job.event"]
    check(events == list(range(1, len(events) + 1)), f"WebSocket {i} stream starts {events[:5]}")
    s.close()

# ---- the browser ----
if not HAVE_BROWSER:
    stop_sphd(p)
    print("the API and WebSocket checks passed; the browser's are skipped: they need chromium, "
          "chromium-driver and python3-selenium (scripts/test.sh installs them)")
    sys.exit(SKIP)
opts = webdriver.ChromeOptions()
for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
          "--window-size=1280,900"):
    opts.add_argument(a)
opts.binary_location = CHROMIUM
drv = webdriver.Chrome(service=Service(executable_path=DRIVER), options=opts)


def find(testid: str):
    found = drv.find_elements(By.CSS_SELECTOR, f'[data-testid="{testid}"]')
    return found[0] if found else None


def number(testid: str) -> float | None:
    e = find(testid)
    try:
        return float(e.text.strip()) if e else None
    except ValueError:
        return None


def until(what: str, cond, timeout: float = 60.0, shot: str = "timeout"):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            v = cond()
        except Exception:
            v = None
        if v:
            return v
        time.sleep(0.1)
    drv.save_screenshot(str(shots / f"{shot}.png"))
    fail(f"{what} within {timeout} s (screenshot {shots}/{shot}.png)")


try:
    # Log in through the form.
    drv.get(BASE + "/")
    until("the login form", lambda: find("token-input") and find("token-input").is_displayed())
    find("token-input").send_keys("wrong")
    find("login").click()
    until("a refused token is reported", lambda: "refused" in find("login-error").text)
    find("token-input").clear()
    find("token-input").send_keys(token)
    find("login").click()
    row = until("the running job in the list", lambda: drv.find_elements(
        By.CSS_SELECTOR, f'[data-testid="job-row"][data-job="{job}"] [data-testid="state"]'))
    until("the job shown as running", lambda: row[0].text == "running" or drv.find_element(
        By.CSS_SELECTOR, f'[data-testid="job-row"][data-job="{job}"] [data-testid="state"]').text
        == "running")
    check("#token" not in drv.current_url and token not in drv.current_url, "the token is in the URL")
    drv.save_screenshot(str(shots / "jobs.png"))

    # The job page by a link with the token in the fragment (a fresh browser state).
    drv.execute_script("localStorage.clear()")
    drv.get(f"{BASE}/jobs/{job}#token={token}")
    first = until("numeric t and C_D", lambda: (number("t"), number("cd"))
                  if None not in (number("t"), number("cd")) else None)
    later = until("t and C_D changing live", lambda: (number("t"), number("cd"))
                  if number("t") > first[0] and number("cd") != first[1] else None)
    check(token not in drv.current_url, "the token stays in the address bar")
    check(number("cl") is not None, "no numeric C_L")
    until("diagnostics", lambda: "kinetic_energy" in find("diagnostics").text)
    until("a snapshot link", lambda: find("snapshots").find_elements(By.CSS_SELECTOR, "a"))
    drv.save_screenshot(str(shots / "job.png"))

    # Restart the daemon under the open page: the plot resumes without gap or duplicate.
    before = drv.execute_script("return window.sphStream.points.length")
    stop_sphd(p)
    until("the page noticing the lost connection", lambda: "reconnect" in find("connection").text, 20)
    p = start_sphd()
    cli = Client(server=(data / "endpoint").read_text().strip(), token=token)  # a new TCP port
    t_before = number("t")
    until("the plot resuming after the restart", lambda: number("t") > t_before + 0.3, 120)
    stream = drv.execute_script("return window.sphStream")
    check(len(stream["points"]) > before, "no new points after the restart")
    seqs = stream["seqs"]
    check(seqs == list(range(1, len(seqs) + 1)), f"the page's stream has a gap or a duplicate")
    ts = [pt["t"] for pt in stream["points"]]
    check(all(a < b for a, b in zip(ts, ts[1:])), "the plot's sample times do not strictly increase")
    stored = []
    for ev in cli.events(job):
        if ev["seq"] > seqs[-1]:
            break
        if ev["kind"] == "sample":
            stored.append((ev["t"], ev["bodies"][0]["cd"] if ev.get("bodies") else None))
    drawn = [(pt["t"], pt["cd"]) for pt in stream["points"]]
    check(drawn == stored, f"the plot is not the stored stream ({len(drawn)} vs {len(stored)} points)")
    check(cli.get(job)["resumes"] >= 1, "the job was not resumed")

    # Phone width: nothing wider than the screen.
    drv.set_window_size(390, 844)
    time.sleep(0.5)
    overflow = drv.execute_script(
        "return document.documentElement.scrollWidth - document.documentElement.clientWidth")
    check(overflow <= 1, f"the job page is {overflow} px wider than a phone")
    drv.save_screenshot(str(shots / "job-phone.png"))
    drv.set_window_size(1280, 900)

    # Cancel with the button.
    find("cancel").click()
    until("the job cancelled", lambda: find("job-state").text == "cancelled", 60)

    # Submit a bad case, then a good one.
    drv.get(BASE + "/submit")
    box = until("the submit form", lambda: find("case-text"))
    drv.execute_script("arguments[0].value = arguments[1]", box, json.dumps(bad))
    find("submit").click()
    until("the error's path", lambda: find("error-path").text == "/dx")
    check(find("submit-error").text == "/dx: must be > 0", f"message {find('submit-error').text!r}")
    drv.save_screenshot(str(shots / "submit-error.png"))
    good = json.loads((ROOT / "cases" / "taylor_green.json").read_text())
    good.update({"dx": 0.05, "end_time": 0.2})
    drv.execute_script("arguments[0].value = arguments[1]", box, json.dumps(good))
    find("submit").click()
    until("the new job's page", lambda: "/jobs/job-" in drv.current_url)
    until("the new job succeeding", lambda: find("job-state").text == "succeeded", 120)
finally:
    drv.quit()

stop_sphd(p)
print(f"dashboard: 401 without token, C_D {first} -> {later}, resumed after restart with "
      f"{len(seqs)} contiguous events, 64 WebSockets; screenshots in {shots}")
shutil.rmtree(data, ignore_errors=True)
