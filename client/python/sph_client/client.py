"""The client: one JSON-RPC connection for requests, one more per event stream."""

from __future__ import annotations

import base64
import hashlib
import json
import os
import socket
import time
from collections import deque
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

from .errors import (
    BUSY,
    ChecksumError,
    ClientError,
    ConnectionLost,
    GONE,
    JOB_NOT_FOUND,
    RemoteError,
    UNAUTHORIZED,
)

PROTOCOL = 1
FINAL_STATES = frozenset({"succeeded", "failed", "cancelled"})
MAX_READ = 524288  # snapshot.read's largest chunk

Json = dict[str, Any]


def default_data_dir(env: Mapping[str, str] | None = None) -> Path:
    """Where sphd keeps its data without --data: $XDG_DATA_HOME/sph, else ~/.local/share/sph."""
    env = os.environ if env is None else env
    if env.get("XDG_DATA_HOME"):
        return Path(env["XDG_DATA_HOME"]) / "sph"
    return Path(env.get("HOME") or ".") / ".local" / "share" / "sph"


def _first_line(path: Path) -> str:
    try:
        line = path.read_text().splitlines()[0].strip() if path.stat().st_size else ""
    except OSError as e:
        raise ConnectionLost(f"cannot read {path}: {e.strerror}") from None
    if not line:
        raise ConnectionLost(f"{path} is empty")
    return line


def parse_endpoint(text: str) -> tuple[str, int]:
    """'HOST:PORT', '[IPv6]:PORT' or ':PORT' (127.0.0.1) as (host, port); ValueError otherwise."""
    text = text.strip()
    host, sep, port = text.rpartition(":")
    if not sep:
        raise ValueError(f"server address '{text}': no port (expected HOST:PORT)")
    if host.startswith("[") and host.endswith("]"):
        host = host[1:-1]
    elif ":" in host:
        raise ValueError(f"server address '{text}': an IPv6 host needs brackets (expected HOST:PORT)")
    if not port.isdigit() or not 1 <= int(port) <= 65535:
        raise ValueError(
            f"server address '{text}': the port must be a number in 1..65535 (expected HOST:PORT)")
    return (host or "127.0.0.1", int(port))


def resolve_target(server: str | None = None, token: str | None = None,
                   env: Mapping[str, str] | None = None) -> tuple[tuple[str, int] | Path, str]:
    """The server and token the way sphctl finds them (client/src/server_target.cpp).

    The server: `server`, else $SPH_SERVER, else the local daemon's DIR/endpoint file (read
    again at every connection, so a daemon restarted on another port is found). The token:
    `token`, else $SPH_TOKEN, else DIR/token. DIR is default_data_dir().
    """
    env = os.environ if env is None else env
    data = default_data_dir(env)
    address: tuple[str, int] | Path
    if server:
        address = parse_endpoint(server)
    elif env.get("SPH_SERVER"):
        address = parse_endpoint(env["SPH_SERVER"])
    else:
        address = data / "endpoint"
    if token:
        return address, token
    if env.get("SPH_TOKEN"):
        return address, env["SPH_TOKEN"]
    token_file = data / "token"
    if isinstance(address, Path) and not address.exists() and not token_file.exists():
        raise ConnectionLost(
            f"no local sphd (nothing in {data}): start sphd, or pass server= and token= "
            "(or set SPH_SERVER and SPH_TOKEN)")
    if not token_file.exists():
        raise ConnectionLost(
            f"no token: pass token=, set SPH_TOKEN, or run as the user of the local sphd "
            f"(no {token_file})")
    return address, _first_line(token_file)


def _set_path(doc: Any, path: str, value: Any) -> None:
    """`--set` on a case: a dotted path (scheme.cfl, domain.max.0), as common/src/json_paths.cpp."""
    node = doc
    parts = path.split(".")
    for i, part in enumerate(parts):
        if not part:
            raise ValueError(f"{path}: empty key in path")
        last = i == len(parts) - 1
        if isinstance(node, list):
            if not part.isdigit() or int(part) >= len(node):
                raise ValueError(f"{path}: '{part}' is not an index of the array at that path")
            if last:
                node[int(part)] = value
            else:
                node = node[int(part)]
        elif isinstance(node, dict):
            if last:
                node[part] = value
            else:
                if node.get(part) is None:
                    node[part] = {}
                node = node[part]
        else:
            raise ValueError(f"{path}: '{part}' goes inside a value that is not an object")


def _override_value(text: str) -> Any:
    try:
        return json.loads(text)
    except ValueError:
        return text


class _Connection:
    """One TCP connection after a successful hello; replies matched by id, notifications kept."""

    def __init__(self, address: tuple[str, int], token: str, timeout: float) -> None:
        self.address = address
        try:
            self.sock = socket.create_connection(address, timeout=timeout)
        except OSError as e:
            raise ConnectionLost(f"cannot connect to {address[0]}:{address[1]}: {e}") from None
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.buffer = bytearray()
        self.notifications: deque[Json] = deque()
        self.next_id = 1
        self.timeout = timeout
        try:
            self.call("hello", {"token": token, "protocol": PROTOCOL})
        except BaseException:
            self.close()
            raise

    def close(self) -> None:
        try:
            self.sock.close()
        except OSError:
            pass

    def _read_message(self, deadline: float) -> Json | None:
        """The next message, or None when none came before `deadline`."""
        while True:
            nl = self.buffer.find(b"\n")
            if nl >= 0:
                line = bytes(self.buffer[:nl]).strip()
                del self.buffer[: nl + 1]
                if not line:
                    continue
                try:
                    return json.loads(line)
                except ValueError:
                    raise ClientError(f"the server sent a line that is not JSON: {line[:80]!r}") from None
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            self.sock.settimeout(left)
            try:
                chunk = self.sock.recv(1 << 16)
            except TimeoutError:
                return None
            except OSError as e:
                raise ConnectionLost(f"the connection to {self.address[0]}:{self.address[1]} broke: {e}") from None
            if not chunk:
                raise ConnectionLost(f"{self.address[0]}:{self.address[1]} closed the connection")
            self.buffer += chunk

    def call(self, method: str, params: Json | None = None, timeout: float | None = None) -> Any:
        """Sends one request and returns its result; RemoteError for an error reply."""
        rid = self.next_id
        self.next_id += 1
        line = json.dumps({"jsonrpc": "2.0", "id": rid, "method": method, "params": params or {}},
                          separators=(",", ":")) + "\n"
        try:
            self.sock.settimeout(self.timeout)
            self.sock.sendall(line.encode())
        except OSError as e:
            raise ConnectionLost(f"cannot send to {self.address[0]}:{self.address[1]}: {e}") from None
        deadline = time.monotonic() + (self.timeout if timeout is None else timeout)
        while True:
            msg = self._read_message(deadline)
            if msg is None:
                raise ConnectionLost(f"{method}: no reply within {self.timeout} s")
            if "method" in msg and "id" not in msg:
                self.notifications.append(msg)
                continue
            if msg.get("id") is None and "error" in msg:
                err = msg["error"]  # about the connection itself (busy, too large)
                raise RemoteError(method, err.get("code", 0), err.get("message", ""), err.get("data"))
            if msg.get("id") != rid:
                continue
            if "error" in msg:
                err = msg["error"]
                raise RemoteError(method, err.get("code", 0), err.get("message", ""), err.get("data"))
            return msg.get("result")

    def next_notification(self, timeout: float) -> Json | None:
        if self.notifications:
            return self.notifications.popleft()
        deadline = time.monotonic() + timeout
        while True:
            msg = self._read_message(deadline)
            if msg is None:
                return None
            if "method" in msg and "id" not in msg:
                return msg
            if msg.get("id") is None and "error" in msg:
                err = msg["error"]
                raise ConnectionLost(f"the server closed the stream: {err.get('message')}")


class Client:
    """A client of one sphd.

    ``Client(server=None, token=None)`` finds the server and token as sphctl does (see
    resolve_target). Calls raise RemoteError (with the JSON-RPC ``code`` and ``data``) when the
    server refuses them, ConnectionLost when it cannot be reached. Requests that are safe to
    repeat are retried once on a fresh connection when the old one broke.
    """

    def __init__(self, server: str | None = None, token: str | None = None, *,
                 timeout: float = 30.0) -> None:
        self._address, self._token = resolve_target(server, token)
        self.timeout = timeout
        self._conn: _Connection | None = None

    # ----- connections -----

    def _endpoint(self) -> tuple[str, int]:
        if isinstance(self._address, Path):
            if not self._address.exists():
                raise ConnectionLost(
                    f"no local sphd is running (no {self._address}); start one, or pass "
                    "server=HOST:PORT or set SPH_SERVER")
            try:
                return parse_endpoint(_first_line(self._address))
            except ValueError as e:
                raise ConnectionLost(f"{self._address}: {e}") from None
        return self._address

    def _connect(self) -> _Connection:
        return _Connection(self._endpoint(), self._token, self.timeout)

    def _call(self, method: str, params: Json | None = None, *, retry: bool = True) -> Any:
        for attempt in (0, 1):
            if self._conn is None:
                self._conn = self._connect()
            try:
                return self._conn.call(method, params)
            except ConnectionLost:
                self._conn.close()
                self._conn = None
                if not retry or attempt == 1:
                    raise
        raise AssertionError("unreachable")

    def close(self) -> None:
        """Closes the request connection (event streams close their own)."""
        if self._conn is not None:
            self._conn.close()
            self._conn = None

    def __enter__(self) -> Client:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ----- requests -----

    def status(self) -> Json:
        """server.status: version, workers, queue length, running jobs, connections."""
        return self._call("server.status")

    def submit(self, case: Mapping[str, Any] | str | os.PathLike[str], priority: int = 0,
               idempotency_key: str | None = None,
               set: Mapping[str, Any] | Sequence[str] | None = None) -> str:
        """Submits a case and returns its job id.

        ``case`` is the case itself (a dict) or the path of a case file. ``set`` overrides
        members by dotted path, as ``sphctl submit --set``: a dict ``{"dx": 0.05,
        "scheme.cfl": 1.0}`` or strings ``["dx=0.05"]`` (values read as JSON when they parse,
        else as strings). A rejected case raises RemoteError with code 1004, its message
        ("/dx: must be > 0") and ``data["path"]``, the JSON Pointer inside the case. With an
        ``idempotency_key`` a broken connection is retried safely (the same key returns the
        same job).
        """
        if isinstance(case, (str, os.PathLike)):
            text = Path(case).read_text()
            try:
                doc = json.loads(text)
            except ValueError as e:
                raise ValueError(f"{case} is not JSON: {e}") from None
        else:
            doc = json.loads(json.dumps(case))  # a deep copy, and JSON-serialisable
        if not isinstance(doc, dict):
            raise ValueError("a case is a JSON object")
        items = set.items() if isinstance(set, Mapping) else (
            _split_assignment(s) for s in (set or []))
        for key, value in items:
            _set_path(doc, key, value)
        params: Json = {"case": doc, "priority": int(priority)}
        if idempotency_key is not None:
            params["idempotency_key"] = idempotency_key
        return self._call("job.submit", params, retry=idempotency_key is not None)["job_id"]

    def get(self, job_id: str) -> Json:
        """job.get: the job object (with ``summary`` once it succeeded)."""
        return self._call("job.get", {"job_id": job_id})

    def list(self, state: str | None = None) -> list[Json]:
        """job.list: every job in submission order, or those in one ``state``."""
        return self._call("job.list", {"state": state} if state else {})["jobs"]

    def cancel(self, job_id: str) -> Json:
        """job.cancel: a queued job is cancelled at once, a running one at its next step."""
        return self._call("job.cancel", {"job_id": job_id})

    def delete(self, job_id: str) -> Json:
        """job.delete: removes a finished job with its events and files."""
        return self._call("job.delete", {"job_id": job_id})

    # ----- streams -----

    def events(self, job_id: str, after_seq: int = 0, *, give_up_after: float = 300.0,
               probe_after: float = 15.0) -> Iterator[Json]:
        """The job's events with seq > ``after_seq``, in order, without gap or duplicate.

        Each is a ``job.event``'s params: ``{job_id, seq, kind, t, ...}``. A lost connection
        (a network error, a daemon restart) is reconnected, backing off up to 2 s between
        tries, and the stream resumed after the last seq yielded; ConnectionLost after
        ``give_up_after`` seconds without a server. The generator ends after the job's final
        state event (succeeded, failed or cancelled), the last of its stream. RemoteError
        1002 or 1005 when there is no such job or it was deleted.
        """
        last = after_seq
        conn: _Connection | None = None
        lost_since: float | None = None
        wait = 0.1
        try:
            while True:
                if conn is None:
                    try:
                        conn = self._connect()
                        conn.call("job.subscribe", {"job_id": job_id, "after_seq": last})
                        lost_since, wait = None, 0.1
                    except (ConnectionLost, RemoteError) as e:
                        if conn is not None:
                            conn.close()
                            conn = None
                        if isinstance(e, RemoteError) and e.code != BUSY:
                            raise
                        lost_since = lost_since or time.monotonic()
                        if time.monotonic() - lost_since > give_up_after:
                            raise ConnectionLost(
                                f"lost the stream of {job_id} and could not reconnect within "
                                f"{give_up_after} s") from None
                        time.sleep(wait)
                        wait = min(wait * 2, 2.0)
                        continue
                try:
                    msg = conn.next_notification(probe_after)
                    if msg is None:
                        # Silence: is the server (and the job) still there?
                        conn.call("job.get", {"job_id": job_id})
                        continue
                except ConnectionLost:
                    conn.close()
                    conn = None
                    lost_since = time.monotonic()
                    continue
                if msg.get("method") != "job.event":
                    continue
                ev = msg.get("params", {})
                if ev.get("job_id") != job_id or ev.get("seq", 0) <= last:
                    continue
                if ev["seq"] != last + 1:
                    raise ClientError(f"{job_id}: event {ev['seq']} came after {last}")
                last = ev["seq"]
                yield ev
                if ev.get("kind") == "state" and ev.get("state") in FINAL_STATES:
                    return
        finally:
            if conn is not None:
                conn.close()

    def wait(self, job_id: str, timeout: float | None = None) -> Json:
        """Follows the job until it succeeded, failed or was cancelled; returns its job object.

        TimeoutError after ``timeout`` seconds (None: no limit).
        """
        job = self.get(job_id)
        if job["state"] in FINAL_STATES:
            return job
        deadline = None if timeout is None else time.monotonic() + timeout
        for _ in self.events(job_id, after_seq=job["latest_seq"]):
            if deadline is not None and time.monotonic() > deadline:
                raise TimeoutError(f"{job_id} did not end within {timeout} s")
        return self.get(job_id)

    # ----- downloads -----

    def snapshots(self, job_id: str) -> list[Json]:
        """snapshot.list: ``[{index, t, bytes, sha256}]``, closed files only."""
        return self._call("snapshot.list", {"job_id": job_id})["snapshots"]

    def fetch(self, job_id: str, index: int | str, dest: str | os.PathLike[str]) -> list[Path]:
        """Downloads snapshots and returns their paths.

        ``index`` is a snapshot index, "latest" or "all". ``dest`` is the file to write for
        one snapshot (or a folder, which then gets ``NNNNNN.h5``), and the folder for "all".
        A file already there that is no longer than the snapshot is taken for an interrupted
        download and continued from its end; every file is checked against the server's
        sha256 (fetched again from the start once when a continued one fails; ChecksumError
        when that fails too).
        """
        entries = self.snapshots(job_id)
        dest = Path(dest)
        if index == "all":
            dest.mkdir(parents=True, exist_ok=True)
            wanted = [(e, dest / f"{e['index']:06d}.h5") for e in entries]
        else:
            if index == "latest":
                if not entries:
                    raise ClientError(f"{job_id} has no snapshot yet")
                entry = entries[-1]
            else:
                found = [e for e in entries if e["index"] == int(index)]
                if not found:
                    raise RemoteError("snapshot.list", -32602,
                                      f"/index: job {job_id} has no snapshot {index}",
                                      {"path": "/index"})
                entry = found[0]
            path = dest / f"{entry['index']:06d}.h5" if dest.is_dir() else dest
            path.parent.mkdir(parents=True, exist_ok=True)
            wanted = [(entry, path)]
        return [self._download(job_id, e, p) for e, p in wanted]

    def _download(self, job_id: str, entry: Json, path: Path) -> Path:
        have = path.stat().st_size if path.is_file() else 0
        if have > entry["bytes"]:
            have = 0  # not a prefix of this snapshot
        for start in dict.fromkeys((have, 0)):
            digest = hashlib.sha256()
            if start:
                with path.open("rb") as f:
                    digest.update(f.read(start))
            with path.open("r+b" if start else "wb") as out:
                out.seek(start)
                out.truncate()
                offset, eof = start, start >= entry["bytes"] > 0
                while not eof:
                    r = self._call("snapshot.read", {"job_id": job_id, "index": entry["index"],
                                                     "offset": offset, "length": MAX_READ})
                    data = base64.b64decode(r["data"])
                    if r["offset"] != offset or (not data and not r["eof"]):
                        raise ClientError(f"snapshot.read answered offset {r['offset']} for {offset}")
                    out.write(data)
                    out.flush()
                    digest.update(data)
                    offset += len(data)
                    eof = r["eof"]
            if digest.hexdigest() == entry["sha256"]:
                return path
        raise ChecksumError(f"snapshot {entry['index']} of {job_id}: the downloaded file's sha256 "
                            f"{digest.hexdigest()} is not the server's {entry['sha256']}")


def _split_assignment(text: str) -> tuple[str, Any]:
    key, eq, value = text.partition("=")
    if not eq or not key:
        raise ValueError(f"--set {text}: expected KEY=VALUE")
    return key, _override_value(value)


__all__ = ["Client", "default_data_dir", "resolve_target", "parse_endpoint",
           "FINAL_STATES", "JOB_NOT_FOUND", "GONE", "UNAUTHORIZED"]
