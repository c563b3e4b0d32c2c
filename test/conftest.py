"""Shared test fixtures.

Multi-process tests start nodes as subprocesses from the venv.  Each test gets its own
``ROS_DOMAIN_ID`` (derived from the pytest process id and a counter, so two test runs on one machine
do not see each other) and ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``.
"""
import itertools
import os
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
VENV_BIN = Path(sys.executable).parent
_domains = itertools.count()


def next_domain_id():
    """A ROS domain id in 1..100 unique to this process' n-th request (wraps after 100)."""
    return 1 + (os.getpid() * 7 + next(_domains)) % 100


@pytest.fixture
def ros_env():
    """Environment for subprocess nodes: unique domain, localhost discovery, this venv first on PATH."""
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(next_domain_id())
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env["PATH"] = f"{VENV_BIN}{os.pathsep}{env.get('PATH', '')}"
    env["PYTHONUNBUFFERED"] = "1"
    env.pop("ROS_LOCALHOST_ONLY", None)
    return env
