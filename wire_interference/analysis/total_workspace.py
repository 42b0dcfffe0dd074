"""
The total orientation workspace, certified: positions of C free for every orientation of a set.

Over a set of orientations (``orientation_sets``) the lengths' limits, the wires' contacts
and the bodies' regions sweep volumes. A position C belongs to the set's workspace when every
orientation of the set is free there. A box B of C is split in eight, and the set's box of
parameters in two along its widest side, and each margin item of ``analysis.margins`` is
proved clear on B for a box Q of parameters, or bounded: at B's centre C0 and Q's
representative R* (``orientation_sets.representative_into``, its angle bound's chord s) the
pose is evaluated, and over B x Q

- every item moves by at most ``margins.displacement(h, s, lever, ...)`` (h the half diagonal
  of B): an item whose margin exceeds it is proved clear on B x Q (``margins.proved_clear``);
- otherwise the part of B where the item may fail is bounded by closed forms, the item's
  *cut*, whose volume the leaf cannot count: for a length, the shell of its limit sphere
  centred at ``A_i - R* b_i``, thickened by the centre's motion toward the box (at most
  ``s |b_i|``, and to first order by the box of parameters' turn axes,
  ``orientation_sets.turn_axes_into``); for a pair, its
  contact slab (``workspace``: ``|n . (C - apex)|`` above ``(contact + allowance) l_i l_j``
  proves it clear) about the plane P of R*, thickened by the mixed product's motion: with
  e = R* (b_j - b_i), n = d x e, b = R* b_i, w0 = C0 - apex* and R = D R*, D a turn by a
  about the unit axis k, Dx - x = sin a k x x + (1 - cos a) k x (k x x); the mixed product
  moves by ``(De - e) . ((C - apex(R)) x d) + n . (Db - b)``, whose part in sin a is
  ``k . g0`` with g0 = e x (w0 x d) + b x n, but for the motion of C - apex(R) (at most
  m = |d| (h + s |b_i|) across d). With sin a <= s and 1 - cos a = s^2 / 2: at most
  ``s (|g0| + |e| m) + s^2 / 2 (|e| (|w0 x d| + m) + |n| |b_i|)``, where ``k . g0 sin a``
  is bounded by the turn axes u_k d_k and their remainder instead of s |g0| when that is
  the less (``sum_k |g0 . u_k| d_k``: the first-order range itself), unless the box lies
  beside the swept region, beyond one of its borders in P for every turn
  (``wires.pair.clear_of_region``: then there is no cut); for a body whose region is a
  tangent cone, the side of one of its facets' planes, thickened by the anchor's motion seen
  from the platform, ``s (|A_i - C0| + h)`` (an obstacle's: ``s |b_i|``).

A pair's or a body's cut is also bounded on halves of the box of parameters, each thinner;
at the finest level of C it is the union of its halves' cuts: a pair's slabs, and a body's
sides of one facet's planes, each seen along the normal n_0 of the whole box's, with
``n_0 . (C - C0)`` within ``|n - n_0| . h_B`` (h_B the box's half edges) of its own
(``_swept_cut``). A point of B outside every cut of every box of parameters is free for
every orientation: the leaf is proved free on its volume less the cuts' (``credit``). A box
stops splitting when its cuts take at most CUT_SHARE of it, or at the resolutions. Its
classes:

- ``free``: no cut; ``partly_free``: free but for the cuts' volume;
- ``out``: for every C of the box one orientation of the set, R*, is not free: a length is
  outside its limits on the whole box (``margins.lengths_on_box``), a pair's wire distance
  at C0 is below contact by more than h (1-Lipschitz in C at fixed R), or a wire's free end
  is inside a body's region on the whole box, where that region is a tangent cone (below
  each of its facets' planes at the box's corners: ``_in_body_region``);
- ``witnessed``: partly out: its centre C0 is not free at R* (the pose is its witness);
- ``undecided``: nothing proved at the resolutions.

A box of parameters proved for a box of C holds for its parts: the children of a box check
only those its own checks left. The free leaves joined across faces are the parts of the
certified set; every leaf but an out one may hold free points, and the groups they make are
proved apart (``octree.grouped_parts``: cells and fragments).
"""

from dataclasses import dataclass
import math
import time
from typing import NamedTuple

import numpy as np

from wire_interference.analysis.evaluation import (ALLOWANCE, ANCHORS, ATTACHMENTS,
                                                   CONE_NORMALS, CONSTANTS, DIAMETER,
                                                   evaluate_into, ITEM_ANCHORED, ITEM_LIMITS,
                                                   MAX_LENGTHS, MIN_LENGTHS, PAIR_DISTANCES,
                                                   PAIRS, PLATFORM_FRAME, POSE_FIELDS,
                                                   PoseEvaluator, POSITION, RANGES, ROTATION,
                                                   ROW_FRAMES, ROW_OFFSETS, ROW_WIDTH, SIZES)
from wire_interference.analysis.margins import (chord, displacement, lengths_on_box,
                                                proved_touching)
from wire_interference.analysis.octree import (box_of, Cell, checked_box, checked_positive,
                                               faces_into, FaceTables, grouped_parts,
                                               half_volume, leaf_table, LeafTree, MAX_LEAVES,
                                               plane_range, push_children,
                                               subdivision_levels)
from wire_interference.analysis.orientation_sets import (margin_levers_into,
                                                         representative_into,
                                                         set_rotation_into, turn_axes_into)
from wire_interference.analysis.states import Labelled
from wire_interference.bodies.interference import CONES
from wire_interference.errors import InputError
from wire_interference.geometry.jit import floats_table, ints_table, kernel, rows
from wire_interference.geometry.layout import field
from wire_interference.geometry.vectors import cross, scaled, turned_bound
from wire_interference.wires.pair import clear_of_region

#: Default resolutions: of positions, as a fraction of the robot's scale, and of angles, as a
#: fraction of the set's spread.
POSITION_FRACTION = 1.0 / 64.0
ANGLE_FRACTION = 1.0 / 8.0
#: A box whose cuts take at most this share of its volume is a leaf: what its children would
#: prove more is at most that.
CUT_SHARE = 1.0 / 128.0
#: How many halvings of a box of parameters a pair's or a body's cut may take on its own.
REGION_DEPTH = 9


class TotalLeaf(Labelled):
    """What a leaf of the total orientation workspace is proved to be (module documentation)."""

    FREE = 0
    OUT = 1
    WITNESSED = 2
    UNDECIDED = 3
    PARTLY_FREE = 4


#: The classes as the kernels' codes.
_FREE, _OUT, _WITNESSED, _UNDECIDED, _PARTLY_FREE = (int(leaf) for leaf in TotalLeaf)
#: What the kernel returns when one of its arrays is too small, by array.
FULL_LEAVES, FULL_POOL, FULL_WORK = -1, -2, -3


class SetTables(NamedTuple):
    """
    What the subdivision kernel reads: the evaluator's pack, a scratch pose, the set, the box.

    The set is of ``kind`` (``orientation_sets``), with R0 ``base`` (9,) and its ``tilt``;
    the root box of C is ``lower + [0, span]``, split at most ``levels`` times, a box of
    parameters at most to ``angle_resolution``.
    """

    floats: np.ndarray
    ints: np.ndarray
    values: np.ndarray
    verdicts: np.ndarray
    kind: int
    base: np.ndarray
    tilt: float
    lower: np.ndarray
    span: np.ndarray
    levels: int
    angle_resolution: float


class SetColumns(NamedTuple):
    """
    What the subdivision kernel writes, a row per leaf, and its working arrays.

    Per leaf: (level, i, j, k) ``keys`` (k, 4), its class code, the pose that proves an out
    or witnessed leaf (``witnesses`` (k, 6): C, then the parameters of R) and its proved free
    volume (``credit``). ``pool`` and ``work`` hold boxes of parameters (lower, upper (6,)):
    those each box on ``stack`` left to its children, those of the box being classified;
    ``state`` (3,) int64 is where the kernel stopped (stack top, leaves, evaluations), so
    that a call that ran out of room resumes from there.
    """

    keys: np.ndarray
    classes: np.ndarray
    witnesses: np.ndarray
    credit: np.ndarray
    pool: np.ndarray
    work: np.ndarray
    stack: np.ndarray
    state: np.ndarray


@dataclass(frozen=True, eq=False)
class TotalWorkspace(LeafTree):
    """
    The certified total orientation workspace of a robot over ``orientations``.

    ``leaves`` holds per leaf (k,) its box ``lower``, ``upper`` (k, 3), ``class``, its proved
    free volume ``credit`` and, for an ``out`` or ``witnessed`` leaf, the pose that proves it
    (``witness`` (k, 6): C, then the set's parameters q of R). ``volumes``: ``box``, one per
    leaf class, ``free`` (what is proved free), ``free_upper`` (what is not proved out),
    ``undecided`` and ``fragments``. ``cells`` and ``fragments`` (``octree.Cell``) are the
    connected parts of the free leaves, largest first, a cell being the largest of its group
    (module documentation); a part's pieces are leaves.
    """

    orientations: object
    box: tuple
    resolution: float
    angle_resolution: float
    leaves: dict
    volumes: dict
    cells: tuple
    fragments: tuple
    evaluations: int
    seconds: float
    pieces: dict
    #: Whether the box holds every position within the lengths (the default box).
    whole: bool = False

    @property
    def path_rotation(self):
        """Return the orientation of a motion in the analysis: the set's centre's."""
        return self.orientations.rotation(0.5 * (self.orientations.lower
                                                 + self.orientations.upper))

    def piece_at(self, point):
        """Return the index of the piece (a leaf not out) that holds ``point``, or None."""
        leaf = self.leaf_at(point)
        if leaf is None or self.leaves['class'][leaf] == _OUT:
            return None
        return int(self.pieces['first'][leaf])

    def proved_not_free(self, point):
        """Return whether ``point`` lies in a leaf proved not free for an orientation."""
        leaf = self.leaf_at(point)
        if leaf is None:
            return self.whole  # beyond the default box no length is within its limits
        return self.leaves['class'][leaf] == _OUT

    def piece_point(self, piece):
        """Return the point a witness path crosses a piece by (``witness_path``): its centre."""
        leaf = self.pieces['leaf'][piece]
        return 0.5 * (self.leaves['lower'][leaf] + self.leaves['upper'][leaf])

    def place(self, point):
        """Return what ``point`` is: ``cell k``, ``fragment k``, its leaf's class, or outside."""
        leaf = self.leaf_at(point)
        if leaf is None:
            return 'outside the box'
        if self.pieces['cell'][leaf] >= 0:
            return f'cell {self.pieces["cell"][leaf]}'
        if self.pieces['fragment'][leaf] >= 0:
            return f'fragment {self.pieces["fragment"][leaf]} (not proved separate)'
        return TotalLeaf(self.leaves['class'][leaf]).label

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
    tables = SetTables(evaluator.floats, evaluator.ints, report.values, report.verdicts,
                       orientations.kind, orientations.base.ravel().copy(), orientations.tilt,
                       lower, upper - lower, levels, angle_resolution)
    columns = _classified(tables, np.concatenate([orientations.lower, orientations.upper]))
    count = int(columns.state[1])
    leaves = leaf_table(columns.keys[:count], lower, upper, levels,
                        {'class': columns.classes[:count], 'witness': columns.witnesses[:count],
                         'credit': columns.credit[:count]})
    volume = np.prod(leaves['upper'] - leaves['lower'], axis=1)
    volumes = {'box': float(np.prod(upper - lower))}
    volumes.update({leaf.label: float(volume[leaves['class'] == leaf].sum())
                    for leaf in TotalLeaf})
    volumes['free'] = float(leaves['credit'].sum())
    unproved = np.isin(leaves['class'], (_PARTLY_FREE, _UNDECIDED))
    volumes['undecided'] = float((volume - leaves['credit'])[unproved].sum())
    volumes['free_upper'] = volumes['free'] + volumes['undecided'] + volumes['witnessed']
    pieces = _pieces(leaves, volume)
    cells, fragments = _cells(leaves, pieces)
    volumes['fragments'] = float(sum(fragment.volume for fragment in fragments))
    return TotalWorkspace(orientations, (*lower, *upper), resolution, angle_resolution, leaves,
                          volumes, cells, fragments, int(columns.state[2]),
                          time.perf_counter() - started, pieces, box is None)


def _classified(tables, root):
    """Run the subdivision kernel, growing its arrays and resuming until every leaf fits."""
    sizes = {'leaves': 1 << 16, 'pool': 1 << 14, 'work': 1 << 12}
    columns = SetColumns(np.zeros((sizes['leaves'], 4), dtype=np.int64),
                         np.zeros(sizes['leaves'], dtype=np.int8),
                         np.zeros((sizes['leaves'], 6)), np.zeros(sizes['leaves']),
                         np.zeros((sizes['pool'], 6)), np.zeros((sizes['work'], 6)),
                         np.zeros((7 * tables.levels + 8, 6), dtype=np.int64),
                         np.zeros(3, dtype=np.int64))
    columns.pool[0] = root
    columns.stack[0, 5] = 1
    columns.state[0] = 1
    while True:
        status = _classify_into(tables, columns)
        if status >= 0:
            return columns
        grown = {FULL_LEAVES: ('keys', 'classes', 'witnesses', 'credit'), FULL_POOL: ('pool',),
                 FULL_WORK: ('work',)}[status]
        if grown[0] == 'keys' and len(columns.keys) >= MAX_LEAVES:
            raise InputError('resolution', f'more than {MAX_LEAVES} leaves: use a coarser one')
        columns = columns._replace(**{name: _grown(getattr(columns, name)) for name in grown})


def _grown(array):
    """Return ``array`` four times as long, its rows kept."""
    bigger = np.zeros((4 * len(array),) + array.shape[1:], dtype=array.dtype)
    bigger[:len(array)] = array
    return bigger


def _pieces(leaves, volume):
    """
    Return the pieces of the leaves and the faces that join them: a piece per leaf not out.

    A free leaf's piece is known (proved free); the others may hold free points: every two
    pieces that share a face of positive area may meet (``octree.faces_into``).
    """
    classes = leaves['class']
    counts = (classes != _OUT).astype(np.int64)
    first = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64)
    total = int(counts.sum())
    leaf = np.flatnonzero(counts)
    capacity = 8 * max(total, 1)
    while True:
        faces = FaceTables(leaves['key'], leaves['packed'], leaves['lower'], leaves['upper'],
                           first, counts, np.zeros(total, dtype=np.int64), np.zeros((total, 4)),
                           np.zeros(total), np.zeros((capacity, 2), dtype=np.int64),
                           np.zeros((capacity, 3)), np.zeros(capacity, dtype=np.bool_))
        count = faces_into(faces)
        if count >= 0:
            break
        capacity *= 2
    return {'leaf': leaf, 'known': classes[leaf] == _FREE, 'volume': leaves['credit'][leaf],
            'upper': volume[leaf], 'ends': faces.ends[:count], 'vias': faces.vias[:count],
            'sure': faces.sure[:count], 'first': first}


def _cells(leaves, pieces):
    """
    Return (cells, fragments): the parts of the free leaves (``octree.grouped_parts``).

    Writes each leaf's ``cell`` and ``fragment`` (their indices, -1 where none) into
    ``pieces``, by leaf.
    """
    known, ends = pieces['known'], pieces['ends']
    sure = known[ends[:, 0]] & known[ends[:, 1]] if len(ends) else np.zeros(0, dtype=bool)
    part, group, cells, fragments = grouped_parts(known, pieces['volume'], ends[sure], ends)
    pieces['part'], pieces['group'] = part, group
    pieces['sure'] = sure
    group_volume = np.bincount(group, weights=pieces['upper'], minlength=len(part))
    results = []
    for name, listed in (('cell', cells), ('fragment', fragments)):
        index = np.full(len(leaves['class']), -1, dtype=np.int64)
        found = []
        for number, (root, g) in enumerate(listed):
            members = np.flatnonzero(part == root)
            boxes = pieces['leaf'][members]
            index[boxes] = number
            largest = boxes[np.argmax(pieces['volume'][members])]
            found.append(Cell(float(pieces['volume'][members].sum()), float(group_volume[g]),
                              (*leaves['lower'][boxes].min(axis=0),
                               *leaves['upper'][boxes].max(axis=0)),
                              tuple(0.5 * (leaves['lower'][largest] + leaves['upper'][largest])),
                              boxes))
        pieces[name] = index
        results.append(tuple(found))
    return tuple(results)


@kernel
def _classify_into(t, c):
    """
    Subdivide the root box of C depth first, from where ``c.state`` says; return 0, or FULL_*.

    Writes each leaf's row of ``c`` (SetColumns). ``pool`` holds, for each box on the stack,
    the boxes of parameters that its parent left to it; ``work`` those of the box being
    classified. When an array is too small the box being classified goes back on the stack
    and the kernel returns which array (FULL_LEAVES, FULL_POOL, FULL_WORK): the caller grows
    it and calls again.
    """
    n, p, b = ints_table(t.ints, SIZES)
    anchors = rows(floats_table(t.floats, t.ints, ANCHORS), 3)
    attachments = rows(floats_table(t.floats, t.ints, ATTACHMENTS), 3)
    min_lengths = floats_table(t.floats, t.ints, MIN_LENGTHS)
    max_lengths = floats_table(t.floats, t.ints, MAX_LENGTHS)
    limits = floats_table(t.floats, t.ints, ITEM_LIMITS)
    anchored = ints_table(t.ints, ITEM_ANCHORED)
    allowance = floats_table(t.floats, t.ints, CONSTANTS)[ALLOWANCE]
    fields = ints_table(t.ints, POSE_FIELDS)
    values = t.values
    position, rotation = field(values, fields, POSITION), field(values, fields, ROTATION)
    distances = field(values, fields, PAIR_DISTANCES)
    entries = n + p + b * n
    room, levers = np.empty(entries), np.empty(entries)
    violated = np.empty(entries, dtype=np.bool_)
    q, box, proof, centres = np.empty(3), np.empty(6), np.empty(6), np.empty((n, 3))
    axes = np.empty((3, 3))  # the turn axes of the box of parameters at hand
    stack, pool, work = c.stack, c.pool, c.work
    top, count, evaluations = c.state[0], c.state[1], c.state[2]
    low, size, middle = np.zeros(3), np.zeros(3), np.zeros(3)
    while top > 0:
        top -= 1
        level, i, j, k = box_of(stack, top, t.lower, t.span, low, size)
        start, end = stack[top, 4], stack[top, 5]
        for axis in range(3):
            middle[axis] = low[axis] + 0.5 * size[axis]
        volume = size[0] * size[1] * size[2]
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
        kept, needed = end, 0
        left = end - start
        if left > len(work):
            c.state[0], c.state[1], c.state[2] = top + 1, count, evaluations
            return FULL_WORK
        work[:left] = pool[start:end]
        code, cut, cut_found = _FREE, 0.0, False
        full = False
        while left > 0:
            left -= 1
            box[:] = work[left]
            angle = representative_into(t.kind, t.tilt, box[:3], box[3:], q)
            if angle < 0.0:
                continue
            set_rotation_into(t.kind, t.base, q, rotation)
            position[:] = middle
            s = chord(angle)
            # A body margin beyond any wire's bound is left as that bound (``evaluate_into``).
            evaluate_into(t.floats, t.ints, values, t.verdicts, h + s * (reach + h))
            evaluations += 1
            if margin_levers_into(t.floats, t.ints, values, room, levers, violated):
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
                for m in range(b * n):
                    if _in_body_region(t, m, low, size, rotation):
                        code = _OUT
                proof[:3], proof[3:] = middle, q
                # The box of parameters and those not yet looked at go to the children.
                if kept + left + 1 > len(pool):
                    full = True
                    break
                pool[kept:kept + left + 1] = work[:left + 1]
                kept += left + 1
                needed += 1
                break
            loss, turning, found = 0.0, -1.0, False
            remainder = turn_axes_into(t.kind, t.base, box[:3], box[3:], q, rotation, axes)
            for m in range(entries):
                if room[m] > displacement(h, s, levers[m], anchored[m]):
                    continue
                lost = _cut_volume(t, m, low, size, middle, h, s, rotation, axes, remainder,
                                   volume, box, level == t.levels)
                if lost >= 0.0:  # a cut, of a volume that may round to 0
                    loss += lost
                    found = True
                    if not _has_cut(t, m):
                        turning = max(turning, levers[m])
            if not found:
                continue
            # The cuts are what remains: few enough, or nothing finer to try, they are kept.
            # A cut is swept over the whole box of parameters, as the truth's boundaries are;
            # the turns are halved only for an item that has no cut, where they tell more.
            if loss <= CUT_SHARE * volume or (level == t.levels and (
                    angle <= t.angle_resolution or s * turning < h)):
                cut += loss
                cut_found = True
                if kept + 1 > len(pool):
                    full = True
                    break
                pool[kept] = box  # the children look at it again, if there are children
                kept += 1
                continue
            # Turning less helps where the turn's part of the bound is the larger, or where
            # the box of C is at its resolution.
            if angle > t.angle_resolution and turning >= 0.0 and (
                    s * turning >= h or level == t.levels):
                if left + 2 > len(work):
                    c.state[0], c.state[1], c.state[2] = top + 1, count, evaluations
                    return FULL_WORK
                widest = np.argmax(box[3:] - box[:3])
                half = 0.5 * (box[widest] + box[3 + widest])
                work[left] = box
                work[left, 3 + widest] = half
                work[left + 1] = box
                work[left + 1, widest] = half
                left += 2
                continue
            if kept + 1 > len(pool):
                full = True
                break
            pool[kept] = box
            kept += 1
            needed += 1
        if full:
            c.state[0], c.state[1], c.state[2] = top + 1, count, evaluations
            return FULL_POOL
        if code != _OUT and needed > 0 and level < t.levels:
            first = top
            top = push_children(stack, top, level, i, j, k, end)
            stack[first:top, 5] = kept
            continue
        if count == len(c.classes):
            c.state[0], c.state[1], c.state[2] = top + 1, count, evaluations
            return FULL_LEAVES
        c.keys[count, 0], c.keys[count, 1], c.keys[count, 2], c.keys[count, 3] = level, i, j, k
        credit = 0.0
        if code == _FREE:
            credit = max(0.0, volume - cut) if needed == 0 else 0.0
            code = _FREE if not cut_found and needed == 0 else (
                _PARTLY_FREE if credit > 0.0 else _UNDECIDED)
        else:
            c.witnesses[count] = proof
        c.classes[count] = code
        c.credit[count] = credit
        count += 1
    c.state[0], c.state[1], c.state[2] = 0, count, evaluations
    return 0


@kernel(inline=True)
def _has_cut(t, m):
    """Return whether item m's unproved part is bounded by a cut: all but bodies without cones."""
    n, p, b = ints_table(t.ints, SIZES)
    if m < n + p:
        return True
    row, w = (m - n - p) // n, (m - n - p) % n
    ranges = rows(ints_table(t.ints, RANGES), 8)
    return ranges[row * n + w, CONES + 1] > ranges[row * n + w, CONES]


@kernel
def _cut_volume(t, m, low, size, middle, h, s, rotation, axes, remainder, volume, parameters,
                finest):
    """
    Return the volume of the box ``low + [0, size]`` that item m may not be proved clear on.

    Over the box of ``parameters`` (6,), whose representative is ``rotation`` (R*, row-major),
    chord ``s`` and turn ``axes`` and ``remainder`` (``orientation_sets.turn_axes_into``):
    the item's cut (module documentation), the whole box when it has none. A pair's and a
    body's cuts are looked at on the halves of the box of parameters too (``_swept_cut``;
    ``finest``: the box of C is at the finest level). Return -1 where the
    box lies wholly on the proved side of the cut's planes: whether there is a cut is decided
    by the planes (``octree.plane_range``), not by its volume, which may round to 0 where a
    plane just grazes a corner.
    """
    n, p, b = ints_table(t.ints, SIZES)
    if m < n:
        return _length_cut(t, m, low, size, middle, h, s, rotation, axes, remainder, volume)
    return _swept_cut(t, m, low, size, middle, h, volume, parameters, finest)


@kernel
def _swept_cut(t, m, low, size, middle, h, volume, parameters, finest):
    """
    Return the cut of pair or body item m on the box of C, over a box of parameters.

    Where the item's cut over the whole box of parameters is not empty, it is looked at on
    their halves along their widest side, and so on down to ``angle_resolution`` or
    REGION_DEPTH halvings: each half's cut is thinner (its turns are smaller), and for a
    body a different facet may clear each. No pose is evaluated for them. The cut is the sum
    of the halves' where one is left; on a box of C at the ``finest`` level, also the union
    of the halves' cuts, which counts once what neighbouring halves share: for a pair, of
    their slabs along the first one's normal (``_span``; a half whose slab lies within those
    found adds nothing and is not halved); for a body, per facet, of the sides of its planes
    along the whole box's plane (``_facet_bound``), the least of them. (A coarser box whose
    cut is large is split anyway.) At most the cut of the whole box of parameters; -1 where
    none is.
    """
    n, p, b = ints_table(t.ints, SIZES)
    q, turned, axes = np.empty(3), np.empty(9), np.empty((3, 3))
    slab, first = np.empty(5), np.empty(5)
    spans = np.empty((1 << REGION_DEPTH, 2))
    stack = np.empty((REGION_DEPTH + 2, 7))
    stack[0, :6] = parameters
    stack[0, 6] = 0
    facets = 0
    if m >= n + p:
        first_row, last_row, _ = _cone_rows(t, m - n - p)
        facets = max(0, last_row - first_row)
    planes, normals = np.empty((facets, 4)), np.empty((facets, 4))
    bounds, reached, own = np.empty(facets), np.empty(facets), np.empty(facets)
    joining = finest and m < n + p
    facing = finest and facets > 0
    top, lost, whole, found, count, reach = 1, 0.0, volume, False, 0, 0.0
    start, end = 0.0, 0.0
    while top > 0:
        top -= 1
        box = stack[top, :6].copy()
        depth = int(stack[top, 6])
        angle = representative_into(t.kind, t.tilt, box[:3], box[3:], q)
        if angle < 0.0:
            continue
        set_rotation_into(t.kind, t.base, q, turned)
        s = chord(angle)
        if m < n + p:
            remainder = turn_axes_into(t.kind, t.base, box[:3], box[3:], q, turned, axes)
            cut = _pair_cut(t, m - n, low, size, middle, h, s, turned, axes, remainder, volume,
                            slab)
        else:
            cut = _body_cut(t, m - n - p, low, size, middle, h, s, turned, volume, planes)
        if cut < 0.0:
            continue
        if depth == 0:
            whole = cut
            if joining:
                first[:] = slab
                for axis in range(3):
                    reach += abs(first[axis]) * 0.5 * size[axis]
            if facing:
                normals[:, :] = planes
                reached[:] = -math.inf
        # Whether this half adds nothing to the union of those found (then it is not halved).
        covered = False
        if joining:
            start, end = _span(slab, first, size, reach)
            covered = _covered(spans, count, start, end)
        elif facing:
            covered = True  # for every facet
            for f in range(facets):
                own[f] = _facet_bound(planes[f], normals[f], size, middle)
                covered = covered and own[f] <= reached[f]
            if depth == 0:
                bounds[:] = own
        if covered or depth == REGION_DEPTH or angle <= t.angle_resolution:
            lost += cut
            found = True
            if joining:
                if not covered:
                    count = _joined(spans, count, start, end)
                    if _covered(spans, count, -reach, reach):
                        return whole
            elif facing:
                held = True  # the union holds the whole box's cut for every facet
                for f in range(facets):
                    reached[f] = max(reached[f], own[f])
                    held = held and reached[f] >= bounds[f]
                if held:
                    return whole
            elif lost >= whole:
                return whole
            continue
        widest = np.argmax(box[3:] - box[:3])
        middle_q = 0.5 * (box[widest] + box[3 + widest])
        stack[top, :6] = box
        stack[top, 3 + widest] = middle_q
        stack[top, 6] = depth + 1
        stack[top + 1, :6] = box
        stack[top + 1, widest] = middle_q
        stack[top + 1, 6] = depth + 1
        top += 2
    if not found:
        return -1.0
    if joining:
        return min(whole, lost, _spans_volume(low, size, middle, first, spans, count))
    if facing:
        for f in range(facets):  # u_f <= reached_f
            lost = min(lost, volume - _beyond(low, size, middle, normals[f], reached[f]))
        return min(whole, max(0.0, lost))
    return lost


@kernel(inline=True)
def _facet_bound(plane, normal, size, middle):
    """
    Return the most of u = n_0 . (C - C0) where a half's facet plane does not prove C clear.

    ``plane`` (4,) as ``_body_cut`` writes it, > 0 proved, for the half; ``normal`` (3+,) n_0,
    the whole box's: ``plane(C) <= 0`` holds C to ``u <= sum_a |n_a - n_0a| size_a / 2 -
    plane(C0)``.
    """
    bound = -plane[3]
    for axis in range(3):
        bound += (abs(plane[axis] - normal[axis]) * 0.5 * size[axis]
                  - plane[axis] * middle[axis])
    return bound


@kernel(inline=True)
def _span(slab, first, size, reach):
    """
    Return the range (start, end) of u = n_0 . (C - C0) that a half's slab may hold C in.

    ``slab`` and ``first`` as ``_pair_cut`` writes them, for the half and for the whole box
    of parameters (n_0): with ``|n . (C - C0) + f0| <= thickness`` and
    ``|(n - n_0) . (C - C0)| <= sum_a |n_a - n_0a| size_a / 2``, u is within both of -f0;
    and within ``reach`` (the largest |u| on the box).
    """
    tilt = 0.0
    for axis in range(3):
        tilt += abs(slab[axis] - first[axis]) * 0.5 * size[axis]
    return (max(-reach, -slab[3] - slab[4] - tilt), min(reach, -slab[3] + slab[4] + tilt))


@kernel(inline=True)
def _covered(spans, count, start, end):
    """Return whether [start, end] lies within one of the joined ``spans[:count]``."""
    for index in range(count):
        if spans[index, 0] <= start and end <= spans[index, 1]:
            return True
    return False


@kernel(inline=True)
def _joined(spans, count, start, end):
    """
    Join [start, end] to ``spans[:count]`` (disjoint, in order); return their new count.

    ``spans`` has room for one more.
    """
    kept = 0
    for index in range(count):  # those wholly below or above stay, the others join it
        if spans[index, 1] < start or spans[index, 0] > end:
            spans[kept, 0], spans[kept, 1] = spans[index, 0], spans[index, 1]
            kept += 1
        else:
            start, end = min(start, spans[index, 0]), max(end, spans[index, 1])
    place = kept
    while place > 0 and spans[place - 1, 0] > start:
        spans[place, 0], spans[place, 1] = spans[place - 1, 0], spans[place - 1, 1]
        place -= 1
    spans[place, 0], spans[place, 1] = start, end
    return kept + 1


@kernel
def _spans_volume(low, size, middle, first, spans, count):
    """
    Return the volume of the box where u = n_0 . (C - C0) lies in one of ``spans[:count]``.

    n_0 is ``first[:3]``; each span is the part of the box between two planes of normal n_0.
    """
    total = 0.0
    for index in range(count):
        total += max(0.0, _beyond(low, size, middle, first, spans[index, 0])
                     - _beyond(low, size, middle, first, spans[index, 1]))
    return total


@kernel(inline=True)
def _beyond(low, size, middle, normal, level):
    """Return the volume of the box where ``normal[:3] . (C - C0) > level`` (C0 = ``middle``)."""
    plane = np.empty(4)
    plane[3] = -level
    for axis in range(3):
        plane[axis] = normal[axis]
        plane[3] -= normal[axis] * middle[axis]
    return half_volume(low, size, plane)


@kernel
def _length_cut(t, w, low, size, middle, h, s, rotation, axes, remainder, volume):
    """
    Return the part of the box a length may leave its limits on: its sphere shells' volume.

    The sphere's centre is c = A_w - R b_w, within ``s |b_w|`` of c* = A_w - R* b_w; with n
    the direction from c* to the box's centre and t the part of C - C0 across n (at most h),
    ``n . (C - c*) <= sqrt(r^2 - h^2)`` proves ``|C - c*| <= r`` and ``n . (C - c*) >= r``
    proves ``|C - c*| >= r``, each with r moved by the centre's motion and the allowance.
    Along n the centre moves by at most mu = ``min(s |b|, sum_k |g . axes[k]| + (remainder
    + s^2 / 2) |b|)``: n . (c - c*) = -n . (D - I) b* (b* = R* b_w), whose part in sin(a) is
    g . sin(a) k with g = b* x n (``orientation_sets.turn_axes_into``) and the rest at most
    (1 - cos a) |b|. So ``n . (C - c*) <= sqrt(r^2 - (h + s |b|)^2) - mu`` proves the
    maximum too, and ``n . (C - c*) >= r + mu`` the minimum; each plane is the nearer of
    the two. -1 where the whole box is proved so.
    """
    anchors = rows(floats_table(t.floats, t.ints, ANCHORS), 3)
    attachments = rows(floats_table(t.floats, t.ints, ATTACHMENTS), 3)
    shortest = floats_table(t.floats, t.ints, MIN_LENGTHS)[w]
    longest = floats_table(t.floats, t.ints, MAX_LENGTHS)[w]
    allowance = floats_table(t.floats, t.ints, CONSTANTS)[ALLOWANCE]
    reach_w = math.sqrt(attachments[w, 0] ** 2 + attachments[w, 1] ** 2
                        + attachments[w, 2] ** 2)
    motion = s * reach_w + allowance
    centre, toward, turned = np.empty(3), np.empty(3), np.empty(3)
    near, far, rho = 0.0, 0.0, 0.0
    for axis in range(3):
        turned[axis] = (rotation[3 * axis] * attachments[w, 0]
                        + rotation[3 * axis + 1] * attachments[w, 1]
                        + rotation[3 * axis + 2] * attachments[w, 2])
        centre[axis] = anchors[w, axis] - turned[axis]
        start, end = low[axis], low[axis] + size[axis]
        gap = start - centre[axis] if centre[axis] < start else (
            centre[axis] - end if centre[axis] > end else 0.0)
        reach = max(abs(centre[axis] - start), abs(centre[axis] - end))
        near += gap * gap
        far += reach * reach
        toward[axis] = middle[axis] - centre[axis]
        rho += toward[axis] ** 2
    near, far, rho = math.sqrt(near), math.sqrt(far), math.sqrt(rho)
    along = s * reach_w  # mu, with g = b* x n
    if rho > 0.0:
        along = min(along, turned_bound(scaled(cross(turned, toward), 1.0 / rho), s, axes,
                                        remainder) + 0.5 * s * s * reach_w)
    lost, found = 0.0, False
    if far + motion > longest:  # the maximum is not proved
        radius = longest - motion
        if near - motion > longest or rho <= h or radius <= h:
            return volume
        # Beyond s = sqrt(r^2 - h^2) along n: not proved within.
        offset = math.sqrt(radius * radius - h * h)
        across = h + s * reach_w
        if longest - allowance > across:
            offset = max(offset, math.sqrt((longest - allowance) ** 2 - across * across) - along)
        beyond = _offset_plane(toward, rho, centre, offset)
        if plane_range(low, size, beyond)[1] > 0.0:
            lost += half_volume(low, size, beyond)
            found = True
    if near - motion < shortest:  # the minimum is not proved
        if far + motion < shortest or rho <= h:
            return volume
        # Below s = r along n: not proved outside the minimum's sphere.
        below = _offset_plane(toward, rho, centre, shortest + along + allowance)
        for axis in range(4):
            below[axis] = -below[axis]
        if plane_range(low, size, below)[1] > 0.0:
            lost += half_volume(low, size, below)
            found = True
    return min(lost, volume) if found else -1.0


@kernel(inline=True)
def _offset_plane(toward, rho, centre, offset):
    """Return the plane ``n . (C - centre) - offset`` (> 0 beyond), n = toward / rho."""
    plane = np.empty(4)
    plane[3] = -offset
    for axis in range(3):
        plane[axis] = toward[axis] / rho
        plane[3] -= plane[axis] * centre[axis]
    return plane


@kernel
def _pair_cut(t, k, low, size, middle, h, s, rotation, axes, remainder, volume, slab):
    """
    Return the part of the box a pair may touch on: its contact slab, swept over the turns.

    The slab is ``|f| <= thickness + sweep`` with f(C) = n* . (C - apex*) of R*, n* = d x R*
    (b_j - b_i) and apex* = A_j - R* b_i (``workspace._wall_table``): over the turns f moves
    by at most the sweep (module documentation), its part in sin(a) by the box of
    parameters' turn ``axes`` (3, 3) and ``remainder`` (``orientation_sets.turn_axes_into``)
    where that is the less; the parts beyond are closed forms. -1 where the box lies beyond
    the slab or beside the swept region. Writes ``slab`` (5,): n*, f at the box's centre C0
    and the slab's half-thickness.
    """
    n = ints_table(t.ints, SIZES)[0]
    anchors = rows(floats_table(t.floats, t.ints, ANCHORS), 3)
    attachments = rows(floats_table(t.floats, t.ints, ATTACHMENTS), 3)
    max_lengths = floats_table(t.floats, t.ints, MAX_LENGTHS)
    constants = floats_table(t.floats, t.ints, CONSTANTS)
    limit = floats_table(t.floats, t.ints, ITEM_LIMITS)[n + k]
    pairs = rows(ints_table(t.ints, PAIRS), 2)
    i, j = pairs[k, 0], pairs[k, 1]
    d, e, apex, w0 = np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    for axis in range(3):
        d[axis] = anchors[j, axis] - anchors[i, axis]
        e[axis] = 0.0
        apex[axis] = anchors[j, axis]
        for other in range(3):
            e[axis] += rotation[3 * axis + other] * (attachments[j, other]
                                                     - attachments[i, other])
            apex[axis] -= rotation[3 * axis + other] * attachments[i, other]
        w0[axis] = middle[axis] - apex[axis]
    centre, reach, along, gap, height = 0.0, 0.0, 0.0, 0.0, 0.0
    for axis in range(3):
        first, second = (axis + 1) % 3, (axis + 2) % 3
        slab[axis] = d[first] * e[second] - d[second] * e[first]
        centre += slab[axis] * w0[axis]
        reach += abs(slab[axis]) * 0.5 * size[axis]
        along += d[axis] * d[axis]
        gap += e[axis] * e[axis]
        height += slab[axis] * slab[axis]
    lever, g0 = np.empty(3), np.empty(3)  # w0 x d
    for axis in range(3):
        first, second = (axis + 1) % 3, (axis + 2) % 3
        lever[axis] = w0[first] * d[second] - w0[second] * d[first]
    across = 0.0
    for axis in range(3):  # g0 = e x (w0 x d) + R* b_i x n, R* b_i = A_j - apex*
        first, second = (axis + 1) % 3, (axis + 2) % 3
        across += lever[axis] * lever[axis]
        g0[axis] = (e[first] * lever[second] - e[second] * lever[first]
                    + (anchors[j, first] - apex[first]) * slab[second]
                    - (anchors[j, second] - apex[second]) * slab[first])
    reach_i = math.sqrt(attachments[i, 0] ** 2 + attachments[i, 1] ** 2
                        + attachments[i, 2] ** 2)
    moved = math.sqrt(along) * (h + s * reach_i)  # of w x d beyond w0 x d, over B x Q
    sweep = (turned_bound(g0, s, axes, remainder) + s * math.sqrt(gap) * moved + 0.5 * s * s * (
        math.sqrt(gap) * (math.sqrt(across) + moved) + math.sqrt(height) * reach_i))
    thickness = ((limit + constants[DIAMETER] + constants[ALLOWANCE]) * max_lengths[i]
                 * max_lengths[j] + sweep)
    slab[3], slab[4] = centre, thickness
    if centre - reach > thickness or centre + reach < -thickness:
        return -1.0
    half = np.empty(3)
    for axis in range(3):
        half[axis] = 0.5 * size[axis]
    if clear_of_region(anchors[i], anchors[j], attachments[i], attachments[j], rotation, s,
                       axes, remainder, middle, half, h,
                       limit + constants[DIAMETER] + constants[ALLOWANCE], max_lengths[i],
                       max_lengths[j]):
        return -1.0
    # f(C) = n* . (C - C0) + f(C0): the box's part between -thickness and +thickness.
    return max(0.0, _beyond(low, size, middle, slab, -centre - thickness)
               - _beyond(low, size, middle, slab, thickness - centre))


@kernel
def _body_cut(t, m, low, size, middle, h, s, rotation, volume, planes):
    """
    Return the part of the box a wire may meet a body on: inside a swept facet of its cone.

    Body row m // n, wire m % n. Where the region is a tangent cone (its normals n_f at the
    apex: ``bodies.interference``), the wire's free end q is clear beyond any facet's plane,
    ``n_f . (q - apex) > contact + allowance``; over the turns that height moves by at most
    the free end's motion. The smallest part of the box not beyond one plane is the cut (-1
    where the whole box is beyond one); without a cone, the whole box. Writes each facet's
    plane (> 0 beyond) into ``planes`` (facets, 4) where there is a cut.
    """
    n, p = ints_table(t.ints, SIZES)[0], ints_table(t.ints, SIZES)[1]
    w = m % n
    anchors = rows(floats_table(t.floats, t.ints, ANCHORS), 3)
    attachments = rows(floats_table(t.floats, t.ints, ATTACHMENTS), 3)
    limit = floats_table(t.floats, t.ints, ITEM_LIMITS)[n + p + m]
    allowance = floats_table(t.floats, t.ints, CONSTANTS)[ALLOWANCE]
    first, last, platform = _cone_rows(t, m)
    if last <= first:
        return volume
    if platform:
        distance = math.sqrt((anchors[w, 0] - middle[0]) ** 2 + (anchors[w, 1] - middle[1]) ** 2
                             + (anchors[w, 2] - middle[2]) ** 2)
        motion = s * (distance + h)
    else:
        motion = s * math.sqrt(attachments[w, 0] ** 2 + attachments[w, 1] ** 2
                               + attachments[w, 2] ** 2)
    smallest = volume
    for f in range(first, last):
        plane = planes[f - first]
        _height_plane(t, w, f, platform, rotation, plane)
        plane[3] -= limit + allowance + motion
        if plane_range(low, size, plane)[0] > 0.0:
            return -1.0
        smallest = min(smallest, volume - half_volume(low, size, plane))
    return max(0.0, smallest)


@kernel
def _in_body_region(t, m, low, size, rotation):
    """
    Return whether body item m (row m // n, wire m % n) meets its body on the whole box at R.

    Where its region T is a tangent cone (``_body_cut``), T is exactly the intersection of
    its facets' half-spaces: the wire's free end below every facet's plane by more than the
    proof allowance at every corner of the box is inside T, judged interfering by the
    per-pose evaluation at every C of the box. Without a cone nothing is proved (False).
    """
    allowance = floats_table(t.floats, t.ints, CONSTANTS)[ALLOWANCE]
    first, last, platform = _cone_rows(t, m)
    if last <= first:
        return False
    plane = np.empty(4)
    for f in range(first, last):
        _height_plane(t, m % ints_table(t.ints, SIZES)[0], f, platform, rotation, plane)
        if not plane_range(low, size, plane)[1] < -allowance:
            return False
    return True


@kernel(inline=True)
def _cone_rows(t, m):
    """Return (first, last, platform): body item m's rows of the cone normals, its frame."""
    n = ints_table(t.ints, SIZES)[0]
    row, w = m // n, m % n
    offsets = rows(ints_table(t.ints, ROW_OFFSETS), ROW_WIDTH)
    ranges = rows(ints_table(t.ints, RANGES), 8)
    return (offsets[row, 4] + ranges[row * n + w, CONES],
            offsets[row, 4] + ranges[row * n + w, CONES + 1],
            ints_table(t.ints, ROW_FRAMES)[row] == PLATFORM_FRAME)


@kernel
def _height_plane(t, w, f, platform, rotation, plane):
    """
    Write into ``plane`` (4,) the height of wire w's free end q above cone facet f at R.

    A linear function of C at R (row-major (9,)): for the end-effector q = R^T (A - C) with
    the apex b, (R n) . (A - C) - n . b; for an obstacle q = C + R b with the apex A,
    n . (C + R b - A).
    """
    anchors = rows(floats_table(t.floats, t.ints, ANCHORS), 3)
    attachments = rows(floats_table(t.floats, t.ints, ATTACHMENTS), 3)
    normal = rows(floats_table(t.floats, t.ints, CONE_NORMALS), 3)[f]
    plane[3] = 0.0
    for axis in range(3):
        turned = (rotation[3 * axis] * normal[0] + rotation[3 * axis + 1] * normal[1]
                  + rotation[3 * axis + 2] * normal[2])
        carried = (rotation[3 * axis] * attachments[w, 0]
                   + rotation[3 * axis + 1] * attachments[w, 1]
                   + rotation[3 * axis + 2] * attachments[w, 2])
        if platform:
            plane[axis] = -turned
            plane[3] += turned * anchors[w, axis] - normal[axis] * attachments[w, axis]
        else:
            plane[axis] = normal[axis]
            plane[3] += normal[axis] * (carried - anchors[w, axis])
