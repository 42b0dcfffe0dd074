"""
Random parameter updates for the reliability tests and the soak: valid ones and broken ones.

``random_update(rng, values)`` mutates the node's current parameter values (``values``, as
``ros_parameters.values`` returns them) the way a user, a script or a fault would: small
edits that stay valid, and wrong counts, NaN/inf, duplicate points, min > max, open or
flipped meshes, wrong types, oversized lists. Every value is one a ROS parameter can carry.
"""

import math

from wire_interference.analysis.parameters import GEOMETRY_PARAMETERS
from wire_interference.live.settings import MONITOR_PARAMETERS

SPECS = {spec.name: spec for spec in GEOMETRY_PARAMETERS + MONITOR_PARAMETERS}
#: The obstacle the updates add, move and break.
OBSTACLE = 'obstacles.screen.box'


def random_update(rng, values):
    """Return a list of (name, value) for one update (1 to 3 parameters); rng: random.Random."""
    names = sorted(SPECS) + [OBSTACLE]
    update = {}
    for name in rng.sample(names, rng.choice([1, 1, 1, 2, 3])):
        update[name] = _value(rng, name, values.get(name))
    if OBSTACLE in update and rng.random() < 0.7:
        update['obstacle_names'] = rng.choice([['screen'], [], ['screen', 'screen']])
    return list(update.items())


def _value(rng, name, current):
    if name == OBSTACLE:
        return _box(rng)
    kind = SPECS[name].kind
    if kind == 'double':
        return _double(rng, current)
    if kind in ('double_array', 'double_or_double_array'):
        if kind == 'double_or_double_array' and rng.random() < 0.5:
            return _double(rng, current if isinstance(current, float) else 3.0)
        return _double_array(rng, current if isinstance(current, list) else [])
    if kind == 'integer_array':
        return _facets(rng, current or [])
    if kind == 'string':
        return rng.choice(['world', 'world', 'base', '', 'x' * 300, 'wire robot'])
    if kind == 'string_array':
        count = len(values_of(current)) or 6
        return rng.choice([[str(k + 1) for k in range(count)],
                           [f'w{k}' for k in range(count)], ['a', 'b'], [],
                           ['a'] * count, ['screen'], ['bad name']])
    return rng.choice([True, False])


def values_of(value):
    """Return a list value, or [] for anything else."""
    return value if isinstance(value, list) else []


def _double(rng, current):
    base = current if isinstance(current, float) and math.isfinite(current) else 1.0
    return rng.choice([
        base * rng.uniform(0.5, 1.5), base + rng.uniform(-0.1, 0.1), rng.uniform(0.0, 6.0),
        -abs(base) - 0.01, math.nan, math.inf, int(round(base)) or 1, 'one', True])


def _double_array(rng, current):
    edited = list(current)
    choice = rng.randrange(12)
    if choice < 4 and edited:  # a small edit that mostly stays valid
        k = rng.randrange(len(edited))
        edited[k] += rng.uniform(-0.05, 0.05)
    elif choice == 4 and edited:
        edited.pop()
    elif choice == 5:
        edited = edited[:-3] if len(edited) > 3 else edited
    elif choice == 6:
        edited += [rng.uniform(-2.0, 2.0) for _ in range(3)]
    elif choice == 7 and edited:
        edited[rng.randrange(len(edited))] = rng.choice([math.nan, math.inf, -math.inf])
    elif choice == 8 and len(edited) >= 6:
        edited[3:6] = edited[0:3]  # two coincident points
    elif choice == 9:
        return [int(round(v)) for v in edited] or [1, 2, 3]
    elif choice == 10:
        return [rng.uniform(-1.0, 1.0) for _ in range(rng.choice([0, 3, 20_000]))]
    else:
        return ['x'] * max(1, len(edited))
    return edited


def _facets(rng, current):
    facets, face = [], []
    for index in current:
        face.append(index)
        if index == -1:
            facets.append(face)
            face = []
    choice = rng.randrange(8)
    if choice == 0 and facets:
        facets.pop(rng.randrange(len(facets)))  # an open surface
    elif choice == 1 and facets:
        k = rng.randrange(len(facets))
        facets[k] = facets[k][-2::-1] + [-1]  # one facet turned the wrong way
    elif choice == 2 and facets:
        facets[0][0] = 10_000  # an index out of range
    elif choice == 3:
        return [0, 1, 2, -1] * 10_000  # more facets than accepted
    elif choice == 4:
        return [float(v) for v in current] or [0.5]
    elif choice == 5:
        return [v for face in reversed(facets) for v in face]  # same body, other order
    return [v for face in facets for v in face]


def _box(rng):
    low = [rng.uniform(-1.0, 1.0) for _ in range(3)]
    size = [rng.choice([rng.uniform(0.05, 0.5), -0.1, 0.0]) for _ in range(3)]
    box = low + [a + s for a, s in zip(low, size)]
    return rng.choice([box, box, box[:5], [int(v) for v in box]])
