"""Live parameter changes of the analysis node (issue 18 item 10): validate, then apply.

The recording parameters (``record``, ``bag``, ``topics``, ``queue_depth``, ``flush_period_s``,
...) are read once at start and declared read-only (:data:`flight_sim.recorder_declarations.
ANALYSIS`): a change is refused with the reason that it applies at start only.  The
``~/linearize`` parameters (``vehicle``, ``trim``, ``form``) are read at each request; a change is
checked here first and refused with one line naming the parameter and what is allowed, so that a
bad value is not accepted now and refused only at the next request.
"""

from rcl_interfaces.msg import SetParametersResult

from flight_sim.config import ConfigError, resolve
from flight_sim.recorder_declarations import ANALYSIS

#: ``trim`` words besides a key=value spec.
TRIM_WORDS = ("", "nominal", "current", "hover")


def check_linearize_parameter(name, value):
    """The reason ``name = value`` is refused, or None when it may be set (``vehicle``, ``trim``,
    ``form``; other names: None)."""
    from flight_control.analysis import linear_report  # the control core's forms and trim specs

    if not isinstance(value, str):
        return f"{name} must be a string, got {type(value).__name__}"
    if name == "form" and value not in linear_report.FORMS:
        return f"form {value!r} is not one of {', '.join(linear_report.FORMS)}"
    if name == "trim" and value.strip() not in TRIM_WORDS:
        try:
            linear_report.parse_trim_request(value)
        except linear_report.LinearizeRequestError as exc:
            return str(exc)
    if name == "vehicle" and value:
        try:
            resolve(value, "vehicles")
        except (ConfigError, OSError, ValueError) as exc:
            return f"vehicle {value[:80]!r}: {str(exc)[:300]}"
    return None


def on_set_parameters(params):
    """rclpy on-set callback: refuse every read-only parameter (applies at start only) and every
    ``~/linearize`` value :func:`check_linearize_parameter` refuses; all-or-nothing, as rclpy
    applies a list of parameters."""
    # use_sim_time too: the log-time stamping is chosen at start
    read_only = {s.param for s in ANALYSIS if s.read_only} | {"use_sim_time"}
    for p in params:
        if p.name in read_only:
            return SetParametersResult(
                successful=False,
                reason=f"{p.name} is read at start only (restart the analysis node to change it)",
            )
        if p.name in ("vehicle", "trim", "form"):
            reason = check_linearize_parameter(p.name, p.value)
            if reason:
                return SetParametersResult(successful=False, reason=reason)
    return SetParametersResult(successful=True)
