"""sph_client against a real sphd (conftest.py starts it)."""

from __future__ import annotations

import hashlib
import json
import time
from pathlib import Path

import pytest
from conftest import long_case, small_case

from sph_client import ChecksumError, Client, ConnectionLost, RemoteError, resolve_target
from sph_client.client import parse_endpoint


def test_finds_server_and_token_like_sphctl(tmp_path: Path) -> None:
    data = tmp_path / "sph"
    data.mkdir()
    (data / "token").write_text("abc\n")
    env = {"XDG_DATA_HOME": str(tmp_path), "HOME": "/nowhere"}
    assert resolve_target(env=env) == (data / "endpoint", "abc")
    assert resolve_target("h:1", "t", env) == (("h", 1), "t")
    env_set = dict(env, SPH_SERVER="[::1]:7", SPH_TOKEN="x")
    assert resolve_target(env=env_set) == (("::1", 7), "x")
    assert resolve_target(env={"HOME": str(tmp_path / "home")}, token="t") == (
        tmp_path / "home" / ".local" / "share" / "sph" / "endpoint", "t")
    with pytest.raises(ConnectionLost, match="no local sphd"):
        resolve_target(env={"HOME": str(tmp_path / "empty")})
    for bad in ("nohost", "h:0", "h:x", "::1:5"):
        with pytest.raises(ValueError):
            parse_endpoint(bad)
    assert parse_endpoint(":99") == ("127.0.0.1", 99)


def test_submit_get_list_cancel_delete(daemon) -> None:
    cli = Client()  # finds the daemon through $XDG_DATA_HOME/sph, as sphctl would
    job = cli.submit(small_case(), priority=3, idempotency_key="k-1")
    assert cli.submit(small_case(), idempotency_key="k-1") == job
    info = cli.get(job)
    assert info["job_id"] == job and info["priority"] == 3
    assert job in [j["job_id"] for j in cli.list()]
    final = cli.wait(job, timeout=120)
    assert final["state"] == "succeeded" and final["summary"]["steps"] > 0
    assert [j["job_id"] for j in cli.list(state="succeeded")] == [job]
    assert cli.delete(job)["deleted"] is True
    with pytest.raises(RemoteError) as gone:
        cli.get(job)
    assert gone.value.code == 1005 and gone.value.data == {"job_id": job}

    blocker = cli.submit(long_case(), priority=5)  # the one worker runs it
    queued = cli.submit(long_case(), priority=-5)
    assert cli.cancel(queued)["state"] == "cancelled"
    with pytest.raises(RemoteError) as running:
        cli.delete(blocker)
    assert running.value.code == 1007
    assert running.value.data["state"] in ("queued", "running")
    cli.cancel(blocker)
    assert cli.wait(blocker, timeout=60)["state"] == "cancelled"
    assert cli.delete(queued)["deleted"] is True


def test_rejected_case_carries_code_message_and_pointer(daemon) -> None:
    cli = Client(server=daemon.server, token=daemon.token)
    with pytest.raises(RemoteError) as e:
        cli.submit(small_case(), set={"dx": -1})
    assert e.value.code == 1004
    assert e.value.message == "/dx: must be > 0"
    assert e.value.path == "/dx"
    with pytest.raises(RemoteError) as e:
        cli.submit(small_case(), set=["fluid.nu=-0.5"])
    assert e.value.code == 1004 and e.value.path == "/fluid/nu"
    with pytest.raises(RemoteError) as e:
        Client(server=daemon.server, token="0" * 64).list()
    assert e.value.code == 1001


def test_set_overrides_by_dotted_path(daemon, tmp_path: Path) -> None:
    cli = Client()
    case_file = tmp_path / "case.json"
    case_file.write_text(json.dumps(small_case()))
    job = cli.submit(case_file, set=["end_time=0.1", "output.every=0.05"])
    samples = [e["t"] for e in cli.events(job) if e["kind"] == "sample"]
    assert samples[-1] == pytest.approx(0.1)
    assert len(samples) == 3  # t = 0, 0.05, 0.1


def test_events_are_contiguous_and_resume_after_seq(daemon) -> None:
    cli = Client()
    job = cli.submit(small_case())
    everything = list(cli.events(job))
    seqs = [e["seq"] for e in everything]
    assert seqs == list(range(1, len(seqs) + 1))
    assert everything[0]["kind"] == "state" and everything[0]["state"] == "queued"
    assert everything[-1]["state"] == "succeeded"
    assert {"sample", "progress", "snapshot"} <= {e["kind"] for e in everything}
    rest = list(cli.events(job, after_seq=5))
    assert rest == everything[5:]


def test_events_survive_a_daemon_restart(daemon) -> None:
    cli = Client()
    job = cli.submit(long_case())
    seen = []
    restarted_at = None
    for ev in cli.events(job):
        seen.append(ev)
        if restarted_at is None and ev["kind"] == "sample" and ev["t"] >= 0.05:
            restarted_at = ev["seq"]
            daemon.stop()  # checkpoints the job; the stream reconnects to the next daemon
            daemon.start()
        if restarted_at is not None and ev["kind"] == "sample" and ev["seq"] > restarted_at + 20:
            break
    cli.cancel(job)
    seqs = [e["seq"] for e in seen]
    assert seqs == list(range(1, len(seqs) + 1))
    ts = [e["t"] for e in seen if e["kind"] == "sample"]
    assert all(a < b for a, b in zip(ts, ts[1:])), "sample times strictly increase"
    assert cli.get(job)["resumes"] >= 1


def test_fetch_one_all_resumed_and_checked(daemon, tmp_path: Path) -> None:
    cli = Client()
    job = cli.submit(small_case())
    assert cli.wait(job, timeout=120)["state"] == "succeeded"
    entries = cli.snapshots(job)
    assert len(entries) >= 2
    files = cli.fetch(job, "all", tmp_path / "all")
    assert [f.name for f in files] == [f"{e['index']:06d}.h5" for e in entries]
    for f, e in zip(files, entries):
        assert hashlib.sha256(f.read_bytes()).hexdigest() == e["sha256"]
        assert f.stat().st_size == e["bytes"]

    one = tmp_path / "one.h5"
    assert cli.fetch(job, entries[1]["index"], one) == [one]
    whole = one.read_bytes()
    one.write_bytes(whole[: len(whole) // 2])  # an interrupted download
    assert cli.fetch(job, entries[1]["index"], one) == [one]
    assert one.read_bytes() == whole
    one.write_bytes(b"x" * 100)  # a prefix that is not this file's: fetched again
    cli.fetch(job, entries[1]["index"], one)
    assert one.read_bytes() == whole
    cli.fetch(job, "latest", one)
    assert one.read_bytes() == files[-1].read_bytes()
    folder = tmp_path / "folder"
    folder.mkdir()
    assert cli.fetch(job, 0, folder) == [folder / "000000.h5"]
    with pytest.raises(RemoteError) as e:
        cli.fetch(job, 99, tmp_path / "none.h5")
    assert e.value.path == "/index"


def test_checksum_error_is_raised(daemon, tmp_path: Path, monkeypatch) -> None:
    cli = Client()
    job = cli.submit(small_case())
    cli.wait(job, timeout=120)
    real = cli.snapshots

    def lying(job_id):
        return [dict(e, sha256="0" * 64) for e in real(job_id)]

    monkeypatch.setattr(cli, "snapshots", lying)
    with pytest.raises(ChecksumError):
        cli.fetch(job, 0, tmp_path / "x.h5")


def test_wait_times_out(daemon) -> None:
    cli = Client()
    job = cli.submit(long_case())
    start = time.monotonic()
    with pytest.raises(TimeoutError):
        cli.wait(job, timeout=1.0)
    assert time.monotonic() - start < 20
    cli.cancel(job)


def test_pipeline_example_writes_junit(daemon, tmp_path: Path) -> None:
    import subprocess
    import sys
    import xml.etree.ElementTree as ET

    from conftest import ROOT

    suite = {"name": "tiny", "cases": [
        {"case": str(ROOT / "cases" / "taylor_green.json"), "name": "tgv",
         "set": {"dx": 0.05, "end_time": 0.1}, "expect": {"errors.decay": {"max": 0.05}}},
        {"case": str(ROOT / "cases" / "taylor_green.json"), "name": "too_strict",
         "set": {"dx": 0.05, "end_time": 0.1}, "expect": {"errors.decay": {"max": 0.0}}},
        {"case": str(ROOT / "cases" / "taylor_green.json"), "name": "bad",
         "set": {"dx": -1}},
    ]}
    (tmp_path / "suite.json").write_text(json.dumps(suite))
    out = tmp_path / "results.xml"
    r = subprocess.run([sys.executable, str(ROOT / "client" / "python" / "examples" / "pipeline.py"),
                        str(tmp_path / "suite.json"), "--junit", str(out)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 1, r.stdout + r.stderr
    root = ET.parse(out).getroot()
    assert root.get("tests") == "3" and root.get("failures") == "2"
    cases = {c.get("name"): c for c in root.iter("testcase")}
    assert cases["tgv"].find("failure") is None
    assert "errors.decay" in cases["too_strict"].find("failure").get("message")
    assert cases["bad"].find("failure").get("message") == "rejected: /dx: must be > 0"
