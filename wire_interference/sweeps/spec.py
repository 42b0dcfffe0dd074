"""
A design sweep's specification: what varies, what each case computes, and each case's key.

A sweep file (YAML) holds one mapping, ``sweep``:

- ``analysis``: ``workspace`` (the certified 3-D workspace at each orientation),
  ``total-workspace`` (the positions free for every orientation of a set about each one) or
  ``section`` (Fig. 1 at each height of ``z``);
- ``orientations``: z-x-z Euler angles in degrees, a grid ``{psi: [...], theta: [...], phi:
  [...]}`` or a list ``[[psi, theta, phi], ...]``;
- ``sets`` (``total-workspace`` only): Euler boxes ``{spread: [[dpsi, dtheta, dphi], ...]}`` or
  tilt cones ``{tilt: [...], yaw_spread: [...]}`` about each orientation;
- ``designs``: changes of the robot's parameters, each a list of values: ``anchor_scale``
  (the anchors about their centroid), ``anchor_move: {wire, direction, offsets}`` (one anchor
  along a line), ``min_wire_length`` and ``max_wire_length`` (every wire's),
  ``platform_scale`` (the attachment points and the end-effector about C) and
  ``payload_mass`` (kg added to ``platform_mass`` at its centre of mass: the tension
  analysis on);
- ``z`` (``section`` only), ``box`` (the workspaces' box of positions, x0 y0 z0 x1 y1 z1;
  default: every position within the maximum lengths), ``resolution`` (frame units),
  ``angle_resolution`` (degrees), ``bodies`` (default true: the end-effector and the
  obstacles count), and the figure's ``measure`` (a column) against ``axis`` (a varied
  parameter).

The cases are every combination, in a fixed order. A case's ``key`` is a digest of all its
result depends on (the robot's parameters, the analysis and its settings, the case's values):
a sweep resumes by key, and a changed input is a new case.
"""

from dataclasses import dataclass
import hashlib
import itertools
import json
import math

from wire_interference.analysis.parameter_file import read_yaml
from wire_interference.errors import InputError

#: What each analysis reports per case, in the table's order (``sweeps.cases``): for the
#: workspaces, their volumes (``free``: proved; ``tensions``: proved not held, the tension
#: analysis on), then the count of cells (proved separate),
#: the largest's volume and the fragments' (not proved separate from a cell); a section's
#: areas alike. A workspace sweep's case of an orientation set (``sets``, a spread or tilt
#: not 0) is its total workspace's, without ``body``.
MEASURES = {
    'workspace': ('free', 'free_upper', 'out', 'body', 'tensions', 'undecided', 'cells',
                  'largest_cell', 'fragments'),
    'total-workspace': ('free', 'free_upper', 'witnessed', 'out', 'undecided', 'cells',
                        'largest_cell', 'fragments'),
    'section': ('area', 'free_area', 'cells', 'largest_cell', 'fragments'),
}
#: The changes of the robot a sweep may vary (``designs``), in the table's order.
DESIGNS = ('anchor_scale', 'anchor_offset', 'min_wire_length', 'max_wire_length',
           'platform_scale', 'payload_mass')
#: Most cases a sweep may have.
MAX_CASES = 100_000
#: Changes when what a key covers changes, so that no older result is taken for a new one.
KEY_VERSION = 3
_KEYS = {'analysis', 'orientations', 'sets', 'designs', 'z', 'box', 'resolution',
         'angle_resolution', 'bodies', 'measure', 'axis'}


@dataclass(frozen=True)
class Case:
    """One case: its place in the sweep, the value of each varied parameter, its key."""

    index: int
    values: dict
    key: str


@dataclass(frozen=True)
class Sweep:
    """
    A checked sweep: the analysis, its settings, the varied parameters and the cases.

    ``settings``: ``box`` (six numbers, or None: the analysis' default), ``resolution``
    (None: the analysis' default for each design),
    ``angle_resolution`` (radians or None), ``bodies``, ``anchor_move`` (the wire's index and
    the unit direction, or None). ``parameters`` are the columns of the cases' values.
    """

    analysis: str
    settings: dict
    parameters: tuple
    measure: str
    axis: str
    cases: tuple
    base: dict

    @property
    def measures(self):
        """Return the measure columns of the analysis."""
        return MEASURES[self.analysis]


def load_sweep(path, base):
    """
    Return the Sweep of the file at ``path`` for a robot of parameters ``base`` (a mapping).

    Raise InputError naming the entry at fault (``sweep.<entry>``), or ``--sweep`` for a
    file that cannot be read.
    """
    document = read_yaml(path, '--sweep')
    if not isinstance(document, dict) or not isinstance(document.get('sweep'), dict):
        raise InputError('--sweep', f'{path} has no mapping "sweep"')
    return sweep_from_mapping(document['sweep'], base)


def sweep_from_mapping(spec, base):
    """Return the Sweep that the mapping ``spec`` (a sweep file's ``sweep``) describes."""
    unknown = sorted(set(spec) - _KEYS)
    if unknown:
        raise InputError(f'sweep.{unknown[0]}',
                         f'unknown entry (known: {", ".join(sorted(_KEYS))})')
    analysis = spec.get('analysis')
    if analysis not in MEASURES:
        raise InputError('sweep.analysis', f'{analysis!r} is not one of {", ".join(MEASURES)}')
    for entry, owners in (('sets', ('total-workspace', 'workspace')),
                          ('angle_resolution', ('total-workspace', 'workspace')),
                          ('box', ('total-workspace', 'workspace')), ('z', ('section',))):
        if entry in spec and analysis not in owners:
            raise InputError(f'sweep.{entry}', f'only a {" or ".join(owners)} sweep has it, '
                                               f'not {analysis}')
    # Each factor is a list of assignments of some columns; the cases are every combination.
    factors = [_orientations(spec.get('orientations'))]
    if analysis == 'total-workspace' or 'sets' in spec:
        factors += _sets(spec.get('sets'))
    if analysis == 'section':
        factors.append(_factor('z', _numbers(spec.get('z'), 'sweep.z')))
    designs, anchor_move = _designs(spec.get('designs') or {}, base)
    factors += designs
    cases_count = math.prod(len(factor) for factor in factors)
    if cases_count > MAX_CASES:
        raise InputError('sweep', f'{cases_count} cases, more than the {MAX_CASES} accepted')
    names = tuple(name for factor in factors for name in factor[0])
    combinations = [{name: value for part in parts for name, value in part.items()}
                    for parts in itertools.product(*factors)]
    angle = _optional_positive(spec.get('angle_resolution'), 'sweep.angle_resolution')
    box = spec.get('box')
    settings = {
        'box': None if box is None else _box(box),
        'resolution': _optional_positive(spec.get('resolution'), 'sweep.resolution'),
        'angle_resolution': None if angle is None else math.radians(angle),
        'bodies': _boolean(spec.get('bodies', True), 'sweep.bodies'),
        'anchor_move': anchor_move,
    }
    measure = spec.get('measure', MEASURES[analysis][0])
    if measure not in MEASURES[analysis]:
        raise InputError('sweep.measure', f'{measure!r} is not one of '
                         f'{", ".join(MEASURES[analysis])}')
    changing = [name for name in names if len({case[name] for case in combinations}) > 1]
    axis = spec.get('axis', (changing or list(names))[0])
    if axis not in names:
        raise InputError('sweep.axis', f'{axis!r} is not one of {", ".join(names)}')
    inputs = {'analysis': analysis, 'base': base, 'settings': settings,
              'version': KEY_VERSION}
    cases = tuple(Case(index, values, case_key(inputs, values))
                  for index, values in enumerate(combinations))
    first = {}
    for case in cases:
        if first.setdefault(case.key, case.index) != case.index:
            raise InputError('sweep', f'cases {first[case.key]} and {case.index} are the same '
                             f'({case.values}): a value is listed twice')
    return Sweep(analysis, settings, names, measure, axis, cases, dict(base))


def case_key(inputs, values):
    """Return the key of a case: a digest of the canonical JSON of its inputs and values."""
    text = json.dumps({'inputs': inputs, 'values': values}, sort_keys=True,
                      separators=(',', ':'), default=_plain)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def _plain(value):
    """JSON for the values that json does not take (numpy arrays and scalars, tuples)."""
    return value.tolist() if hasattr(value, 'tolist') else list(value)


def _factor(name, values):
    return [{name: value} for value in values]


def _orientations(entry):
    """Return the orientations' factor: [{psi, theta, phi}] (degrees)."""
    axes = ('psi', 'theta', 'phi')
    if isinstance(entry, dict):
        unknown = sorted(set(entry) - set(axes))
        if unknown:
            raise InputError(f'sweep.orientations.{unknown[0]}', 'not psi, theta or phi')
        lists = [_numbers(entry.get(axis, [0.0]), f'sweep.orientations.{axis}')
                 for axis in axes]
        return [dict(zip(axes, angles)) for angles in itertools.product(*lists)]
    if isinstance(entry, list) and entry:
        return [dict(zip(axes, _triple(item, f'sweep.orientations[{k}]')))
                for k, item in enumerate(entry)]
    raise InputError('sweep.orientations', 'a grid {psi, theta, phi} or a list of '
                     '[psi, theta, phi] (degrees) is needed')


def _sets(entry):
    """Return the orientation sets' factors: Euler boxes' spreads, or cones' tilt and yaw."""
    if not isinstance(entry, dict) or not entry:
        raise InputError('sweep.sets', 'sets are {spread: [...]} or '
                         '{tilt: [...], yaw_spread: [...]}')
    if 'spread' in entry:
        if set(entry) != {'spread'}:
            raise InputError('sweep.sets', 'spread (Euler boxes) goes alone, without tilt')
        spreads = entry['spread'] if isinstance(entry['spread'], list) else [entry['spread']]
        names = ('spread_psi', 'spread_theta', 'spread_phi')
        return [[dict(zip(names, _triple(item, f'sweep.sets.spread[{k}]', 0.0)))
                 for k, item in enumerate(spreads)]]
    unknown = sorted(set(entry) - {'tilt', 'yaw_spread'})
    if unknown:
        raise InputError(f'sweep.sets.{unknown[0]}', 'not spread, tilt or yaw_spread')
    return [_factor('tilt', _numbers(entry.get('tilt'), 'sweep.sets.tilt', 0.0)),
            _factor('yaw_spread', _numbers(entry.get('yaw_spread', [0.0]),
                                           'sweep.sets.yaw_spread', 0.0))]


def _designs(entry, base):
    """Return (the designs' factors, the anchor move: (wire index, unit direction) or None)."""
    if not isinstance(entry, dict):
        raise InputError('sweep.designs', 'a mapping of design changes is needed')
    known = set(DESIGNS) - {'anchor_offset'} | {'anchor_move'}  # a move gives the offsets
    unknown = sorted(set(entry) - known)
    if unknown:
        raise InputError(f'sweep.designs.{unknown[0]}',
                         f'not one of {", ".join(sorted(known))}')
    factors, move = [], None
    for name in DESIGNS:
        if name == 'anchor_offset' and 'anchor_move' in entry:
            move, offsets = _anchor_move(entry['anchor_move'], base)
            factors.append(_factor(name, offsets))
        elif name in entry:
            if name == 'payload_mass' and base.get('platform_mass') is None:
                raise InputError(f'sweep.designs.{name}', 'the robot has no platform_mass: '
                                                          'the tension analysis is off')
            positive = name in ('anchor_scale', 'platform_scale')
            values = _numbers(entry[name], f'sweep.designs.{name}', 0.0)
            if positive and min(values) <= 0.0:
                raise InputError(f'sweep.designs.{name}', f'{entry[name]!r}: scales must be > 0')
            factors.append(_factor(name, values))
    return factors, move


def _anchor_move(entry, base):
    """Return ((wire index, unit direction), offsets) of ``designs.anchor_move``."""
    where = 'sweep.designs.anchor_move'
    if not isinstance(entry, dict) or set(entry) != {'wire', 'direction', 'offsets'}:
        raise InputError(where, 'needs wire (a name), direction [x, y, z] and offsets [...]')
    names = [str(name) for name in base.get('wire_names') or []]
    count = len(base.get('anchors') or []) // 3
    names = names or [str(k + 1) for k in range(count)]
    if str(entry['wire']) not in names:
        raise InputError(f'{where}.wire', f'{entry["wire"]!r} is not one of {", ".join(names)}')
    direction = _triple(entry['direction'], f'{where}.direction')
    length = math.sqrt(sum(v * v for v in direction))
    if length == 0.0:
        raise InputError(f'{where}.direction', 'is zero')
    unit = tuple(v / length for v in direction)
    return (names.index(str(entry['wire'])), unit), _numbers(entry['offsets'],
                                                             f'{where}.offsets')


def _box(entry):
    """Return ``box``: six finite numbers, each lower corner below its upper one."""
    values = _numbers(entry, 'sweep.box')
    if len(values) != 6 or not all(values[k] < values[k + 3] for k in range(3)):
        raise InputError('sweep.box', f'{entry!r} is not x0 y0 z0 x1 y1 z1 with each x0 < x1')
    return tuple(values)


def _triple(item, where, minimum=-math.inf):
    values = _numbers(item, where, minimum)
    if len(values) != 3:
        raise InputError(where, f'{item!r} is not three numbers')
    return tuple(values)


def _numbers(entry, where, minimum=-math.inf):
    """Return a non-empty list of finite floats >= ``minimum`` (a lone number is a list)."""
    items = entry if isinstance(entry, list) else [entry]
    if not items or any(isinstance(v, bool) or not isinstance(v, (int, float))
                        for v in items):
        raise InputError(where, f'{entry!r} is not a number or a non-empty list of numbers')
    values = [float(v) for v in items]
    if not all(math.isfinite(v) and v >= minimum for v in values):
        bound = '' if minimum == -math.inf else f' and >= {minimum:g}'
        raise InputError(where, f'{entry!r}: every value must be finite{bound}')
    return values


def _optional_positive(entry, where):
    if entry is None:
        return None
    value = _numbers(entry, where)
    if len(value) != 1 or value[0] <= 0.0:
        raise InputError(where, f'{entry!r} is not one number > 0')
    return value[0]


def _boolean(entry, where):
    if not isinstance(entry, bool):
        raise InputError(where, f'{entry!r} is not true or false')
    return entry
