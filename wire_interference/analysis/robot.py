"""
The robot model of the paper (§2): anchors A_i on the base, attachments B_i on the platform.

Lengths are in the units of the frame (metres for ROS). Wire i runs from A_i (base frame) to
``B_i = C + R b_i``, where C is the reference point of the platform and ``b_i`` the
attachment point in the platform frame. Optionally the end-effector is a closed polyhedron
(§4, platform frame) and fixed obstacles are polyhedra in the base frame. No two anchors
may coincide; attachments may (within RELATIVE_TOLERANCE of the scale they are made one):
wires that share B_i (a point mass, where every b_i = 0, or wires tied at one point) are a
pair of their own in the margin model (``margins``).
"""

from dataclasses import dataclass, field
import itertools
import re

import numpy as np

from wire_interference.bodies.interference import surface_distances
from wire_interference.errors import InputError
from wire_interference.geometry.tolerances import RELATIVE_TOLERANCE, TINY
from wire_interference.tensions.capacity import is_point_mass

#: Largest accepted number of wires: the per-pose work grows with the n(n-1)/2 pairs.
MAX_WIRES = 64


@dataclass(frozen=True, eq=False)
class Obstacle:
    """A fixed obstacle: a name and a closed Polyhedron in the base frame."""

    name: str
    body: object


@dataclass(frozen=True, eq=False)
class WireRobot:
    """
    A validated wire robot; construction raises InputError naming the parameter at fault.

    ``anchors`` and ``attachments`` are (n, 3) arrays, ``min_lengths`` and ``max_lengths``
    (n,) arrays. The arrays are made read-only so that a robot can be shared safely.
    """

    anchors: np.ndarray
    attachments: np.ndarray
    min_lengths: np.ndarray
    max_lengths: np.ndarray
    wire_names: tuple = None
    wire_diameter: float = 0.0
    frame_id: str = 'world'
    platform: object = None
    obstacles: tuple = ()
    #: The tension analysis' Statics (``tensions.statics``); None: off.
    statics: object = None
    pairs: tuple = field(init=False)

    def __post_init__(self):
        anchors = _points(self.anchors, 'anchors', 'A')
        attachments = _points(self.attachments, 'attachments', 'B')
        n = len(anchors)
        if n < 2:
            raise InputError('anchors', f'{n} wire given, at least 2 are needed')
        if n > MAX_WIRES:
            raise InputError('anchors', f'{n} wires, more than the {MAX_WIRES} accepted')
        if len(attachments) != n:
            raise InputError(
                'attachments', f'{len(attachments)} attachment points for {n} anchors')
        scale = _scale(anchors, attachments)
        _reject_coincident(anchors, 'anchors', 'A', scale)
        attachments = _shared_points(attachments, scale)
        names = _wire_names(self.wire_names, n)
        min_lengths = _lengths(self.min_lengths, 'min_wire_length', names)
        max_lengths = _lengths(self.max_lengths, 'max_wire_length', names)
        for k in range(n):
            if min_lengths[k] > max_lengths[k]:
                raise InputError(
                    'min_wire_length',
                    f'{min_lengths[k]:g} for wire {names[k]!r} exceeds max_wire_length '
                    f'{max_lengths[k]:g}')
            if max_lengths[k] == 0.0:
                raise InputError('max_wire_length', f'0 for wire {names[k]!r}: must be > 0')
        diameter = float(self.wire_diameter)
        if not np.isfinite(diameter) or diameter < 0.0:
            raise InputError('wire_diameter', f'{diameter:g} is not a finite value >= 0')
        if not isinstance(self.frame_id, str) or not self.frame_id:
            raise InputError('frame_id', 'must be a non-empty string')
        if self.platform is not None:
            _reject_inside(self.platform, attachments, 'attachments', 'B', 'the end-effector',
                           'attach the wire where it leaves the body')
        for obstacle in self.obstacles:
            _reject_inside(obstacle.body, anchors, 'anchors', 'A', f'obstacle {obstacle.name!r}',
                           'an anchor may lie on an obstacle, not in it')
        if self.statics is not None and len(self.statics.max_tensions) != n:
            raise InputError('max_tension', f'{len(self.statics.max_tensions)} values for {n} '
                                            'wires')
        if self.statics is not None and is_point_mass(attachments, scale):
            _reject_moments(self.statics)
        object.__setattr__(self, 'obstacles', tuple(self.obstacles))
        for name, value in (('anchors', anchors), ('attachments', attachments),
                            ('min_lengths', min_lengths), ('max_lengths', max_lengths)):
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        object.__setattr__(self, 'wire_names', names)
        object.__setattr__(self, 'wire_diameter', diameter)
        object.__setattr__(self, 'pairs', tuple(itertools.combinations(range(n), 2)))

    @property
    def wire_count(self):
        """Return n, the number of wires."""
        return len(self.anchors)

    @property
    def scale(self):
        """Return a length that sizes the robot; tolerances on lengths are relative to it."""
        return max(_scale(self.anchors, self.attachments), float(self.max_lengths.max()))

    def pair_name(self, i, j):
        """Return the display name ``"<name_i>-<name_j>"`` of a wire pair."""
        return f'{self.wire_names[i]}-{self.wire_names[j]}'

    def attachment_points(self, position, rotation):
        """Return the (n, 3) base-frame points B_i = C + R b_i for a pose."""
        return np.asarray(position, dtype=float) + self.attachments @ np.asarray(rotation).T


def _points(values, parameter, letter):
    array = np.asarray(values, dtype=float).ravel()
    if array.size % 3:
        raise InputError(
            parameter, f'{array.size} values is not a multiple of 3 (x, y, z per point)')
    points = array.reshape(-1, 3).copy()
    bad = np.argwhere(~np.isfinite(points))
    if len(bad):
        k, axis = bad[0]
        raise InputError(
            parameter, f'{letter}_{k + 1} {"xyz"[axis]} is {points[k, axis]} (not finite)')
    return points


def _scale(anchors, attachments):
    span = float(np.ptp(anchors, axis=0).max())
    reach = float(np.linalg.norm(attachments, axis=1).max())
    return max(span + 2.0 * reach, TINY)


def _reject_coincident(points, parameter, letter, scale):
    tolerance = RELATIVE_TOLERANCE * scale
    for i, j in itertools.combinations(range(len(points)), 2):
        if np.linalg.norm(points[i] - points[j]) <= tolerance:
            raise InputError(parameter, f'{letter}_{i + 1} and {letter}_{j + 1} coincide')


def _shared_points(points, scale):
    """
    Return ``points`` (n, 3), each within RELATIVE_TOLERANCE x scale of an earlier one on it.

    Wires whose attachments coincide share B exactly (a shared pair, ``margins``), so that
    every analysis sees e = R (b_j - b_i) = 0 for them.
    """
    points = points.copy()
    tolerance = RELATIVE_TOLERANCE * scale
    for i, j in itertools.combinations(range(len(points)), 2):
        if np.linalg.norm(points[i] - points[j]) <= tolerance:
            points[j] = points[i]
    return points


def _reject_moments(statics):
    """Refuse what a point mass (3 degrees of freedom: forces only) cannot take: moments."""
    why = 'must be 0 for a point mass (every attachment at C: the wires take no moment)'
    if np.any(statics.centre_of_mass != 0.0):
        raise InputError('centre_of_mass', why)
    if np.any(statics.external_box[3:] != 0.0):
        raise InputError('external_wrench_box', f'the half-widths of moments {why}')
    if np.any(statics.external[:, 3:] != 0.0):
        raise InputError('external_wrench_vertices', f'the moments {why}')


def _reject_inside(body, points, parameter, letter, what, advice):
    inside = body.winding_numbers(points) > 0.5
    depth = surface_distances(body, points)
    for k in np.flatnonzero(inside & (depth > body.tolerance)):
        raise InputError(parameter, f'{letter}_{k + 1} lies inside {what} ({depth[k]:.3g} from '
                                    f'its surface): {advice}')


#: The most characters of a wire name.
MAX_WIRE_NAME = 32
#: A wire name: a letter or digit, then letters, digits and ``_``. No ``-`` (it joins the
#: names of a pair, ``1-2``), no ``/`` (diagnostic_aggregator splits names there), no space.
WIRE_NAME = re.compile(f'[A-Za-z0-9][A-Za-z0-9_]{{0,{MAX_WIRE_NAME - 1}}}')


def _wire_names(names, n):
    if names is None or len(names) == 0:
        return tuple(str(k + 1) for k in range(n))
    names = tuple(names)
    if len(names) != n:
        raise InputError('wire_names', f'{len(names)} names for {n} wires')
    for name in names:
        if not isinstance(name, str) or not WIRE_NAME.fullmatch(name):
            raise InputError('wire_names', f'{name!r} is not a wire name: a letter or digit, '
                                           f'then letters, digits and _, at most '
                                           f'{MAX_WIRE_NAME} characters')
    if len(set(names)) != n:
        duplicate = next(name for name in names if names.count(name) > 1)
        raise InputError('wire_names', f'{duplicate!r} is used twice')
    return names


def _lengths(values, parameter, names):
    n = len(names)
    array = np.atleast_1d(np.asarray(values, dtype=float)).ravel()
    if array.size == 1:
        array = np.full(n, array[0])
    if array.size != n:
        raise InputError(parameter, f'{array.size} values for {n} wires (give 1 or {n})')
    for k, value in enumerate(array):
        if not np.isfinite(value) or value < 0.0:
            raise InputError(
                parameter, f'{value:g} for wire {names[k]!r} is not a finite value >= 0')
    return array.copy()
