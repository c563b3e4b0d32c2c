"""ROS parameter descriptors, made from the cores' declarations (:mod:`flight_sim.settings`).

One implementation for every node (simulator, controllers, analysis).  Light on purpose: it loads
neither numpy nor the numba kernels (:mod:`flight_ros.ros_convert` does), so the analysis node
declares its parameters without them.
"""

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, ParameterType


def float_descriptor(description, lo=None, hi=None, read_only=False):
    """ParameterDescriptor for a double, with an inclusive range [lo, hi] when both are given."""
    d = ParameterDescriptor(
        description=description, type=ParameterType.PARAMETER_DOUBLE, read_only=read_only
    )
    if lo is not None and hi is not None:
        d.floating_point_range = [
            FloatingPointRange(from_value=float(lo), to_value=float(hi), step=0.0)
        ]
    return d


def int_descriptor(description, lo, hi, read_only=False):
    return ParameterDescriptor(
        description=description,
        type=ParameterType.PARAMETER_INTEGER,
        read_only=read_only,
        integer_range=[IntegerRange(from_value=int(lo), to_value=int(hi), step=1)],
    )


def typed_descriptor(description, type_name, read_only=False, constraints=""):
    """Descriptor for 'string', 'bool', 'double_array', 'string_array' parameters."""
    types = {
        "string": ParameterType.PARAMETER_STRING,
        "bool": ParameterType.PARAMETER_BOOL,
        "double_array": ParameterType.PARAMETER_DOUBLE_ARRAY,
        "string_array": ParameterType.PARAMETER_STRING_ARRAY,
    }
    return ParameterDescriptor(
        description=description,
        type=types[type_name],
        read_only=read_only,
        additional_constraints=constraints,
    )


def descriptor_from_setting(setting, read_only=None):
    """ParameterDescriptor of a :class:`flight_sim.settings.Setting`: its type, one-line doc with
    unit and range, the range in the parameter's units
    (:meth:`~flight_sim.settings.Setting.param_range`; none when open-ended or admitting inf: the
    core's check refuses those values), ``additional_constraints`` = the choices of a string
    setting, and read-only as declared unless ``read_only`` says otherwise (the description then
    says so, for `ros2 param describe`)."""
    ro = setting.read_only if read_only is None else read_only
    rng = setting.param_range()
    doc = setting.param_doc() + (
        f"; read-only: set at start (-p {setting.param}:=...), not changeable live" if ro else ""
    )
    if setting.kind == "float":
        return float_descriptor(doc, *(rng or (None, None)), read_only=ro)
    if setting.kind == "int":
        return int_descriptor(doc, *rng, read_only=ro)
    names = {
        "str": "string",
        "bool": "bool",
        "float_array": "double_array",
        "str_array": "string_array",
    }
    return typed_descriptor(doc, names[setting.kind], ro, "|".join(setting.choices))


def _as_double(param, declared_type):
    """``param`` as a double (array) when it is an integer (array) and ``declared_type`` is double
    (array); else unchanged."""
    from rclpy.parameter import Parameter

    if declared_type == ParameterType.PARAMETER_DOUBLE and param.type_ == Parameter.Type.INTEGER:
        return Parameter(param.name, Parameter.Type.DOUBLE, float(param.value))
    if (
        declared_type == ParameterType.PARAMETER_DOUBLE_ARRAY
        and param.type_ == Parameter.Type.INTEGER_ARRAY
    ):
        return Parameter(param.name, Parameter.Type.DOUBLE_ARRAY, [float(v) for v in param.value])
    return param


def accept_integers_for_doubles(node):
    """Let ``node`` take an integer where it declared a double (``ros2 param set /n roll.k_phi 2``,
    ``-p roll.k_phi:=2``, an integer in a parameter file): rclpy types ``2`` as an integer and
    refuses it for a double parameter ("Wrong parameter type"), where users type integers.

    Installs a pre-set callback (rclpy runs it before its type check, for every set request) that
    turns an integer (array) for a declared double (array) into the double of the same value, so
    the node stores and reports a double.  Declarations go through :func:`declare`, which does the
    same for start-up overrides (rclpy applies those without the pre-set callback).
    """

    def pre_set(params):
        out = []
        for p in params:
            declared = node.has_parameter(p.name)
            out.append(_as_double(p, node.describe_parameter(p.name).type) if declared else p)
        return out

    node.add_pre_set_parameters_callback(pre_set)


def declare(node, name, default, descriptor):
    """``node.declare_parameter(name, default, descriptor)``, an integer start-up override of a
    double parameter (``-p k:=2``, a parameter file) taken as that double first
    (:func:`accept_integers_for_doubles`).

    rclpy keeps the start-up overrides in ``Node._parameter_overrides`` and has no public way to
    change one before the declaration checks its type; an unexpected rclpy layout leaves them as
    they are (the declaration then refuses the integer with rclpy's own message)."""
    overrides = getattr(node, "_parameter_overrides", None)
    if isinstance(overrides, dict) and name in overrides:
        overrides[name] = _as_double(overrides[name], descriptor.type)
    return node.declare_parameter(name, default, descriptor)
