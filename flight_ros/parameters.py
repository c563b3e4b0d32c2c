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
    setting, and read-only as declared unless ``read_only`` says otherwise."""
    ro = setting.read_only if read_only is None else read_only
    rng = setting.param_range()
    if setting.kind == "float":
        return float_descriptor(setting.param_doc(), *(rng or (None, None)), read_only=ro)
    if setting.kind == "int":
        return int_descriptor(setting.param_doc(), *rng, read_only=ro)
    names = {
        "str": "string",
        "bool": "bool",
        "float_array": "double_array",
        "str_array": "string_array",
    }
    return typed_descriptor(
        setting.param_doc(), names[setting.kind], ro, "|".join(setting.choices)
    )
