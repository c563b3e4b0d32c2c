"""A controller node's gains as ROS parameters ``<section>.<field>`` (SI/radian values), declared
from the gains' declarations and changeable live: each change is validated by the loop's own
``set_gains`` and applied bumplessly by it (:mod:`flight_control.nodes.controller_base`).
"""

from rcl_interfaces.msg import SetParametersResult

from flight_control.pid import apply_gain_changes
from flight_ros import parameters


def gain_parameter_specs(group, gains):
    """(param name, value, descriptor) of every declared field of a gains dataclass (``group``: its
    :class:`flight_sim.settings.SettingGroup`; parameters ``<section>.<field>`` in SI units,
    live-changeable: each change is checked by the loop's ``set_gains``, i.e. by the same
    declaration)."""
    out = []
    for s in group:
        value = getattr(gains, s.name)
        out.append(
            (
                s.param,
                float(value) if s.kind == "float" else value,
                parameters.descriptor_from_setting(s, read_only=False),
            )
        )
    return out


def declare_gain_parameters(node, sections):
    """Declare ``<section>.<field>`` for every gain of ``sections`` (``{section: (loop, gains,
    declarations)}``, :meth:`ControllerNode.gain_sections`); a value given at start-up is set
    through the loop's ``set_gains`` (ValueError with its reason when refused)."""
    for section, (_, gains, group) in sections.items():
        for name, default, desc in gain_parameter_specs(group, gains):
            value = parameters.declare(node, name, default, desc).value
            if value != default:
                field = name.split(".", 1)[1]
                res = sections[section][0].set_gains(**{field: value})
                if not res:
                    raise ValueError(f"parameter {name} = {value!r} refused: {res.reason}")


def on_set_gain_parameters(sections, params, logger):
    """The parameter callback of the gains: validate every gain change with the loop itself
    (refused: reason, nothing changed), then apply; returns the SetParametersResult."""
    try:
        changes = {}
        for prm in params:
            section, _, field = prm.name.partition(".")
            if section in sections and field:
                changes.setdefault(section, {})[field] = prm.value
        for section, ch in changes.items():
            loop, _, _ = sections[section]
            current = loop.gains
            new, reason = apply_gain_changes(current, ch)
            if new is None:
                return SetParametersResult(successful=False, reason=f"{section}: {reason}")
        for section, ch in changes.items():
            loop = sections[section][0]
            res = loop.set_gains(**ch)
            if not res:
                return SetParametersResult(successful=False, reason=f"{section}: {res.reason}")
            logger.info(f"{section} gains changed: {ch}")
        return SetParametersResult(successful=True)
    except Exception as exc:  # never die from a parameter request
        return SetParametersResult(successful=False, reason=f"{type(exc).__name__}: {exc}")
