"""Runs the client's pytest suite (CTest's python_client); exit 77 (skipped) without pytest."""

import importlib.util
import sys
from pathlib import Path

if importlib.util.find_spec("pytest") is None:
    print("skipped: needs python3-pytest (scripts/test.sh installs it)")
    sys.exit(77)
import pytest  # noqa: E402

sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", str(Path(__file__).parent)]))
