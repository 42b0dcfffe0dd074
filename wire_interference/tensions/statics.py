"""
What holding the platform asks of the wires: its mass, the tension limits, the wrenches.

``Statics`` is the validated part of a robot description that the tension analysis reads
(``capacity``). Units: kilograms, metres, newtons; wrenches are (force, moment) in the base
frame, a moment in N m about C. Construction raises InputError naming the parameter at fault.
"""

from dataclasses import dataclass

import numpy as np

from wire_interference.errors import InputError

#: Standard gravity (m/s^2), the default of ``gravity``: straight down the base frame's z.
STANDARD_GRAVITY = 9.80665


@dataclass(frozen=True, eq=False)
class Statics:
    """
    The platform's load and the wires' limits, for m wires.

    ``mass`` (kg) and ``centre_of_mass`` (3,), in the platform frame relative to C;
    ``gravity`` (3,) in the base frame (m/s^2); ``min_tensions`` and ``max_tensions`` (m,) in
    N. The external wrenches applied to the platform (base frame, force in N and moment about
    C in N m) are the sums of a point of the box of half-widths ``external_box`` (6,) and of
    the hull of the vertices ``external`` (v, 6) (the origin alone when none): the platform
    must be held against gravity plus any of them. ``moment_length`` (m) divides every
    moment, so that a margin is in newtons.
    """

    mass: float
    centre_of_mass: np.ndarray
    gravity: np.ndarray
    min_tensions: np.ndarray
    max_tensions: np.ndarray
    external_box: np.ndarray
    external: np.ndarray
    moment_length: float = 1.0

    def __post_init__(self):
        """Check the values and make the arrays read-only."""
        mass = _finite(self.mass, 'platform_mass')
        if mass < 0.0:
            raise InputError('platform_mass', f'{mass:g} kg is negative')
        length = _finite(self.moment_length, 'moment_length')
        if length <= 0.0:
            raise InputError('moment_length', f'{length:g} m: must be > 0')
        object.__setattr__(self, 'mass', mass)
        object.__setattr__(self, 'moment_length', length)
        for parameter, name in (('centre_of_mass', 'centre_of_mass'), ('gravity', 'gravity'),
                                ('min_tension', 'min_tensions'),
                                ('max_tension', 'max_tensions'),
                                ('external_wrench_box', 'external_box'),
                                ('external_wrench_vertices', 'external')):
            array = np.array(getattr(self, name), dtype=float)
            if not np.isfinite(array).all():
                raise InputError(parameter, 'a value is not finite')
            array.setflags(write=False)
            object.__setattr__(self, name, array)
        low, high = self.min_tensions, self.max_tensions
        for k in range(len(high)):
            if low[k] < 0.0:
                raise InputError('min_tension', f'{low[k]:g} N for wire {k + 1}: a wire '
                                                'cannot push (t_min >= 0)')
            if high[k] <= low[k]:
                raise InputError('max_tension', f'{high[k]:g} N for wire {k + 1} is not above '
                                                f'min_tension {low[k]:g} N')

    @property
    def gravity_force(self):
        """Return gravity's force on the platform, m g (3,), in N."""
        return self.mass * self.gravity


def make_statics(n, mass, limits, centre_of_mass=None, gravity=None, box=None,
                 vertices=None, moment_length=1.0):
    """
    Return the Statics of n wires from parameter values, None when the analysis is off.

    ``limits`` is (min_tension, max_tension), each one value, one per wire, or None. The
    analysis is on when ``mass`` and max_tension are given; any other of its parameters
    without them is an error. ``box`` holds the six half-widths of a box of external
    wrenches (fx, fy, fz, mx, my, mz), ``vertices`` 6v values, one wrench per six; with both,
    the external wrenches are their sums. An empty list is a parameter not set, as for the
    other lists of a description.
    """
    low, high = limits
    centre_of_mass, gravity, box, vertices = (value or None for value in (
        centre_of_mass, gravity, box, vertices))
    if mass is None and high is None:
        given = [name for name, value in (('min_tension', low),
                                          ('centre_of_mass', centre_of_mass),
                                          ('gravity', gravity), ('external_wrench_box', box),
                                          ('external_wrench_vertices', vertices))
                 if value is not None]
        if given:
            raise InputError(given[0], 'set platform_mass and max_tension to analyse tensions')
        return None
    if high is None:
        raise InputError('max_tension', 'platform_mass is set: the tension analysis needs '
                                        'max_tension too')
    if mass is None:
        raise InputError('platform_mass', 'max_tension is set: the tension analysis needs '
                                          'the platform mass too (0.0 for none)')
    low = _per_wire(0.0 if low is None else low, 'min_tension', n)
    high = _per_wire(high, 'max_tension', n)
    centre = _vector(centre_of_mass or [0.0, 0.0, 0.0], 'centre_of_mass', 3)
    gravity = _vector(gravity or [0.0, 0.0, -STANDARD_GRAVITY], 'gravity', 3)
    box = np.zeros(6) if box is None else _vector(box, 'external_wrench_box', 6)
    if (box < 0.0).any():
        axis = int(np.flatnonzero(box < 0.0)[0])
        raise InputError('external_wrench_box', f'half-width {axis} is {box[axis]:g}: must be '
                                                '>= 0')
    if vertices is None:
        external = np.zeros((1, 6))
    elif len(vertices) % 6:
        raise InputError('external_wrench_vertices', f'{len(vertices)} values is not a '
                                                     'multiple of 6 (fx .. mz)')
    else:
        external = np.asarray(vertices, dtype=float).reshape(-1, 6)
    return Statics(mass, centre, gravity, low, high, box, external, moment_length)


def _finite(value, name):
    value = float(value)
    if not np.isfinite(value):
        raise InputError(name, f'{value} is not finite')
    return value


def _vector(values, name, size):
    array = np.asarray(values, dtype=float).ravel()
    if array.size != size:
        raise InputError(name, f'{array.size} values, expected {size}')
    return array


def _per_wire(values, name, n):
    array = np.atleast_1d(np.asarray(values, dtype=float)).ravel()
    if array.size == 1:
        array = np.full(n, array[0])
    if array.size != n:
        raise InputError(name, f'{array.size} values for {n} wires (give 1 or {n})')
    return array
