"""
The parameter contract on an rclpy node: declaration with descriptors, and reading back.

Every parameter is declared with ``dynamic_typing`` and checked by the core
(``analysis.parameters.check_kind``), so that a wrong type is refused with a reason that names the
parameter, as the CLI does (rclpy's own type check does not name it). Descriptors carry the
description, the type (in ``additional_constraints``), ranges for scalars, and
``read_only`` for the parameters whose spec says so (``safe_period``, ``lock_geometry``,
``reliable_pose``) and, when ``lock_geometry`` is true, every geometry parameter.
"""

import sys

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor
from rclpy.exceptions import InvalidParameterValueException
from rclpy.parameter import Parameter

from wire_interference.analysis.parameters import (GEOMETRY_PARAMETERS, OBSTACLE_NAME,
                                                   obstacle_parameters)
from wire_interference.errors import InputError
from wire_interference.live.settings import MONITOR_PARAMETERS

_TYPE_TEXT = {'bool': 'bool', 'double': 'double', 'double_array': 'double[]',
              'double_or_double_array': 'double or double[]', 'integer_array': 'integer[]',
              'string': 'string', 'string_array': 'string[]'}


def descriptor(spec, read_only):
    """Return the ParameterDescriptor of a ParameterSpec."""
    result = ParameterDescriptor(name=spec.name, description=spec.description,
                                 additional_constraints=f'type: {_TYPE_TEXT[spec.kind]}',
                                 read_only=read_only, dynamic_typing=True)
    if spec.kind == 'double' and spec.minimum is not None:
        result.floating_point_range = [FloatingPointRange(
            from_value=spec.minimum, to_value=sys.float_info.max, step=0.0)]
    return result


def declare(node):
    """
    Declare every parameter of the contract on ``node`` (values from its overrides).

    Raises InputError when rclpy refuses an override against its descriptor's range.
    """
    for spec in MONITOR_PARAMETERS:
        _declare(node, spec, spec.default, spec.read_only)
    locked = node.get_parameter('lock_geometry').value is True
    for spec in GEOMETRY_PARAMETERS:
        _declare(node, spec, spec.default, locked)
    names = plain(node.get_parameter('obstacle_names'))
    for name in names if isinstance(names, list) else []:
        if isinstance(name, str) and OBSTACLE_NAME.fullmatch(name):
            for spec in obstacle_parameters(name):
                if not node.has_parameter(spec.name):
                    _declare(node, spec, None, locked)


def _declare(node, spec, default, read_only):
    parameter_descriptor = descriptor(spec, read_only)
    try:
        node.declare_parameter(spec.name, default, parameter_descriptor)
    except InvalidParameterValueException as error:
        if not parameter_descriptor.floating_point_range:
            raise InputError(spec.name, f'refused by rclpy: {error}') from None
        limits = parameter_descriptor.floating_point_range[0]
        raise InputError(spec.name, f'out of the range [{limits.from_value:g}, '
                                    f'{limits.to_value:g}] of its descriptor') from None


def values(node):
    """Return every declared parameter of ``node`` as plain Python (None when unset)."""
    return {name: plain(parameter)
            for name, parameter in node.get_parameters_by_prefix('').items()}


def plain(parameter):
    """Return a parameter's value as plain Python: lists for arrays, None when not set."""
    if parameter.type_ == Parameter.Type.NOT_SET:
        return None
    value = parameter.value
    if parameter.type_ in (Parameter.Type.BYTE_ARRAY, Parameter.Type.BOOL_ARRAY,
                           Parameter.Type.INTEGER_ARRAY, Parameter.Type.DOUBLE_ARRAY,
                           Parameter.Type.STRING_ARRAY):
        return list(value)
    return value
