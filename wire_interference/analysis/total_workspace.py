"""
The total orientation workspace, certified: positions of C free for every orientation of a set.

Over a set of orientations (``orientation_sets``) the wire-wire contacts sweep volumes. A
position C belongs to the set's workspace when every orientation of the set is free there:
every length within its limits, no two wires touching, no wire in a body. A box of C is split
in eight, and the set's box of parameters in two along its widest side, until each leaf of C
is *proved* one of

- ``free``: for every C of the box and every R of the set. At the centre C0 and the
  representative R* of a box of parameters the pose is evaluated (``evaluation``); every
  point that a margin measures moves by at most ``h + s (lever + ...)`` over the boxes
  (h the half diagonal of the box of C, s the chord of the angle bound,
  ``orientation_sets.margin_levers_into``) and every margin is 1-Lipschitz in it, so a margin
  beyond that bound proves its box of parameters; the leaf is free when all are proved;
- ``out``: for every C of the box one orientation of the set, R*, is not free: a length is
  outside its limits on the whole box (the closed form of ``workspace.length_state``) or a
  pair's wire distance at C0 is below contact by more than h (1-Lipschitz in C at fixed R);
- ``witnessed``: partly out: its centre C0 is not free at R* (the pose is its witness);

or it is ``undecided`` at the resolutions (the box of C's longest edge, the angle bound of
the boxes of parameters). A box of parameters proved for a box of C holds for its parts: the
children of a box check only those its own checks left. The free leaves joined across faces
are the connected pieces of the certified inner part.
"""

from dataclasses import dataclass
import math
import time

import numpy as np

from wire_interference.analysis.evaluation import (ALLOWANCE, ANCHORS, ATTACHMENTS,
                                                   CONSTANTS, evaluate_into, ITEM_ANCHORED,
                                                   ITEM_LIMITS, PAIR_DISTANCES, POSE_FIELDS,
                                                   PoseEvaluator, POSITION, ROTATION, SIZES)
from wire_interference.analysis.margins import (chord, displacement, lengths_on_box,
                                                proved_touching)
from wire_interference.analysis.octree import (checked_box, checked_positive, components,
                                               leaf_table, LeafTree, leaves_of, MAX_LEAVES,
                                               push_children, subdivision_levels)
from wire_interference.analysis.orientation_sets import (margin_levers_into,
                                                         representative_into,
                                                         set_rotation_into)
from wire_interference.analysis.states import Labelled
from wire_interference.errors import InputError
from wire_interference.geometry.jit import floats_table, ints_table, kernel
from wire_interference.geometry.layout import field

#: Default resolutions: of positions, as a fraction of the robot's scale, and of angles, as a
#: fraction of the set's spread.
POSITION_FRACTION = 1.0 / 32.0
ANGLE_FRACTION = 1.0 / 8.0


class TotalLeaf(Labelled):
    """What a leaf of the total orientation workspace is proved to be (module documentation)."""

    FREE = 0
    OUT = 1
    WITNESSED = 2
    UNDECIDED = 3


#: The classes as the kernels' codes.
_FREE, _OUT, _WITNESSED, _UNDECIDED = (int(leaf) for leaf in TotalLeaf)
#: What the kernel returns when one of its arrays is too small, by array.
FULL_LEAVES, FULL_POOL, FULL_WORK = -1, -2, -3


@dataclass(frozen=True, eq=False)
class Piece:
    """One connected piece of the certified free leaves: volume, bounding box, a point in it."""

    volume: float
    bounds: tuple
    point: tuple
    leaves: np.ndarray


@dataclass(frozen=True, eq=False)
class TotalWorkspace(LeafTree):
    """
    The certified total orientation workspace of a robot over ``orientations``.

    ``leaves`` holds per leaf (k,) its box ``lower``, ``upper`` (k, 3), ``class`` and, for an
    ``out`` or ``witnessed`` leaf, the pose that proves it (``witness`` (k, 6): C, then the
    set's parameters q of R). ``volumes``: ``box``, one per leaf class, and ``free_upper``
    (what is not proved out: free, witnessed and undecided). ``pieces`` are the connected
    pieces of the free leaves, largest first.
    """

    orientations: object
    box: tuple
    resolution: float
    angle_resolution: float
    leaves: dict
    volumes: dict
    pieces: tuple
    evaluations: int
    seconds: float

    def place(self, point):
        """Return what the leaf of ``point`` is (a leaf class or 'outside the box')."""
        leaf = self.leaf_at(point)
        return 'outside the box' if leaf is None else TotalLeaf(self.leaves['class'][leaf]).label

    def witness_pose(self, leaf):
        """Return (C (3,), R (3, 3)): the pose that proves an out or witnessed leaf."""
        row = self.leaves['witness'][leaf]
        return row[:3].copy(), self.orientations.rotation(row[3:])


def analyse_total_workspace(robot, orientations, box=None, resolution=None,
                            angle_resolution=None):
    """
    Return the TotalWorkspace of ``robot`` over ``orientations`` (an OrientationSet).

    ``box`` (x0, y0, z0, x1, y1, z1), by default ``octree.default_box`` at the orientation of
    the set's centre (a position free for the set is within the lengths there); ``resolution``
    the longest edge of C below which a box is not split (default POSITION_FRACTION of the
    robot's scale), ``angle_resolution`` the angle bound (radians) below which a box of
    parameters is not (default ANGLE_FRACTION of the set's spread). Raise InputError for a
    bad box or resolution.
    """
    started = time.perf_counter()
    centre = orientations.rotation(0.5 * (orientations.lower + orientations.upper))
    lower, upper = checked_box(robot, centre, box)
    resolution = checked_positive('resolution', resolution, robot.scale * POSITION_FRACTION)
    angle_resolution = checked_positive('angle_resolution', angle_resolution,
                                        orientations.spread * ANGLE_FRACTION, True)
    levels = subdivision_levels(lower, upper, resolution)
    evaluator = PoseEvaluator(robot)
    report = evaluator.evaluate(lower, centre)
    root = np.concatenate([orientations.lower, orientations.upper])[None, :]
    sizes = {'leaves': 1 << 16, 'pool': 1 << 14, 'work': 1 << 12}
    while True:
        keys = np.zeros((sizes['leaves'], 4), dtype=np.int64)
        classes = np.zeros(sizes['leaves'], dtype=np.int8)
        witnesses = np.zeros((sizes['leaves'], 6))
        count, evaluations = _classify_into(
            evaluator.floats, evaluator.ints, report.values, report.verdicts,
            orientations.kind, orientations.base.ravel().copy(), orientations.tilt, root, lower,
            upper - lower, levels, angle_resolution, robot.min_lengths, robot.max_lengths,
            keys, classes, witnesses, np.zeros((sizes['pool'], 6)),
            np.zeros((sizes['work'], 6)))
        if count >= 0:
            break
        grown = {FULL_LEAVES: 'leaves', FULL_POOL: 'pool', FULL_WORK: 'work'}[count]
        if grown == 'leaves' and sizes['leaves'] >= MAX_LEAVES:
            raise InputError('resolution', f'more than {MAX_LEAVES} leaves: use a coarser one')
        sizes[grown] *= 4
    leaves = leaf_table(keys[:count], lower, upper, levels,
                        {'class': classes[:count], 'witness': witnesses[:count]})
    volume = np.prod(leaves['upper'] - leaves['lower'], axis=1)
    volumes = {'box': float(np.prod(upper - lower))}
    volumes.update({leaf.label: float(volume[leaves['class'] == leaf].sum())
                    for leaf in TotalLeaf})
    volumes['free_upper'] = volumes['free'] + volumes['witnessed'] + volumes['undecided']
    return TotalWorkspace(orientations, (*lower, *upper), resolution, angle_resolution, leaves,
                          volumes, _pieces(leaves, volume), int(evaluations),
                          time.perf_counter() - started)


def _pieces(leaves, volume):
    """Return the connected pieces of the free leaves: joined where they share a face."""
    free = np.flatnonzero(leaves['class'] == _FREE)
    if free.size == 0:
        return ()
    step = leaves['span'] / (1 << leaves['levels']) / 4.0
    low, high = leaves['lower'][free], leaves['upper'][free]
    middle = 0.5 * (low + high)
    probes, owners = [], []
    for axis in range(3):
        for face, offset in ((low, -step[axis]), (high, step[axis])):
            point = middle.copy()
            point[:, axis] = face[:, axis] + offset
            probes.append(point)
            owners.append(free)
    found = leaves_of(leaves, np.concatenate(probes))
    owners = np.concatenate(owners)
    joined = (found >= 0) & (leaves['class'][np.maximum(found, 0)] == _FREE)
    label = components(len(leaves['class']), np.column_stack([owners, found])[joined])
    roots, members = np.unique(label[free], return_inverse=True)
    totals = np.bincount(members, weights=volume[free])
    pieces = []
    for index in np.argsort(-totals, kind='stable'):
        rows = free[members == index]
        largest = rows[np.argmax(volume[rows])]
        pieces.append(Piece(float(totals[index]),
                            (*leaves['lower'][rows].min(axis=0),
                             *leaves['upper'][rows].max(axis=0)),
                            tuple(0.5 * (leaves['lower'][largest] + leaves['upper'][largest])),
                            rows))
    return tuple(pieces)


@kernel
def _classify_into(floats, ints, values, verdicts, kind, base, tilt, roots, lower, span, levels,
                   angle_resolution, min_lengths, max_lengths, keys, classes, witnesses, pool,
                   work):
    """
    Subdivide the box ``lower + [0, span]`` of C depth first; return (leaves, evaluations).

    Writes each leaf's (level, i, j, k) into ``keys``, its class code, and for an out or
    witnessed leaf its proving pose into ``witnesses``. ``pool`` holds, for each box on the
    stack, the boxes of parameters (lower, upper (6,)) that its parent left unproved;
    ``work`` those of the box being classified. A negative count names the array that is
    too small (FULL_LEAVES, FULL_POOL, FULL_WORK).
    """
    n, p, b = ints_table(ints, SIZES)
    anchors = floats_table(floats, ints, ANCHORS).reshape((n, 3))
    attachments = floats_table(floats, ints, ATTACHMENTS).reshape((n, 3))
    limits = floats_table(floats, ints, ITEM_LIMITS)
    anchored = ints_table(ints, ITEM_ANCHORED)
    allowance = floats_table(floats, ints, CONSTANTS)[ALLOWANCE]
    fields = ints_table(ints, POSE_FIELDS)
    position, rotation = field(values, fields, POSITION), field(values, fields, ROTATION)
    distances = field(values, fields, PAIR_DISTANCES)
    entries = n + p + b * n
    room, levers = np.empty(entries), np.empty(entries)
    violated = np.empty(entries, dtype=np.bool_)
    q, box, proof, centres = np.empty(3), np.empty(6), np.empty(6), np.empty((n, 3))
    if len(roots) > len(pool):
        return FULL_POOL, 0
    pool[:len(roots)] = roots
    # Rows: level, i, j, k of a box of C, and the range of ``pool`` its parent left to it.
    stack = np.zeros((7 * levels + 8, 6), dtype=np.int64)
    stack[0, 5] = len(roots)
    top, count, evaluations = 1, 0, 0
    low, size, middle = np.zeros(3), np.zeros(3), np.zeros(3)
    while top > 0:
        top -= 1
        level, i, j, k = stack[top, 0], stack[top, 1], stack[top, 2], stack[top, 3]
        start, end = stack[top, 4], stack[top, 5]
        for axis in range(3):
            size[axis] = span[axis] / (1 << level)
            low[axis] = lower[axis] + stack[top, 1 + axis] * size[axis]
            middle[axis] = low[axis] + 0.5 * size[axis]
        h = 0.5 * math.sqrt(size[0] * size[0] + size[1] * size[1] + size[2] * size[2])
        reach = 0.0
        for w in range(n):
            reach = max(reach, math.sqrt(attachments[w, 0] ** 2 + attachments[w, 1] ** 2
                                         + attachments[w, 2] ** 2),
                        math.sqrt((anchors[w, 0] - middle[0]) ** 2
                                  + (anchors[w, 1] - middle[1]) ** 2
                                  + (anchors[w, 2] - middle[2]) ** 2))
        # What this box leaves to its children goes after its own range: every box deeper on
        # the stack is done with what lay there.
        kept = end
        left = end - start
        if left > len(work):
            return FULL_WORK, evaluations
        work[:left] = pool[start:end]
        code = _FREE
        while left > 0:
            left -= 1
            box[:] = work[left]
            angle = representative_into(kind, tilt, box[:3], box[3:], q)
            if angle < 0.0:
                continue
            set_rotation_into(kind, base, q, rotation)
            position[:] = middle
            s = chord(angle)
            # A body margin beyond any wire's bound is left as that bound (``evaluate_into``).
            evaluate_into(floats, ints, values, verdicts, h + s * (reach + h))
            evaluations += 1
            if margin_levers_into(floats, ints, values, room, levers, violated):
                code = _WITNESSED
                for w in range(n):
                    for axis in range(3):
                        centres[w, axis] = anchors[w, axis] - (
                            rotation[3 * axis] * attachments[w, 0]
                            + rotation[3 * axis + 1] * attachments[w, 1]
                            + rotation[3 * axis + 2] * attachments[w, 2])
                if lengths_on_box(centres, min_lengths, max_lengths, low, size, allowance) == -1:
                    code = _OUT
                for pair in range(p):
                    if proved_touching(distances[pair] + h, limits[n + pair], allowance):
                        code = _OUT
                proof[:3], proof[3:] = middle, q
                # The box of parameters and those not yet looked at go to the children.
                if kept + left + 1 > len(pool):
                    return FULL_POOL, evaluations
                pool[kept:kept + left + 1] = work[:left + 1]
                kept += left + 1
                break
            failing = -1
            for m in range(entries):
                if room[m] <= displacement(h, s, levers[m], anchored[m]):
                    failing = m
                    break
            if failing < 0:
                continue
            # Turning less helps where the turn's part of the bound is the larger, or where
            # the box of C is at its resolution and its own part alone leaves room.
            if angle > angle_resolution and (s * levers[failing] >= h or (
                    level == levels and room[failing] > h)):
                if left + 2 > len(work):
                    return FULL_WORK, evaluations
                widest = np.argmax(box[3:] - box[:3])
                half = 0.5 * (box[widest] + box[3 + widest])
                work[left] = box
                work[left, 3 + widest] = half
                work[left + 1] = box
                work[left + 1, widest] = half
                left += 2
                continue
            if kept + 1 > len(pool):
                return FULL_POOL, evaluations
            pool[kept] = box
            kept += 1
        if code == _FREE and kept > end:
            code = _UNDECIDED
        if code != _OUT and code != _FREE and level < levels:
            first = top
            top = push_children(stack, top, level, i, j, k, end)
            stack[first:top, 5] = kept
            continue
        if count == len(classes):
            return FULL_LEAVES, evaluations
        keys[count, 0], keys[count, 1], keys[count, 2], keys[count, 3] = level, i, j, k
        classes[count] = code
        if code != _FREE and code != _UNDECIDED:
            witnesses[count] = proof
        count += 1
    return count, evaluations
