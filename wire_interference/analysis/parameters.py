"""
The parameter contract of a robot description, shared by the node and the CLI.

A robot is described by ROS 2 parameters: names, kinds, defaults and limits are the
``ParameterSpec`` values of ``GEOMETRY_PARAMETERS`` (and ``obstacle_parameters``). The node
declares them; the CLI reads the same ROS 2 parameter file (``parameter_file``). Both turn the
values into a ``WireRobot`` with ``robot_from_parameters``, so a file accepted by one is
accepted by the other. Types follow ROS 2: a double parameter does not accept an integer
(write ``1.0``, not ``1``), as the node would refuse it.
"""

from dataclasses import dataclass
import math
import re

from wire_interference.analysis.robot import MAX_WIRES, Obstacle, WireRobot
from wire_interference.bodies.polyhedron import (box_polyhedron, make_polyhedron,
                                                 MAX_FACET_INDICES, MAX_VERTICES)
from wire_interference.errors import InputError
from wire_interference.tensions.statics import make_statics


@dataclass(frozen=True)
class ParameterSpec:
    """
    One parameter: name, kind, default (None: none), description and constraints.

    ``kind`` is named after the ROS 2 type: bool, double, double_array, integer_array,
    string, string_array, or double_or_double_array (a dynamically typed parameter that takes
    either). ``required`` parameters have no default; ``read_only`` ones are fixed at
    start-up; ``minimum`` bounds a double; ``max_items`` bounds the length of a list, checked
    before its items.
    """

    name: str
    kind: str
    description: str
    default: object = None
    minimum: float = None
    required: bool = False
    read_only: bool = False
    max_items: int = None


#: Largest accepted number of obstacles, and longest string.
MAX_OBSTACLES = 64
MAX_STRING_LENGTH = 256


GEOMETRY_PARAMETERS = (
    ParameterSpec('frame_id', 'string', 'Base frame of the anchors and of the poses.', 'world'),
    ParameterSpec('anchors', 'double_array',
                  'Anchor points A_1..A_n in frame_id, 3n values x, y, z.', required=True,
                  max_items=3 * MAX_WIRES),
    ParameterSpec('attachments', 'double_array',
                  'Attachment points B_1..B_n in the platform frame relative to C, 3n values.',
                  required=True, max_items=3 * MAX_WIRES),
    ParameterSpec('wire_names', 'string_array',
                  'Names of the wires, n values; default "1".."n" as in the paper. Each a '
                  'letter or digit, then letters, digits and _ (at most 32).',
                  max_items=MAX_WIRES),
    ParameterSpec('min_wire_length', 'double_or_double_array',
                  'Smallest wire length: one value, or one per wire.', required=True,
                  max_items=MAX_WIRES),
    ParameterSpec('max_wire_length', 'double_or_double_array',
                  'Largest wire length: one value, or one per wire.', required=True,
                  max_items=MAX_WIRES),
    ParameterSpec('wire_diameter', 'double',
                  "Wire diameter; 0 is the paper's line model.", 0.0, minimum=0.0),
    ParameterSpec('platform_vertices', 'double_array',
                  'End-effector vertices in the platform frame, 3m values; with '
                  'platform_facets, optional.', max_items=3 * MAX_VERTICES),
    ParameterSpec('platform_facets', 'integer_array',
                  'End-effector facets: vertex indices counter-clockwise seen from outside, '
                  'each facet ended by -1.', max_items=MAX_FACET_INDICES),
    ParameterSpec('obstacle_names', 'string_array',
                  'Names of fixed obstacles; each is described by obstacles.<name>.box or by '
                  'obstacles.<name>.vertices and obstacles.<name>.facets.',
                  max_items=MAX_OBSTACLES),
    # The tension analysis (tensions.statics): on when platform_mass and max_tension are set.
    ParameterSpec('platform_mass', 'double',
                  'Mass of the platform and its load (kg); with max_tension, turns the '
                  'tension analysis on.', minimum=0.0),
    ParameterSpec('centre_of_mass', 'double_array',
                  'Centre of mass in the platform frame relative to C (m), 3 values; '
                  'default C.', max_items=3),
    ParameterSpec('gravity', 'double_array',
                  'Gravity in frame_id (m/s^2), 3 values; default 0, 0, -9.80665.',
                  max_items=3),
    ParameterSpec('min_tension', 'double_or_double_array',
                  'Smallest tension of a wire (N, >= 0): one value, or one per wire; '
                  'default 0.', max_items=MAX_WIRES),
    ParameterSpec('max_tension', 'double_or_double_array',
                  'Largest tension of a wire (N, > min_tension): one value, or one per wire.',
                  max_items=MAX_WIRES),
    ParameterSpec('external_wrench_box', 'double_array',
                  'Half-widths of a box of external wrenches the platform must also resist, '
                  'in frame_id: fx, fy, fz (N), mx, my, mz (N m about C).', max_items=6),
    ParameterSpec('external_wrench_vertices', 'double_array',
                  'Or the vertices of that set, 6 values each (fx .. mz).', max_items=6 * 256),
    ParameterSpec('moment_length', 'double',
                  'Moments are divided by it (m) so that margins are in N.', 1.0),
)

GEOMETRY_PARAMETER_NAMES = frozenset(spec.name for spec in GEOMETRY_PARAMETERS)

#: Pattern of an obstacle name: it becomes part of parameter names.
OBSTACLE_NAME = re.compile(r'[A-Za-z][A-Za-z0-9_]*')
#: The fields of an obstacle's parameters, ``obstacles.<name>.<field>``.
OBSTACLE_FIELDS = ('box', 'vertices', 'facets')


def is_obstacle_parameter(name):
    """Return whether ``name`` is a parameter of an obstacle: ``obstacles.<name>.<field>``."""
    parts = name.split('.')
    return (len(parts) == 3 and parts[0] == 'obstacles'
            and OBSTACLE_NAME.fullmatch(parts[1]) is not None and parts[2] in OBSTACLE_FIELDS)


def obstacle_parameters(name):
    """Return the ParameterSpecs that describe obstacle ``name``."""
    prefix = f'obstacles.{name}'
    return (
        ParameterSpec(f'{prefix}.box', 'double_array',
                      f'Obstacle {name!r} as an axis-aligned box in frame_id: '
                      'xmin, ymin, zmin, xmax, ymax, zmax.'),
        ParameterSpec(f'{prefix}.vertices', 'double_array',
                      f'Obstacle {name!r} vertices in frame_id, 3m values.',
                      max_items=3 * MAX_VERTICES),
        ParameterSpec(f'{prefix}.facets', 'integer_array',
                      f'Obstacle {name!r} facets, as for platform_facets.',
                      max_items=MAX_FACET_INDICES),
    )


def check_kind(spec, value):
    """Return ``value`` converted to plain Python if it fits ``spec.kind``, else raise."""
    name, kind = spec.name, spec.kind
    if spec.max_items is not None and _is_sequence(value) and len(value) > spec.max_items:
        raise InputError(name, f'{len(value)} values, more than the {spec.max_items} accepted')
    if kind == 'double_or_double_array':
        return _as_double_array(name, value) if _is_sequence(value) else _as_double(name, value)
    if kind == 'double':
        return _as_double(name, value)
    if kind == 'double_array':
        return _as_double_array(name, value)
    if kind == 'integer_array':
        if not _is_sequence(value):
            raise InputError(name, f'expected a list of integers, got {_type_name(value)}')
        return [_as_integer(name, item) for item in value]
    if kind == 'string':
        if not isinstance(value, str):
            raise InputError(name, f'expected a string, got {_type_name(value)}')
        return _short(name, value)
    if kind == 'string_array':
        if not _is_sequence(value) or not all(isinstance(item, str) for item in value):
            raise InputError(name, f'expected a list of strings, got {_type_name(value)}')
        return [_short(name, item) for item in value]
    if kind == 'bool':
        if not isinstance(value, bool):
            raise InputError(name, f'expected true or false, got {_type_name(value)}')
        return value
    raise ValueError(f'unknown parameter kind {kind!r}')


def robot_from_parameters(values):
    """
    Build a WireRobot from a mapping of parameter names to values.

    Missing optional parameters take their defaults; ``anchors``, ``attachments``,
    ``min_wire_length`` and ``max_wire_length`` are required. Raises InputError naming the
    parameter and the problem.
    """
    checked = {spec.name: checked_value(spec, values) for spec in GEOMETRY_PARAMETERS}
    return WireRobot(
        anchors=checked['anchors'],
        attachments=checked['attachments'],
        min_lengths=checked['min_wire_length'],
        max_lengths=checked['max_wire_length'],
        wire_names=checked['wire_names'],
        wire_diameter=checked['wire_diameter'],
        frame_id=checked['frame_id'],
        platform=_platform(checked['platform_vertices'], checked['platform_facets']),
        obstacles=_obstacles(checked['obstacle_names'] or [], values),
        statics=make_statics(
            len(checked['anchors']) // 3, checked['platform_mass'],
            (checked['min_tension'], checked['max_tension']), checked['centre_of_mass'],
            checked['gravity'], checked['external_wrench_box'],
            checked['external_wrench_vertices'], checked['moment_length']),
    )


def checked_value(spec, values):
    """Return a parameter's value checked against its spec, its default when unset."""
    value = values.get(spec.name)
    if value is None:
        value = spec.default
    if value is None:
        if spec.required:
            raise InputError(spec.name, 'required parameter is not set')
        return None
    value = check_kind(spec, value)
    if spec.minimum is not None and value < spec.minimum:
        raise InputError(spec.name, f'{value:g} is below {spec.minimum:g}')
    return value


def _platform(vertices, facets):
    if not vertices and not facets:
        return None
    if vertices is None or facets is None:
        missing = 'platform_vertices' if vertices is None else 'platform_facets'
        raise InputError(missing, 'platform_vertices and platform_facets go together')
    return make_polyhedron(vertices, facets, 'platform_vertices', 'platform_facets')


def _obstacles(names, values):
    obstacles = []
    for name in names:
        if not OBSTACLE_NAME.fullmatch(name):
            raise InputError('obstacle_names', f'{name!r} is not a letter followed by letters, '
                                               'digits or _')
        if names.count(name) > 1:
            raise InputError('obstacle_names', f'{name!r} is used twice')
        box, vertices, facets = (checked_value(spec, values)
                                 for spec in obstacle_parameters(name))
        prefix = f'obstacles.{name}'
        vertices, facets = vertices or None, facets or None
        if box is not None and (vertices is not None or facets is not None):
            raise InputError(f'{prefix}.box', 'give a box or vertices and facets, not both')
        if box is not None:
            if len(box) != 6:
                raise InputError(f'{prefix}.box', f'{len(box)} values, expected 6 '
                                                  '(xmin, ymin, zmin, xmax, ymax, zmax)')
            body = box_polyhedron(box[:3], box[3:], f'{prefix}.box')
        elif vertices is None or facets is None:
            raise InputError(f'{prefix}.box', f'obstacle {name!r} has neither a box nor '
                                              'vertices and facets')
        else:
            body = make_polyhedron(vertices, facets, f'{prefix}.vertices', f'{prefix}.facets')
        obstacles.append(Obstacle(name, body))
    return tuple(obstacles)


def _is_sequence(value):
    return isinstance(value, (list, tuple))


def _type_name(value):
    if isinstance(value, bool):
        return 'a bool'
    if isinstance(value, int):
        return f'the integer {value}'
    if isinstance(value, float):
        return f'the double {value}'
    if isinstance(value, str):
        return f'the string {value!r}'
    if _is_sequence(value):
        return 'a list'
    return type(value).__name__


def _as_double(name, value):
    if isinstance(value, bool) or not isinstance(value, float):
        hint = f' (write {value}.0)' if isinstance(value, int) and not isinstance(
            value, bool) else ''
        raise InputError(name, f'expected a double, got {_type_name(value)}{hint}')
    if not math.isfinite(value):
        raise InputError(name, f'{value} is not finite')
    return value


def _as_double_array(name, value):
    if not _is_sequence(value):
        raise InputError(name, f'expected a list of doubles, got {_type_name(value)}')
    for index, item in enumerate(value):
        if isinstance(item, bool) or not isinstance(item, float):
            raise InputError(
                name, f'item {index} is {_type_name(item)}, expected a double (write 1.0, not 1)')
    return [float(item) for item in value]


def _short(name, text):
    if len(text) > MAX_STRING_LENGTH:
        raise InputError(name, f'a string of {len(text)} characters, more than the '
                               f'{MAX_STRING_LENGTH} accepted')
    return text


def _as_integer(name, value):
    if isinstance(value, bool) or not isinstance(value, int):
        raise InputError(name, f'expected an integer, got {_type_name(value)}')
    return value
