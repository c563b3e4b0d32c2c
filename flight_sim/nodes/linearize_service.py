"""The analysis node's ``~/linearize`` answer (the "Linear models" section of
:mod:`flight_sim.nodes.analysis_node`): the JSON linear-model document of
:func:`flight_control.analysis.linear_report.linearize_request`, or the reason it cannot be given.
"""

from dataclasses import dataclass

from flight_control.analysis import linear_report


@dataclass(frozen=True)
class LinearizeAnswer:
    """``ok``: ``text`` is the JSON document; else ``text`` is the reason, ``failed`` telling an
    error of the linearization (logged as an error) from a refused request (bad vehicle, trim spec,
    ...)."""

    ok: bool
    text: str
    failed: bool = False


def linearize_answer(vehicle, trim, form, last_state, last_controls):
    """Answer one request for ``vehicle`` at ``trim`` (``current``: about ``last_state``, a
    nav_msgs/Odometry or None, with the actuator positions ``last_controls``) in ``form``; never
    raises."""
    state = None
    try:
        if trim.strip() == "current":
            # here, not at the top: ros_convert loads numpy and the numba kernels (0.5 s, ~120 MB
            # RSS), which a recorder that is never asked for the current state does not need
            from flight_ros import ros_convert

            state = (
                linear_report.NO_STATE
                if last_state is None
                else ros_convert.odometry_to_state(last_state)
            )
        doc = linear_report.linearize_request(
            vehicle, trim, current_state=state, form=form, current_controls=last_controls
        )
        return LinearizeAnswer(True, linear_report.to_json(doc))
    except linear_report.LinearizeRequestError as exc:
        return LinearizeAnswer(False, str(exc))
    except Exception as exc:  # noqa: BLE001 - a hostile state must not take the recorder down
        return LinearizeAnswer(
            False, f"linearization failed: {type(exc).__name__}: {exc}", failed=True
        )
