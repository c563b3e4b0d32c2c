"""The ROS domain a ``fly`` run uses: by default one of its own, so that two runs on one machine
(or a run and a user's own nodes) never see each other's topics (issue 18: two concurrent runs in
one domain spoiled each other silently).

``--domain auto`` (the default) picks the first domain id of :data:`PRIVATE_DOMAINS` that

* no other ``fly`` holds: each run holds an exclusive ``flock`` on
  ``/tmp/flight_stack_fly_domains/domain_<id>.lock`` (not under TMPDIR) for its whole life (the
  kernel drops it when the process ends, however it ends, so a killed run never leaves a domain
  blocked), and
* no DDS participant on this host uses: none of the domain's UDP ports (RTPS port mapping, below)
  is bound in ``/proc/net/udp`` / ``udp6`` (a user's nodes, another tool), and
* is not the caller's own ``ROS_DOMAIN_ID``.

``--domain inherit`` uses the caller's environment unchanged (to watch a run with ``ros2 topic
echo``); ``--domain N`` uses domain N.

Ports (DDS-RTPS 2.2 §9.6.1.1, the defaults Fast DDS uses): PB 7400 + DG 250 · domain + offsets 0,
1 (multicast), 10, 11 (unicast) + PG 2 · participant id; a domain therefore owns the ports
[7400 + 250 d, 7650 + 250 d).  :data:`PRIVATE_DOMAINS` is 215–232, the range above Linux's
ephemeral ports (32768–60999) that ROS 2's domain-id documentation names usable on Linux besides
0–101; the test suite uses 1–100, the benchmarks 150–199, so a run never lands in theirs.
"""

import contextlib
import fcntl
import os
import tempfile
from pathlib import Path

#: Domains ``--domain auto`` chooses from (see the module docstring).
PRIVATE_DOMAINS = range(215, 233)
#: Highest valid ROS domain id (RTPS port mapping with 16-bit ports).
MAX_DOMAIN_ID = 232
_PB, _DG = 7400, 250

#: The locks must be shared by every ``fly`` on the host, whatever its TMPDIR (a test, a user's
#: shell or a CI job may give each run a TMPDIR of its own, and two runs then both took domain 215:
#: the simulator's guard refused the second): /tmp, the one directory every process sees, unless
#: it is missing.
LOCK_DIR = (Path("/tmp") if Path("/tmp").is_dir() else Path(tempfile.gettempdir())) / (
    "flight_stack_fly_domains"
)


def bound_udp_ports(paths=("/proc/net/udp", "/proc/net/udp6")):
    """Local UDP ports bound on this host (Linux ``/proc/net/udp*``; empty set elsewhere)."""
    ports = set()
    for path in paths:
        try:
            lines = Path(path).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            fields = line.split()
            with contextlib.suppress(IndexError, ValueError):  # a line of another format
                ports.add(int(fields[1].rsplit(":", 1)[1], 16))
    return ports


def domain_in_use(domain_id, ports):
    """True when any of ``ports`` lies in the RTPS port block of ``domain_id``."""
    low = _PB + _DG * domain_id
    return any(low <= p < low + _DG for p in ports)


class DomainLease:
    """A domain id held for one run (``close`` or the end of the process releases it)."""

    def __init__(self, domain_id, handle=None):
        self.domain_id = domain_id
        self._handle = handle

    def close(self):
        if self._handle is not None:
            self._handle.close()  # drops the flock
            self._handle = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def acquire_private_domain(
    candidates=PRIVATE_DOMAINS, avoid=(), lock_dir=None, ports=None
) -> DomainLease:
    """Lock and return a free domain (module docstring); raises OSError when none is free."""
    lock_dir = Path(lock_dir or LOCK_DIR)
    lock_dir.mkdir(mode=0o1777, exist_ok=True)
    ports = bound_udp_ports() if ports is None else ports
    for domain_id in candidates:
        if domain_id in avoid or domain_in_use(domain_id, ports):
            continue
        path = lock_dir / f"domain_{domain_id}.lock"
        try:
            handle = open(path, "a")  # noqa: SIM115 - held open for the whole run (the lock)
        except OSError:
            continue  # another user's lock file we may not open: that domain is theirs
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        return DomainLease(domain_id, handle)
    raise OSError(
        f"no free ROS domain in {candidates.start}..{candidates.stop - 1} (each is held by "
        "another fly run or used by DDS participants on this host); use --domain N or "
        "--domain inherit"
    )


def parse_domain_option(text):
    """``auto`` | ``inherit`` | an integer 0..232 -> 'auto' | 'inherit' | int; ValueError
    otherwise."""
    if text in ("auto", "inherit"):
        return text
    try:
        value = int(text)
    except ValueError:
        value = -1
    if not 0 <= value <= MAX_DOMAIN_ID:
        raise ValueError(
            f"--domain must be auto, inherit or an integer 0..{MAX_DOMAIN_ID}, got {text!r}"
        )
    return value


def choose_domain(option, environ=None):
    """The lease for ``option`` (:func:`parse_domain_option`): for ``auto`` a locked private
    domain (not the caller's ``ROS_DOMAIN_ID``), else a lease without lock on the given or
    inherited id (None for ``inherit`` with no ``ROS_DOMAIN_ID``: rclpy's default)."""
    environ = os.environ if environ is None else environ
    caller = environ.get("ROS_DOMAIN_ID", "").strip()
    if option == "auto":
        avoid = {int(caller)} if caller.isdigit() else set()
        return acquire_private_domain(avoid=avoid)
    if option == "inherit":
        return DomainLease(int(caller) if caller.isdigit() else None)
    return DomainLease(int(option))
