#!/usr/bin/env python3
"""A validation pipeline on sph_client: runs a suite (the same files as `sphctl validate`,
cases/suites/*.json), checks each job's summary against the suite's bands and writes JUnit XML
for CI. Exit status: 0 when every case passed, 1 when one failed, 2 on bad input.

    client/python/examples/pipeline.py cases/suites/quick.json --junit results.xml
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from sph_client import Client, ClientError, RemoteError  # noqa: E402


def lookup(doc, dotted: str):
    """The value at a dotted path ("errors.decay") of a summary, or None."""
    for part in dotted.split("."):
        if isinstance(doc, dict) and part in doc:
            doc = doc[part]
        elif isinstance(doc, list) and part.isdigit() and int(part) < len(doc):
            doc = doc[int(part)]
        else:
            return None
    return doc


def check(summary: dict, expect: dict) -> list[str]:
    """The expectations the summary misses, as messages."""
    problems = []
    for path, band in expect.items():
        value = lookup(summary, path)
        if not isinstance(value, (int, float)):
            problems.append(f"{path}: not in the summary")
            continue
        if "min" in band and value < band["min"]:
            problems.append(f"{path} = {value:.6g} is below {band['min']:g}")
        if "max" in band and value > band["max"]:
            problems.append(f"{path} = {value:.6g} is above {band['max']:g}")
    return problems


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("suite", type=Path, help="a suite file, e.g. cases/suites/quick.json")
    ap.add_argument("--junit", type=Path, default=Path("results.xml"), help="JUnit XML to write")
    ap.add_argument("--server", help="HOST:PORT (default: as sphctl finds it)")
    ap.add_argument("--token", help="the daemon's token (default: as sphctl finds it)")
    args = ap.parse_args()
    try:
        suite = json.loads(args.suite.read_text())
    except (OSError, ValueError) as e:
        print(f"error: {args.suite}: {e}", file=sys.stderr)
        return 2
    cli = Client(args.server, args.token)

    # Submit everything first (the daemon queues and runs them), then follow each.
    runs = []
    for i, entry in enumerate(suite["cases"]):
        case_file = (args.suite.parent / entry["case"]).resolve()
        name = entry.get("name") or json.loads(case_file.read_text()).get("name", f"case{i}")
        try:
            job = cli.submit(case_file, set=entry.get("set", {}),
                             idempotency_key=f"{suite['name']}/{name}/{time.time_ns()}")
            runs.append((name, entry, job, None))
            print(f"{name}: submitted as {job}")
        except RemoteError as e:
            runs.append((name, entry, None, f"rejected: {e.message}"))
            print(f"{name}: rejected: {e.message}")

    root = ET.Element("testsuite", name=suite["name"])
    failures = 0
    for name, entry, job, error in runs:
        start = time.monotonic()
        problems = [error] if error else []
        if job:
            try:
                final = cli.wait(job)
                if final["state"] != "succeeded":
                    problems.append(f"{job} {final['state']}: {final.get('error') or ''}".strip())
                else:
                    problems += check(final.get("summary", {}), entry.get("expect", {}))
            except ClientError as e:
                problems.append(str(e))
        case = ET.SubElement(root, "testcase", classname=suite["name"], name=name,
                             time=f"{time.monotonic() - start:.3f}")
        if job:
            ET.SubElement(case, "system-out").text = f"job {job}"
        if problems:
            failures += 1
            ET.SubElement(case, "failure", message=problems[0]).text = "\n".join(problems)
        print(f"{name}: {'FAIL ' + '; '.join(problems) if problems else 'pass'}")
    root.set("tests", str(len(runs)))
    root.set("failures", str(failures))
    ET.ElementTree(root).write(args.junit, encoding="utf-8", xml_declaration=True)
    print(f"{len(runs) - failures} of {len(runs)} passed; JUnit XML in {args.junit}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
