"""``flight-analyze bag plot``: PNG time histories of recorded fields and the tracking error
(:mod:`flight_control.analysis.bag_tools` is the CLI; labels from
:mod:`flight_control.analysis.bag_units`)."""

import re
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from flight_control.analysis import bag_units
from flight_control.analysis.bag_series import BagToolError, first_log_time_ns, series

if TYPE_CHECKING:
    import os

    from flight_sim.bag.reader import BagReader


def _save(fig: Any, path: Path) -> None:
    try:
        fig.savefig(path, dpi=100)
    except OSError as exc:
        raise BagToolError(
            f"--out {path.parent}: cannot write {path.name} ({exc.strerror})"
        ) from None


def plot(
    reader: "BagReader",
    topic: str,
    fields: Sequence[str],
    out_dir: "str | os.PathLike[str]",
    command: tuple[str, str, str] | None = None,
) -> list[Path]:
    """Time-history PNG of ``fields`` (and the tracking error against ``command`` = (topic, field,
    response field))."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise BagToolError(
            f"--out {out_dir}: cannot create the directory ({exc.strerror})"
        ) from None
    t0 = first_log_time_ns(reader)
    t, v = series(reader, topic, fields, t0)
    written = []
    labels = [bag_units.quantity(topic, f) for f in fields]
    fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    for i, f in enumerate(fields):
        q, u = labels[i]
        ax.plot(t, v[:, i], label=f"{q}{f' [{u}]' if u else ''}  ({topic} {f})")
    if command is not None:
        ctopic, cfield, _ = command
        tc, vc = series(reader, ctopic, [cfield], t0)
        cq, cu = bag_units.quantity(ctopic, cfield)
        labels.append((cq, cu))
        # held until the end of the response (a setpoint is sent at its changes only)
        tc_plot = np.append(tc, t[-1]) if t[-1] > tc[-1] else tc
        ax.step(
            tc_plot,
            np.append(vc[:, 0], vc[-1, 0])[: len(tc_plot)],
            where="post",
            ls="--",
            label=f"{cq}{f' [{cu}]' if cu else ''}  ({ctopic} {cfield}, command)",
        )
    ax.set_xlabel("time t [s] from the first message of the bag")
    ax.set_ylabel(bag_units.axis_label(labels))
    ax.grid(True)
    ax.legend(fontsize=8)
    ax.set_title(f"{reader.path.name}: {topic}")
    name = re.sub(r"[^A-Za-z0-9_.-]+", "_", topic.strip("/")) or "topic"
    path = out_dir / f"{name}_history.png"
    _save(fig, path)
    plt.close(fig)
    written.append(path)
    if command is not None:
        _, _, rfield = command
        k = fields.index(rfield) if rfield in fields else 0
        held = vc[np.clip(np.searchsorted(tc, t, side="right") - 1, 0, len(tc) - 1), 0]
        fig, ax = plt.subplots(figsize=(8, 3.5), layout="constrained")
        ax.plot(t, held - v[:, k])
        ax.set_xlabel("time t [s] from the first message of the bag")
        rq, ru = labels[k]
        unit = ru if ru == cu else ""
        ax.set_ylabel(f"{cq} − {rq}{f' [{unit}]' if unit else ''}")
        ax.set_title(f"tracking error: {ctopic} {cfield} − {topic} {fields[k]}")
        ax.grid(True)
        path = out_dir / f"{name}_tracking_error.png"
        _save(fig, path)
        plt.close(fig)
        written.append(path)
    return written
