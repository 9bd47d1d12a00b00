"""A real sphd for the client's tests: started on loopback in a fresh data folder, found the
way a user's client finds it ($XDG_DATA_HOME/sph/endpoint and token). SPHD names the binary."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / "client" / "python"))


class Daemon:
    def __init__(self, binary: str, xdg: Path) -> None:
        self.binary = binary
        self.data = xdg / "sph"
        self.proc: subprocess.Popen[bytes] | None = None

    def start(self, *extra: str) -> None:
        endpoint = self.data / "endpoint"
        if endpoint.exists():
            endpoint.unlink()
        self.data.mkdir(parents=True, exist_ok=True)
        log = open(self.data / "sphd.out", "ab")
        self.proc = subprocess.Popen(
            [self.binary, "--listen", "127.0.0.1:0", "--data", str(self.data), "--threads", "1",
             "--checkpoint-interval", "2", *extra], stdout=log, stderr=subprocess.STDOUT)
        for _ in range(400):
            if endpoint.exists() and endpoint.read_text().strip():
                return
            if self.proc.poll() is not None:
                raise RuntimeError("sphd exited: " + (self.data / "sphd.out").read_text()[-400:])
            time.sleep(0.05)
        raise RuntimeError("sphd did not write its endpoint")

    def stop(self) -> None:
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=60)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.proc = None

    @property
    def server(self) -> str:
        return (self.data / "endpoint").read_text().strip()

    @property
    def token(self) -> str:
        return (self.data / "token").read_text().strip()


@pytest.fixture
def daemon(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    binary = os.environ.get("SPHD")
    if not binary:
        pytest.skip("set SPHD to the sphd binary (CTest does)")
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path))
    monkeypatch.delenv("SPH_SERVER", raising=False)
    monkeypatch.delenv("SPH_TOKEN", raising=False)
    d = Daemon(binary, tmp_path)
    d.start()
    yield d
    d.stop()


def small_case() -> dict:
    case = json.loads((ROOT / "cases" / "taylor_green.json").read_text())
    case.update({"dx": 0.05, "end_time": 0.3})
    case["output"] = {"every": 0.01, "snapshot_every": 0.1}
    return case


def long_case() -> dict:
    case = json.loads((ROOT / "cases" / "taylor_green.json").read_text())
    case.update({"dx": 0.02, "end_time": 50.0})
    case["output"] = {"every": 0.01, "snapshot_every": 100.0}
    return case
