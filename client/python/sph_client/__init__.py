"""A Python client of sphd, the δ⁺-SPH job service (standard library only, Python >= 3.11).

It speaks the daemon's JSON-RPC 2.0 over NDJSON on TCP (protocol/README.md), like sphctl::

    from sph_client import Client
    cli = Client()                          # the local sphd, or SPH_SERVER and SPH_TOKEN
    job = cli.submit(case, set={"dx": 0.05})
    for ev in cli.events(job):              # reconnects and resumes by seq
        if ev["kind"] == "sample":
            print(ev["t"], ev.get("bodies"))
    print(cli.wait(job)["state"])
    cli.fetch(job, "all", "out/")           # resumable, sha256-checked
"""

from .client import Client, default_data_dir, resolve_target
from .errors import ChecksumError, ClientError, ConnectionLost, RemoteError

__all__ = [
    "ChecksumError",
    "Client",
    "ClientError",
    "ConnectionLost",
    "RemoteError",
    "default_data_dir",
    "resolve_target",
]
