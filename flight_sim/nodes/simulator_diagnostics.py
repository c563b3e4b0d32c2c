"""The simulator node's ``/diagnostics`` message (docs/topics.md, "Diagnostics"), built from the
simulation's lockstep, failsafe, timing and command-rejection state
(:mod:`flight_sim.nodes.simulator_node`).
"""

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from flight_ros import ros_convert as rc


def diagnostics_array(
    sim, run_control, vehicle, events, stamp_ns, senders=None, domain_warning=None
):
    """The simulator's ``/diagnostics`` message: lockstep (waiting, timed out, rejoins, protocol
    errors, halt, the participants' senders), failsafe, timing (latency and tick statistics),
    rejected commands, another /clock source in the domain (``domain_warning``), and the last 20
    of ``events`` ((level, message) pairs raised since the previous publication; the caller
    clears them), stamped ``stamp_ns`` [ns of sim time, as the controllers stamp theirs].
    ``senders``: a :class:`flight_sim.commands.SenderLog`."""
    arr = DiagnosticArray()
    rc.set_stamp(arr.header.stamp, stamp_ns)

    def status(name, level, message, values):
        s = DiagnosticStatus(
            level=level, name=f"simulator: {name}", message=message, hardware_id=vehicle
        )
        s.values = [KeyValue(key=k, value=str(v)) for k, v in values]
        return s

    b = sim.barrier
    late = sorted(b.timed_out)
    lvl = DiagnosticStatus.WARN if late else DiagnosticStatus.OK
    msg = (
        f"timed out: {', '.join(late)}"
        if late
        else ("finished" if run_control.finished else "running")
    )
    if run_control.halted:
        lvl, msg = DiagnosticStatus.ERROR, f"stopped: {run_control.halted}"
    lock_values = [
        ("mode", sim.mode),
        ("t_s", f"{sim.t_s:.6f}"),
        ("frame", sim.frame_index),
        ("waiting", ",".join(b.waiting)),
        ("timed_out", ",".join(late)),
    ]
    lock_values += [(f"timeouts.{n}", c) for n, c in sorted(b.timeout_counts.items())]
    lock_values += [(f"rejoins.{n}", c) for n, c in sorted(b.rejoin_counts.items())]
    if senders is not None:
        lock_values += [(f"sender.{n}", g or "-") for n, g in sorted(senders.gid.items())]
        lock_values += [(f"sender_changes.{n}", c) for n, c in sorted(senders.changes.items())]
        lock_values += [(f"lost.{n}", c) for n, c in sorted(senders.lost.items())]
    lock_values += [(f"protocol_errors.{n}", c) for n, c in sorted(b.protocol_errors.items())]
    arr.status.append(status("lockstep", lvl, msg, lock_values))
    fs = sim.failsafe_channels
    arr.status.append(
        status(
            "failsafe",
            DiagnosticStatus.WARN if fs else DiagnosticStatus.OK,
            f"neutral: {', '.join(fs)}" if fs else "all channels commanded or never commanded",
            [("channels", ",".join(fs))],
        )
    )
    lat, comp = sim.latency, sim.ticks.compute
    arr.status.append(
        status(
            "timing",
            DiagnosticStatus.OK,
            "state->command latency and tick statistics",
            [
                ("latency_count", lat.count),
                ("latency_p50_ms", f"{lat.percentile(50) * 1e3:.4f}"),
                ("latency_p99_ms", f"{lat.percentile(99) * 1e3:.4f}"),
                ("latency_max_ms", f"{lat.max * 1e3:.4f}"),
                ("ticks", sim.ticks.ticks),
                ("missed_ticks", sim.ticks.missed),
                ("overruns", sim.ticks.overruns),
                ("compute_p99_ms", f"{comp.percentile(99) * 1e3:.4f}"),
            ],
        )
    )
    rej = sorted(sim.rejections.items())
    arr.status.append(
        status(
            "commands",
            DiagnosticStatus.WARN if rej else DiagnosticStatus.OK,
            "rejected commands" if rej else "no rejected commands",
            [(f"{src or '?'}.{reason}", n) for (src, reason), n in rej],
        )
    )
    arr.status.append(
        status(
            "domain",
            DiagnosticStatus.ERROR if domain_warning else DiagnosticStatus.OK,
            domain_warning or "no other /clock source in this domain",
            [],
        )
    )
    for level, message in events[-20:]:
        arr.status.append(status("event", level, message, []))
    return arr
