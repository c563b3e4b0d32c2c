#!/usr/bin/env python3
"""User-space impairment link ("delay line") between two network namespaces: fixed delay and random
loss.

Why: the kernel of the development machine has no queueing disciplines at all, so
``tc qdisc add dev <veth> root netem delay 5ms loss 1%`` answers "Specified qdisc kind is unknown"
and there are no modules to load ``sch_netem`` from (docs/NETWORK.md, "The delay link").  On a
kernel with netem that one-liner on a veth pair does the same job; this tool is the replacement
where it is missing.

How: this process (root namespace, root user) opens two TUN devices (``IFF_TUN | IFF_NO_PI``: each
read returns one whole IPv4/IPv6 packet, each write injects one), moves each into one of the two
namespaces (``ip link set <tun> netns <ns>``; the open file descriptor stays valid across the
move), gives them the addresses ``10.204.<subnet>.1/24`` (side a) and ``.2/24`` (side b), multicast
on, up, loopback up and a multicast route ``224.0.0.0/4`` on the tun (Fast DDS discovery is
multicast).  Every packet read from one tun is written to the other after ``delay + U(-jitter,
+jitter)`` (never before it was read), unless the seeded RNG drops it with probability ``loss``;
both directions, independently.  The loop waits in ``select`` with the timeout of the earliest
packet due (a heap of due times): no busy loop.  The tun devices are not persistent: they disappear
when this process exits, whatever the reason.

Output (stdout, one line each): ``READY {json}`` once the link is up; ``STATS {json}`` on SIGUSR1;
``SUMMARY {json}`` on SIGTERM/SIGINT, then exit 0.  ``--rt-priority N`` runs the forwarder
SCHED_FIFO (as root) so that a loaded machine does not wake it late (netem runs in the kernel;
measured without it: a hold-time p99 of 347 ms while other test suites kept both cores busy).  The
counters are per direction (``a_to_b``, ``b_to_a``): packets read, forwarded, dropped (random
loss), overflowed (queue limit) and the hold time actually applied (read → written, monotonic
clock) as p50/p99/max in ms.

By hand (as root)::

    ip netns add A && ip netns add B
    python tools/delay_link.py --ns-a A --ns-b B --delay-ms 5 --loss 0.01 &
    ip netns exec A ping -c 20 10.204.1.2          # RTT ~ 10 ms = 2 x 5 ms
    kill %1                                       # prints SUMMARY; the tun devices vanish
    ip netns del A && ip netns del B
"""

import argparse
import fcntl
import heapq
import json
import os
import random
import select
import signal
import struct
import subprocess
import sys
import time
from collections import Counter

IP = "/usr/sbin/ip" if os.path.exists("/usr/sbin/ip") else "ip"
TUN_PATH = "/dev/net/tun"
TUNSETIFF = 0x400454CA  # _IOW('T', 202, int), linux/if_tun.h
IFF_TUN = 0x0001  # linux/if_tun.h: layer-3 device, IP packets
IFF_NO_PI = 0x1000  # no 4-byte packet-information header before each packet
IFNAMSIZ = 16  # linux/if.h: interface names are at most 15 characters + NUL
MAX_PACKET = 65535


def _ip(*args):
    out = subprocess.run([IP, *args], capture_output=True, text=True, timeout=20)
    if out.returncode != 0:
        raise RuntimeError(f"ip {' '.join(args)} failed ({out.returncode}): {out.stderr.strip()}")
    return out


def open_tun(name):
    """Create TUN device ``name`` (IFF_TUN | IFF_NO_PI, non-blocking fd); return the file
    descriptor."""
    if not 0 < len(name) < IFNAMSIZ:
        raise ValueError(
            f"interface name {name!r} must be 1..{IFNAMSIZ - 1} characters (Linux IFNAMSIZ)"
        )
    fd = os.open(TUN_PATH, os.O_RDWR | os.O_NONBLOCK)
    try:
        fcntl.ioctl(fd, TUNSETIFF, struct.pack("16sH", name.encode(), IFF_TUN | IFF_NO_PI))
    except OSError as e:
        os.close(fd)
        raise RuntimeError(f"TUNSETIFF {name} on {TUN_PATH} failed: {e}") from e
    return fd


def configure_side(ns, dev, addr_cidr):
    """Move ``dev`` into namespace ``ns`` and give it ``addr_cidr``, multicast, up, a multicast
    route."""
    _ip("link", "set", dev, "netns", ns)
    _ip("-n", ns, "link", "set", "lo", "up")
    _ip("-n", ns, "addr", "add", addr_cidr, "dev", dev)
    _ip("-n", ns, "link", "set", dev, "multicast", "on", "up")
    _ip("-n", ns, "route", "add", "224.0.0.0/4", "dev", dev)


class Direction:
    """Counters and hold-time histogram (1 µs bins) of one direction of the link."""

    def __init__(self):
        self.read = self.forwarded = self.dropped = self.overflow = self.write_errors = 0
        self.hold_us = Counter()

    def summary(self):
        n = sum(self.hold_us.values())

        def pct(q):
            if n == 0:
                return None
            rank, seen = q * (n - 1), 0
            for us in sorted(self.hold_us):
                seen += self.hold_us[us]
                if seen > rank:
                    return us / 1000.0
            return max(self.hold_us) / 1000.0

        return {
            "read": self.read,
            "forwarded": self.forwarded,
            "dropped": self.dropped,
            "overflow": self.overflow,
            "write_errors": self.write_errors,
            "hold_p50_ms": pct(0.5),
            "hold_p99_ms": pct(0.99),
            "hold_max_ms": max(self.hold_us) / 1000.0 if n else None,
        }


class DelayLine:
    """Forward packets between two fds after a delay, dropping a random fraction.

    Parameters
    ----------
    fd_a, fd_b : int  non-blocking TUN file descriptors of side a and side b
    delay_s : float   one-way delay [s], >= 0
    jitter_s : float  half-width of a uniform jitter added to each packet's delay [s], >= 0 (0:
                      none; with jitter packets may be reordered, as with netem)
    loss : float      probability in [0, 1] that a packet is dropped, each direction independently
    rng : random.Random  seeded generator for loss and jitter
    limit : int       packets held at once (both directions); beyond it a packet is dropped
                      ("overflow")
    """

    def __init__(self, fd_a, fd_b, delay_s, jitter_s, loss, rng, limit=10000):
        if delay_s < 0 or jitter_s < 0:
            raise ValueError(f"delay ({delay_s} s) and jitter ({jitter_s} s) must be >= 0")
        if not 0.0 <= loss <= 1.0:
            raise ValueError(f"loss must be a probability in [0, 1], got {loss}")
        self.fds = {"a": fd_a, "b": fd_b}
        self.delay_s, self.jitter_s, self.loss, self.rng, self.limit = (
            delay_s,
            jitter_s,
            loss,
            rng,
            limit,
        )
        self.dirs = {"a": Direction(), "b": Direction()}  # keyed by the side the packet came from
        self._heap = []  # (due, seq, from_side, t_read, packet)
        self._seq = 0

    def _receive(self, side, now):
        """Read every packet waiting on ``side``; schedule or drop each.  False when the device is
        gone."""
        d = self.dirs[side]
        while True:
            try:
                pkt = os.read(self.fds[side], MAX_PACKET)
            except BlockingIOError:
                return True
            except OSError:
                return False  # device deleted (namespace removed)
            if not pkt:
                return False
            d.read += 1
            if self.loss and self.rng.random() < self.loss:
                d.dropped += 1
                continue
            if len(self._heap) >= self.limit:
                d.overflow += 1
                continue
            delay = self.delay_s
            if self.jitter_s:
                delay = max(0.0, delay + self.rng.uniform(-self.jitter_s, self.jitter_s))
            self._seq += 1
            heapq.heappush(self._heap, (now + delay, self._seq, side, now, pkt))

    def _send_due(self):
        while self._heap and self._heap[0][0] <= time.monotonic():
            _, _, side, t_read, pkt = heapq.heappop(self._heap)
            d = self.dirs[side]
            try:
                os.write(self.fds["b" if side == "a" else "a"], pkt)
            except OSError:
                d.write_errors += 1
                continue
            d.forwarded += 1
            d.hold_us[int(round((time.monotonic() - t_read) * 1e6))] += 1

    def stats(self):
        return {
            "delay_ms": self.delay_s * 1e3,
            "jitter_ms": self.jitter_s * 1e3,
            "loss": self.loss,
            "pending": len(self._heap),
            "a_to_b": self.dirs["a"].summary(),
            "b_to_a": self.dirs["b"].summary(),
        }

    def run(self, wake_fd, on_wake):
        """Forward until ``on_wake()`` (called when ``wake_fd`` is readable) returns False or a
        device goes away."""
        fd_side = {self.fds["a"]: "a", self.fds["b"]: "b"}
        watch = [self.fds["a"], self.fds["b"], wake_fd]
        while True:
            timeout = max(0.0, self._heap[0][0] - time.monotonic()) if self._heap else None
            ready, _, _ = select.select(watch, [], [], timeout)
            now = time.monotonic()
            for fd in ready:
                if fd == wake_fd:
                    if not on_wake():
                        return "signal"
                elif not self._receive(fd_side[fd], now):
                    return f"tun of side {fd_side[fd]} went away"
            self._send_due()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "--ns-a", required=True, help="existing network namespace of side a (ip netns add)"
    )
    ap.add_argument("--ns-b", required=True, help="existing network namespace of side b")
    ap.add_argument("--delay-ms", type=float, default=5.0, help="one-way delay [ms] (default 5)")
    ap.add_argument(
        "--jitter-ms", type=float, default=0.0, help="uniform jitter half-width [ms] (default 0)"
    )
    ap.add_argument(
        "--loss", type=float, default=0.0, help="drop probability per packet, each way (default 0)"
    )
    ap.add_argument("--seed", type=int, default=1, help="seed of the loss/jitter RNG (default 1)")
    ap.add_argument(
        "--subnet",
        type=int,
        default=1 + os.getpid() % 250,
        help="third octet: addresses 10.204.<subnet>.1 (a) and .2 (b)",
    )
    ap.add_argument(
        "--dev-a",
        default=f"fdl{os.getpid() % 100000}a",
        help="tun name in namespace a (<= 15 chars)",
    )
    ap.add_argument(
        "--dev-b",
        default=f"fdl{os.getpid() % 100000}b",
        help="tun name in namespace b (<= 15 chars)",
    )
    ap.add_argument(
        "--limit", type=int, default=10000, help="packets held at once (default 10000)"
    )
    ap.add_argument(
        "--rt-priority",
        type=int,
        default=0,
        help="run the forwarder SCHED_FIFO at this priority, 1..99 (default 0: normal "
        "scheduling); netem runs in the kernel, and on a loaded machine a normal process is woken "
        "late",
    )
    args = ap.parse_args(argv)
    for opt, val, lo, hi in (
        ("--delay-ms", args.delay_ms, 0, 10000),
        ("--jitter-ms", args.jitter_ms, 0, 10000),
        ("--loss", args.loss, 0, 1),
        ("--subnet", args.subnet, 1, 254),
        ("--limit", args.limit, 1, 10**7),
        ("--rt-priority", args.rt_priority, 0, 99),
    ):
        if not lo <= val <= hi:
            ap.error(f"{opt} must be in [{lo}, {hi}], got {val}")
    namespaces = _ip("netns", "list").stdout.split()
    for opt, ns in (("--ns-a", args.ns_a), ("--ns-b", args.ns_b)):
        if ns not in namespaces:
            ap.error(
                f"{opt}: network namespace {ns!r} does not exist (create it with 'ip netns add "
                f"{ns}')"
            )

    rt = "off"
    if args.rt_priority:
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(args.rt_priority))
            rt = f"SCHED_FIFO {args.rt_priority}"
        except (
            OSError
        ) as e:  # not fatal: the link works, only its wake-ups may come late under load
            rt = f"refused ({e})"
            print(
                f"delay_link: --rt-priority {args.rt_priority}: sched_setscheduler refused ({e}); "
                "running with normal scheduling",
                file=sys.stderr,
                flush=True,
            )
    fds = {}
    try:
        for side, dev in (("a", args.dev_a), ("b", args.dev_b)):
            fds[side] = open_tun(dev)
        addr = {"a": f"10.204.{args.subnet}.1", "b": f"10.204.{args.subnet}.2"}
        configure_side(args.ns_a, args.dev_a, addr["a"] + "/24")
        configure_side(args.ns_b, args.dev_b, addr["b"] + "/24")
    except (OSError, RuntimeError, ValueError) as e:
        print(f"delay_link: setting up the link failed: {e}", file=sys.stderr, flush=True)
        for fd in fds.values():
            os.close(fd)
        return 1

    line = DelayLine(
        fds["a"],
        fds["b"],
        args.delay_ms / 1e3,
        args.jitter_ms / 1e3,
        args.loss,
        random.Random(args.seed),
        args.limit,
    )
    # Signals only note themselves; the loop reads the self-pipe and acts outside the handler.
    wake_r, wake_w = os.pipe()
    os.set_blocking(wake_r, False)
    os.set_blocking(wake_w, False)
    signal.set_wakeup_fd(wake_w)
    pending = []
    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGUSR1):
        signal.signal(sig, lambda s, f: pending.append(s))

    def on_wake():
        try:
            os.read(wake_r, 512)
        except BlockingIOError:
            pass
        keep_going = True
        while pending:
            s = pending.pop(0)
            if s == signal.SIGUSR1:
                print("STATS " + json.dumps(line.stats()), flush=True)
            else:
                keep_going = False
        return keep_going

    print(
        "READY "
        + json.dumps(
            {
                "ns": {"a": args.ns_a, "b": args.ns_b},
                "dev": {"a": args.dev_a, "b": args.dev_b},
                "addr": addr,
                "delay_ms": args.delay_ms,
                "jitter_ms": args.jitter_ms,
                "loss": args.loss,
                "seed": args.seed,
                "scheduling": rt,
            }
        ),
        flush=True,
    )
    reason = line.run(wake_r, on_wake)
    summary = line.stats()
    summary["stopped"] = reason
    print("SUMMARY " + json.dumps(summary), flush=True)
    for fd in fds.values():
        os.close(fd)
    return 0


if __name__ == "__main__":
    sys.exit(main())
