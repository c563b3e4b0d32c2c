"""Text and JSON output of ``flight-analyze bag`` (:mod:`flight_control.analysis.bag_tools`)."""

from typing import IO, Any

import numpy as np


def json_safe(obj: Any) -> Any:
    """``obj`` with non-finite floats as None: strict JSON that every reader accepts."""
    if isinstance(obj, dict):
        return {k: json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_safe(v) for v in obj]
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj


def write_identify_table(doc: dict[str, Any], out: IO[str]) -> None:
    """Human-readable ``identify`` report: method, closed-loop test, A and B entries with standard
    errors beside the analytic values, modes with 95 % intervals."""
    d, cl = doc["data"], doc["closed_loop"]
    out.write(
        f"identified from {doc['samples']} intervals ({doc['time_base']}, dt {d['dt_s']:.4g} s; "
        f"dropped {d['state_duplicates_dropped']} repeated state times, "
        f"{d['state_out_of_order']} out of order, {d['gaps_skipped']} gaps)\n"
    )
    fb = ", ".join(f"{k} {v:.3f}" for k, v in cl["feedback_partial_r2"].items())
    out.write(
        f"  closed loop: {'yes' if cl['detected'] else 'no'} (feedback partial R^2 {fb}; "
        f"threshold {cl['threshold']})   method: {doc['method']}"
    )
    if doc["iv"]:
        iv = doc["iv"]
        out.write(
            f" (instruments from {', '.join(iv['instrument_signals'])}; smallest canonical "
            f"correlation {iv['min_canonical_correlation']:.3f})"
        )
    out.write("\n")
    for note in doc["notes"]:
        out.write(f"  note: {note}\n")
    out.write(
        f"  |dA|/|A| = {doc['A_rel_error']:.3g}   |dB|/|B| = {doc['B_rel_error']:.3g}\n"
        f"  {'entry':28s} {'identified':>13s} {'std err':>11s} {'analytic':>13s} {'z':>8s}\n"
    )
    cols = doc["states"] + doc["inputs"]
    for i, row in enumerate(doc["states"]):
        for j, col in enumerate(cols):
            key = "A" if j < len(doc["states"]) else "B"
            jj = j if key == "A" else j - len(doc["states"])
            z = doc[f"{key}_z_score"][i][jj]
            out.write(
                f"  {key}[{row}, {col}]".ljust(30) + f" {doc[key + '_identified'][i][jj]:+13.5g}"
                f" {doc[key + '_standard_error'][i][jj]:11.3g}"
                f" {doc[key + '_analytic'][i][jj]:+13.5g}"
                f" {'-' if z is None else format(z, '+8.2f'):>8s}\n"
            )
    for m, an, rel in zip(
        doc["modes_identified"],
        doc["eigenvalues_analytic"],
        doc["eigenvalue_rel_error"],
        strict=True,
    ):
        line = (
            f"  eig {m['re']:+.5f}{m['im']:+.5f}j  analytic {an['re']:+.5f}{an['im']:+.5f}j "
            f" (rel. diff {rel:.3g})  w_n {m['natural_frequency_radps']:.4g} rad/s "
            f"[{m['natural_frequency_95'][0]:.4g}, {m['natural_frequency_95'][1]:.4g}]"
        )
        if "damping" in m:
            line += (
                f"  zeta {m['damping']:.4f} [{m['damping_95'][0]:.4f}, {m['damping_95'][1]:.4f}]"
            )
        out.write(line + "\n")
    out.write("  fit R^2: " + ", ".join(f"{k} {v:.4f}" for k, v in doc["fit_r2"].items()) + "\n")
