"""
The constant-orientation workspace in 3-D, certified: the paper's question for a design.

At a fixed orientation R, a box of positions of C is split in eight until each leaf is
*proved* to be one of

- ``out``: some wire length outside its limits on the whole box. The distance from the
  sphere centre c_i = A_i - R b_i to a box is a closed form, and so is the distance to its
  farthest corner: both limits are decided exactly;
- ``body``: one wire meets one body (the end-effector or an obstacle) on the whole box. For
  a convex body that set of C is convex (§4: the tangent cone at the attachment, or the
  shadow of the obstacle seen from the anchor), the intersection of half-spaces
  (``bodies.sections.region_halfspaces``): the box is in it when every half-space holds at
  its eight corners. Non-convex bodies are never proved so;
- ``free``: every length within its limits and no wire in a body on the whole box: exact
  lengths as above, and for every body region either the body margin at the centre above
  the half diagonal h (the margins are 1-Lipschitz in C at a fixed orientation, as in
  ``path_check``) or one half-space of a convex region failing at the eight corners;

or it is ``undecided`` once its longest edge is at most ``resolution``. The volumes of such
a leaf are still bounded in closed form where one surface alone cuts it: a *length-border*
leaf (no wire in a body on the whole box, a length limit crossing it) or a *body-border*
leaf (wholly in a body region, a length limit crossing it: not free anywhere), by the
limit's sphere held between two planes (``_sphere_planes``; several limits: BORDER_LEVELS
more splits by the length tests alone); a leaf within the limits that one plane of the
body regions cuts, by its two sides. What is proved on a box holds on its parts: the
children of a length-border box, or of a box wholly in a body region, are decided by their
lengths alone where that is enough.

A leaf that one surface alone cuts need not be split down to ``resolution``: as a wall
splits a leaf, a *limit-split* leaf (a length-border box up to SPHERE_LEVELS above the
finest, one limit sphere crossing it, every pair clear) is cut by the sphere's inner plane
into a side proved within every limit and a rest whose volumes are bounded as its finest
parts' would be; a *region-split* leaf (within the limits, every pair clear, one plane of
one body region cutting it) into the side proved clear of the region and the side in it.
The proved side is a free piece like a split leaf's half.

Free leaves are then cut by the wire–wire walls: the interference regions of §3, two wedges
in the plane P of each pair, which the monitor widens into a contact slab (two wires within
contact touch: ``margins.PAIR_CONTACT``) and which cannot be crossed at this orientation
without two wires touching. For each pair the leaf is *clear* (its distance at the centre
proves it, the box lies beyond the slab, or it lies beside the region, beyond one of its
border lines by more than the contact needs: ``wires.pair.clear_of_region``) or *crossed*
(the box's section by P lies inside one wedge, by its vertices: the slab cuts the box into
two convex pieces). A free leaf is ``clear`` of every pair, ``split`` by exactly one wall
crossing it, or ``walls`` (not resolved at ``resolution``: a wall's edge, two walls, or a
parallel pair's rays).

With the tension analysis on (``tensions.capacity``), a box that may hold a free point is
also proved *held* on the whole box (every required wrench available at every C of it) or
*not held* on it (a ``tensions`` leaf, not free), by ``tensions.capacity.tensions_on_box``;
else it is split until one is proved or it is of ``resolution``. Held is inherited by a
box's parts. A leaf free of interference and within the limits whose tensions are not proved
counts as undecided, and its pieces as unknown.

The pieces of the clear leaves and of the halves of the split ones are proved free; those
that share a face of positive area within both are joined into *parts* (a motion across
stays free: ``witness_path``). Every leaf that may hold a free point (``walls``,
``undecided``, ``length_border`` too) is joined to those it may meet across a face into
*groups*: parts of different groups are proved separate. The largest part of a group is its
*cell*, the others are its *fragments* (``octree.grouped_parts``).
"""

from dataclasses import dataclass
import math
import time
from typing import NamedTuple

import numpy as np

from wire_interference.analysis.evaluation import (ALLOWANCE, ANCHORS, ATTACHMENTS,
                                                   BODY_MARGINS, CAPACITY_BASE, CONSTANTS,
                                                   DIAMETER,
                                                   evaluate_into, ITEM_LIMITS, PAIR_DISTANCES,
                                                   PAIRS, POSE_FIELDS, PoseEvaluator, POSITION,
                                                   ROTATION, SIZES)
from wire_interference.analysis.margins import lengths_on_box, proved_clear
from wire_interference.analysis.octree import (box_of, Cell, checked_box, checked_positive,
                                               faces_into, FaceTables, grouped_parts,
                                               half_volume, leaf_table, LeafTree, MAX_LEAVES,
                                               push_children, subdivision_levels)
from wire_interference.analysis.states import Labelled
from wire_interference.bodies.sections import region_halfspaces
from wire_interference.errors import InputError
from wire_interference.geometry.jit import floats_table, ints_table, kernel, rows
from wire_interference.geometry.layout import field
from wire_interference.geometry.tolerances import SAME_PLANE, WEDGE_SLACK
from wire_interference.tensions.capacity import HELD, NOT_HELD, output_size, tensions_on_box
from wire_interference.wires.pair import clear_of_region, GENERAL_CODE, pair_kind, PARALLEL_CODE

#: Default resolution, as a fraction of the robot's scale (``WireRobot.scale``): fine enough
#: that under 1 % of the paper's robot's length workspace stays undecided, and that the
#: proofs beat a grid of poses at the same size 20 times over (docs/performance.md).
RESOLUTION_FRACTION = 1.0 / 256.0


class WorkspaceLeaf(Labelled):
    """What a leaf of the fixed-orientation workspace is proved to be (module documentation)."""

    OUT = 0
    BODY = 1
    FREE = 2
    SPLIT = 3
    WALLS = 4
    UNDECIDED = 5
    LENGTH_BORDER = 6
    BODY_BORDER = 7
    LIMIT_SPLIT = 8
    REGION_SPLIT = 9
    TENSIONS = 10


#: The classes as the kernels' codes.
(_OUT, _BODY, _FREE, _SPLIT, _WALLS, _UNDECIDED, _LENGTH_BORDER, BODY_BORDER, _LIMIT_SPLIT,
 _REGION_SPLIT, _TENSIONS) = (int(leaf) for leaf in WorkspaceLeaf)
#: Levels by which a length-border leaf that several limits cross is split further, for its
#: volumes only.
BORDER_LEVELS = 4
#: A length-border box at most this many levels above the finest, that one limit sphere
#: alone crosses and every pair is clear on, is not split: a ``limit_split`` leaf, cut by the
#: sphere as a split leaf is by its wall, its volumes bounded as its finest parts' would be.
SPHERE_LEVELS = 3
#: A box wholly in a body region that a length limit crosses (no free part: a ``body_border``
#: leaf, with its volumes) is split until at most this share of it is undecided.
BODY_BORDER_SHARE = 1.0 / 128.0
#: What a box's children inherit from it: nothing, that no wire is in a body on it, that it
#: lies wholly in a body region; and the code of a box that must still be classified.
NOTHING, BODIES_FREE, IN_BODY = range(3)
UNKNOWN = -1
#: Added to what the children inherit: the wires hold the platform on the whole box.
HELD_ON_BOX = 4
#: What a point in a leaf of each class is, in words (``WorkspaceAnalysis.place``).
PLACES = ('outside the length limits', 'in a body region', 'free, in no cell', 'on a wall',
          'near a wall (not resolved)', 'undecided', 'near a length limit (not resolved)',
          'in a body region, near a length limit', 'near a length limit (not resolved)',
          'near a body region (not resolved)', 'where the wires cannot hold the platform')
#: Where a point of a leaf free of interference and within the limits lies when the wires'
#: hold on it is not proved.
TENSIONS_UNPROVED = 'where the tensions are not proved held'
#: The leaves whose free part the geometry proves (the rest of the free-type classes'
#: volumes are bounds in ``border``); with the tension analysis on, each counts as free
#: only where the tensions are proved held on it (``held``).
_FREE_TYPES = (_FREE, _SPLIT, _WALLS)
#: The corner offsets of a box, by bit (x: 1, y: 2, z: 4).
_CORNERS = np.array([[(c >> axis) & 1 for axis in range(3)] for c in range(8)],
                    dtype=np.float64)
#: The twelve edges of a box, as pairs of corners differing in one bit.
_EDGES = np.array([(c, c | bit) for bit in (1, 2, 4) for c in range(8) if not c & bit],
                  dtype=np.int64)


class BoxTables(NamedTuple):
    """
    What the subdivision kernel reads: the evaluator's pack, the geometry at R, the box.

    ``values`` and ``verdicts`` are a pose's scratch arrays; ``centres`` (n, 3) the length
    spheres' centres A_i - R b_i; ``walls`` (p, 12) and ``kinds`` (p,) the pairs' planes P
    and wedges (``_wall_table``), ``thickness`` (p,) the half thickness of each pair's
    contact slab (``_wall_table``); ``spaces``, ``ranges``, ``slacks`` the body regions
    (``_region_table``); ``distances_only`` whether the walls are not cut (a wire of
    positive diameter, a pair crossing everywhere); ``capacity`` a pose's tension output
    (``tensions.capacity.output_size``; empty: the analysis is off). The root box is
    ``lower + [0, span]``, subdivided at most ``levels`` times.
    """

    floats: np.ndarray
    ints: np.ndarray
    values: np.ndarray
    verdicts: np.ndarray
    rotation: np.ndarray
    centres: np.ndarray
    lower: np.ndarray
    span: np.ndarray
    levels: int
    min_lengths: np.ndarray
    max_lengths: np.ndarray
    walls: np.ndarray
    kinds: np.ndarray
    thickness: np.ndarray
    spaces: np.ndarray
    ranges: np.ndarray
    slacks: np.ndarray
    distances_only: bool
    capacity: np.ndarray


class LeafColumns(NamedTuple):
    """
    What the subdivision kernel writes, a row per leaf.

    Its (level, i, j, k) ``keys`` (k, 4), its class code, for a split leaf its wall's pair
    (``wall``, else -1), the volumes of a border or undecided leaf proved free, outside
    the limits and in a body (``border`` (k, 3)), and for a limit-split leaf the half-space
    ``plane . (C, 1) > 0`` of its box proved within the limits (``plane`` (k, 4)), and
    whether the wires are proved to hold the platform on it (``held`` (k,); always with the
    tension analysis off).
    """

    keys: np.ndarray
    classes: np.ndarray
    wall: np.ndarray
    border: np.ndarray
    plane: np.ndarray
    held: np.ndarray


@dataclass(frozen=True, eq=False)
class WorkspaceAnalysis(LeafTree):
    """
    The certified constant-orientation workspace of a robot (see the module doc).

    ``cells`` and ``fragments`` (``octree.Cell``, largest first): the connected parts of the
    proved free pieces, a cell being the largest part of its group, proved separate from
    every other cell; a fragment is not proved separate from its group's cell (module doc).
    """

    rotation: np.ndarray
    box: tuple
    resolution: float
    leaves: dict
    volumes: dict
    cells: tuple
    fragments: tuple
    crossing_everywhere: tuple
    seconds: float
    pieces: dict
    #: Whether the box holds every position within the lengths (the default box).
    whole: bool = False

    def piece_at(self, point):
        """Return the index of the piece that holds ``point`` strictly, or None."""
        leaf = self.leaf_at(point)
        if leaf is None:
            return None
        first = self.pieces['first'][leaf]
        for row in range(first, first + self.pieces['count'][leaf]):
            side = self.pieces['side'][row]
            if side == 0 or _plane_value(self.pieces['plane'][row], point) > 0.0:
                return row
        return None

    def locate(self, point):
        """Return the index of the cell that holds ``point``, or None."""
        piece = self.piece_at(point)
        if piece is None or self.pieces['cell'][piece] < 0:
            return None
        return int(self.pieces['cell'][piece])

    def place(self, point):
        """Return where ``point`` lies, in words: ``cell k``, ``fragment k`` or its leaf's."""
        piece = self.piece_at(point)
        if piece is not None and self.pieces['cell'][piece] >= 0:
            return f'cell {self.pieces["cell"][piece]}'
        if piece is not None and self.pieces['fragment'][piece] >= 0:
            return f'fragment {self.pieces["fragment"][piece]} (not proved separate)'
        leaf = self.leaf_at(point)
        if leaf is None:
            return 'outside the box'
        code = self.leaves['class'][leaf]
        if not self.leaves['held'][leaf] and code != _TENSIONS and _may_be_free(code):
            return TENSIONS_UNPROVED
        return PLACES[code]

    @property
    def path_rotation(self):
        """Return the orientation of a motion in the analysis (``connection.connect``)."""
        return self.rotation

    def proved_not_free(self, point):
        """Return whether ``point`` lies in a leaf proved outside the limits or in a body."""
        leaf = self.leaf_at(point)
        if leaf is None:
            return self.whole  # beyond the default box no length is within its limits
        return self.leaves['class'][leaf] in (_OUT, _BODY, BODY_BORDER, _TENSIONS)

    def piece_point(self, piece):
        """
        Return the point a witness path crosses a piece by (``witness_path``).

        Strictly on its side of its wall, so that the straight motions to the faces it
        shares are free (the module documentation).
        """
        return _inner_point(self.leaves, self.pieces, piece)


def analyse_workspace(robot, rotation, box=None, resolution=None):
    """
    Return the WorkspaceAnalysis of ``robot`` at orientation ``rotation`` (3, 3).

    ``box`` (x0, y0, z0, x1, y1, z1), by default ``octree.default_box``; ``resolution`` the longest
    edge below which a leaf is not split (default: RESOLUTION_FRACTION of the robot's scale).
    The end-effector and the obstacles count when the robot has them. Raise InputError for
    a bad box or resolution.
    """
    started = time.perf_counter()
    rotation = np.asarray(rotation, dtype=float)
    lower, upper = checked_box(robot, rotation, box)
    resolution = checked_positive('resolution', resolution, RESOLUTION_FRACTION * robot.scale)
    evaluator = PoseEvaluator(robot)
    levels = subdivision_levels(lower, upper, resolution)
    walls, kinds, thickness = _wall_table(evaluator, rotation)
    everywhere = tuple(robot.pair_name(*robot.pairs[k]) for k in range(len(kinds))
                       if kinds[k] not in (GENERAL_CODE, PARALLEL_CODE))
    report = evaluator.evaluate(lower, rotation)  # its arrays: the kernel's scratch pose
    tables = BoxTables(
        evaluator.floats, evaluator.ints, report.values, report.verdicts,
        rotation.ravel().copy(), robot.anchors - robot.attachments @ rotation.T, lower,
        upper - lower, levels, robot.min_lengths, robot.max_lengths, walls, kinds, thickness,
        *_region_table(evaluator, rotation), robot.wire_diameter > 0.0 or bool(everywhere),
        np.zeros(0 if evaluator.tensions is None else output_size(robot.wire_count)))
    leaves = _classified_leaves(tables, lower, upper, levels)
    pieces = _pieces(leaves, walls, thickness)
    cells, fragments = _cells(leaves, pieces)
    volumes = _volumes(leaves, lower, upper)
    volumes['fragments'] = float(sum(fragment.volume for fragment in fragments))
    return WorkspaceAnalysis(rotation, (*lower, *upper), resolution, leaves, volumes, cells,
                             fragments, everywhere, time.perf_counter() - started, pieces,
                             box is None)


def _volumes(leaves, lower, upper):
    """
    Return the volumes of the leaves by what they are proved to be (``WorkspaceAnalysis``).

    ``free`` is proved free of interference, within the limits and held; ``tensions`` is
    proved not held (and not proved outside the limits), ``tensions_unproved`` free but for
    the tensions, which are not proved held there: undecided.
    """
    classes, border, held = leaves['class'], leaves['border'], leaves['held']
    volume = np.prod(leaves['upper'] - leaves['lower'], axis=1)
    by_class = {leaf.label: float(volume[classes == leaf].sum()) for leaf in WorkspaceLeaf}
    tension = classes == _TENSIONS
    within, outside, inside = border[~tension].sum(axis=0)
    # What the geometry proves free, leaf by leaf: whole boxes, or the bounds in ``border``.
    proven = np.where(np.isin(classes, _FREE_TYPES), volume, border[:, 0])
    proven[tension] = 0.0
    free_geometry = float(proven.sum())
    free = float(proven[held].sum())
    unproved = free_geometry - free
    tension_out = float(border[tension, 1].sum())
    not_held = by_class['tensions'] - tension_out
    undecided = (by_class['undecided'] + by_class['length_border'] + by_class['body_border']
                 + by_class['limit_split'] + by_class['region_split'] - within - outside
                 - inside)
    body = by_class['body'] + inside
    feasible = body + free_geometry + float(border[tension, 0].sum())
    return {'box': float(np.prod(upper - lower)), 'out': by_class['out'] + outside + tension_out,
            'length_feasible': feasible,
            'length_feasible_upper': body + free_geometry + undecided + not_held,
            'body': body, 'free': free, 'free_upper': free + undecided + unproved,
            'undecided': undecided + unproved, 'walls_unresolved': by_class['walls'],
            'tensions': not_held, 'tensions_unproved': unproved}


def _wall_table(evaluator, rotation):
    """
    Return (walls (p, 12), kinds (p,), thickness (p,)): per pair its plane P and wedges.

    A row holds n = d x e, the apex A_j - R b_i of the first wedge, d and e; C lies on the
    first wedge where C - apex = alpha d + beta e with alpha, beta >= 0, on the second where
    alpha, beta <= -1 (its apex A_i - R b_j is the first's minus d + e). ``kinds`` are the
    pairs' kind codes.

    The wires' lines are ``|n . (C - apex)| / |u x v|`` apart, u and v the wires (their
    mixed product is ``-n . (C - apex)``, linear in C), and |u x v| <= l_i l_j: where the
    lengths are within their maxima, the pair is proved clear (``margins.proved_clear``)
    beyond ``|n . (C - apex)| > thickness = (contact limit + allowance) l_max,i l_max,j``.
    """
    robot, items = evaluator.robot, evaluator.items
    points = robot.attachments @ rotation.T
    walls = np.zeros((len(robot.pairs), 12))
    kinds = np.zeros(len(robot.pairs), dtype=np.int64)
    thickness = np.zeros(len(robot.pairs))
    for k, (i, j) in enumerate(robot.pairs):
        d = robot.anchors[j] - robot.anchors[i]
        e = points[j] - points[i]
        kinds[k] = pair_kind(d, e)
        walls[k] = np.concatenate([np.cross(d, e), robot.anchors[j] - points[i], d, e])
        thickness[k] = ((items.limits[items.n + k] + items.allowance) * robot.max_lengths[i]
                        * robot.max_lengths[j])
    return walls, kinds, thickness


def _region_table(evaluator, rotation):
    """
    Return (spaces (q, 4), ranges (b n, 2), slacks (b n,)): the body regions, by rows.

    Region m is wire m % n with body m // n (the end-effector first, then the obstacles):
    ``g . C + g[3] <= 0`` for rows ``ranges[m, 0]`` to ``ranges[m, 1]`` of ``spaces``
    (``bodies.sections.region_halfspaces``; g of unit length, so that a row's value is a
    distance), decided beyond ``slacks[m]``: the body item's contact limit and the proof
    allowance (``margins``). The range is (-1, -1) where the region is not known so: a
    non-convex body, or a wire of positive diameter, whose regions are wider.
    """
    robot, items = evaluator.robot, evaluator.items
    regions = ([None] if robot.platform is not None else []) + list(robot.obstacles)
    blocks, ranges, slacks, total = [np.zeros((0, 4))], [], [], 0
    for row, region in enumerate(regions):
        for wire in range(robot.wire_count):
            known = None if robot.wire_diameter > 0.0 else region_halfspaces(
                robot, rotation, wire, region)
            slacks.append(items.limits[items.n + items.p + row * items.n + wire]
                          + items.allowance)
            if known is None:
                ranges.append((-1, -1))
                continue
            blocks.append(np.column_stack(known))
            ranges.append((total, total + len(blocks[-1])))
            total += len(blocks[-1])
    return (np.ascontiguousarray(np.concatenate(blocks)),
            np.array(ranges, dtype=np.int64).reshape(-1, 2), np.array(slacks))


def _classified_leaves(tables, lower, upper, levels):
    """Run the subdivision kernel, growing its output and resuming until every leaf fits."""
    columns = _new_columns(1 << 18)
    stack = np.zeros((8 * (levels + 1), 5), dtype=np.int64)
    state = np.array([1, 0], dtype=np.int64)  # the stack's top, the leaves written
    while _classify_into(tables, columns, stack, state) < 0:
        capacity = len(columns.classes)
        if capacity >= MAX_LEAVES:
            raise InputError('resolution', f'more than {MAX_LEAVES} leaves: use a coarser one')
        grown = _new_columns(min(4 * capacity, MAX_LEAVES))
        for old, new in zip(columns, grown):
            new[:capacity] = old
        columns = grown
    count = int(state[1])
    return leaf_table(columns.keys[:count], lower, upper, levels, {
        'class': columns.classes[:count], 'wall': columns.wall[:count],
        'border': columns.border[:count], 'plane': columns.plane[:count],
        'held': columns.held[:count]})


def _new_columns(capacity):
    """Return LeafColumns of ``capacity`` rows, none written."""
    return LeafColumns(np.zeros((capacity, 4), dtype=np.int64),
                       np.zeros(capacity, dtype=np.int8),
                       np.full(capacity, -1, dtype=np.int64), np.zeros((capacity, 3)),
                       np.zeros((capacity, 4)), np.ones(capacity, dtype=np.bool_))


@kernel
def _classify_into(t, columns, stack, state):
    """
    Subdivide the box ``t.lower + [0, t.span]`` depth first from ``state``; return 0 or -1.

    Writes each leaf's row of ``columns`` (LeafColumns): its box is ``lower + (i, j, k) s``
    to ``+ s``, s = span / 2^level. ``stack`` holds the boxes still to look at, ``state``
    (the stack's top, the leaves written) where to go on from. -1: the columns are too
    short; the box being looked at is back on the stack, and a call with longer columns
    goes on from it.
    """
    field(t.values, ints_table(t.ints, POSE_FIELDS), ROTATION)[:] = t.rotation
    top, count = state[0], state[1]
    low, size, plane, beyond = np.zeros(3), np.zeros(3), np.zeros(4), np.zeros(4)
    while top > 0:
        top -= 1
        level, i, j, k = box_of(stack, top, t.lower, t.span, low, size)
        code = _inherited_code(t, low, size, stack[top, 4] % HELD_ON_BOX)
        if code == UNKNOWN:
            code = _classify_box(t, low, size)
        held = len(t.capacity) == 0 or stack[top, 4] >= HELD_ON_BOX
        if not held and _may_be_free(code):
            verdict = _tensions_on(t, low, size)
            held = verdict == HELD
            code = _TENSIONS if verdict == NOT_HELD else code
        if (code == _LENGTH_BORDER and t.levels - SPHERE_LEVELS <= level < t.levels
                and _limit_plane(t, low, size, plane)
                and _walls_code(t, low, size, _evaluate_centre(t, low, size)) == _FREE):
            code = _LIMIT_SPLIT
        elif code == _UNDECIDED and _region_cut(t, low, size, plane, beyond) == 1 and (
                _walls_code(t, low, size, 0.5 * math.sqrt(
                    size[0] ** 2 + size[1] ** 2 + size[2] ** 2)) == _FREE):
            code = _REGION_SPLIT  # the pose at its centre: evaluated by _region_cut
        within, outside, settled = 0.0, 0.0, code != BODY_BORDER
        if code == BODY_BORDER:
            within, outside = _length_volumes(t, low, size, 0)
            volume = size[0] * size[1] * size[2]
            settled = volume - within - outside <= BODY_BORDER_SHARE * volume
        unproved = not held and code != _TENSIONS and _may_be_free(code)
        if (code == _WALLS or code == _UNDECIDED or code == _LENGTH_BORDER or not settled
                or unproved) and level < t.levels:
            inherited = (BODIES_FREE if code == _LENGTH_BORDER else
                         IN_BODY if code == BODY_BORDER else NOTHING)
            top = push_children(stack, top, level, i, j, k,
                                inherited + (HELD_ON_BOX if held else 0))
            continue
        if count == len(columns.classes):
            state[0], state[1] = top + 1, count
            return -1
        keys = columns.keys
        keys[count, 0], keys[count, 1], keys[count, 2], keys[count, 3] = level, i, j, k
        # A code below -1 is a split leaf: -2 - code is the pair whose wall crosses it.
        columns.classes[count] = _SPLIT if code < 0 else code
        columns.wall[count] = -2 - code if code < 0 else -1
        columns.held[count] = held
        border = columns.border
        if code == _LENGTH_BORDER or code == _TENSIONS:
            border[count, 0], border[count, 1] = _length_volumes(t, low, size, 0)
        elif code == _LIMIT_SPLIT:
            border[count, 0], border[count, 1] = _length_volumes(t, low, size, t.levels - level)
            columns.plane[count] = plane
        elif code == _REGION_SPLIT:
            border[count, 0] = half_volume(low, size, plane)
            border[count, 2] = half_volume(low, size, beyond)
            columns.plane[count] = plane
        elif code == BODY_BORDER:
            border[count, 1], border[count, 2] = outside, within
        elif code == _UNDECIDED:
            border[count, 0], border[count, 2] = _cut_volumes(t, low, size)
        count += 1
    state[0], state[1] = 0, count
    return 0


@kernel(inline=True)
def _may_be_free(code):
    """Return whether a box of this code may hold a free point by its lengths and bodies."""
    return code != _OUT and code != _BODY and code != BODY_BORDER


@kernel
def _tensions_on(t, low, size):
    """Return the tensions' verdict on a box (``tensions.capacity.tensions_on_box``)."""
    centre, half = np.empty(3), np.empty(3)
    for axis in range(3):
        half[axis] = 0.5 * size[axis]
        centre[axis] = low[axis] + half[axis]
    return tensions_on_box(t.floats, t.ints, CAPACITY_BASE, centre, half,
                           t.rotation.reshape((3, 3)), t.capacity)


@kernel(inline=True)
def _allowance(t):
    """Return the proof allowance (``margins``) of the robot of a BoxTables."""
    return floats_table(t.floats, t.ints, CONSTANTS)[ALLOWANCE]


@kernel
def _length_volumes(t, low, size, depth):
    """
    Return the volumes of a box proved within every length limit, and proved outside one.

    The box is split ``depth`` levels by the exact length test (``margins.lengths_on_box``)
    where a limit crosses it; each part left at the last level has its volumes bounded
    (``_finest_volumes``), as a leaf of that size would.
    """
    allowance = _allowance(t)
    stack = np.zeros((8 * depth + 1, 5), dtype=np.int64)
    top = 1
    inside, outside = 0.0, 0.0
    start, step = np.zeros(3), np.zeros(3)
    while top > 0:
        top -= 1
        level, i, j, k = box_of(stack, top, low, size, start, step)
        state = lengths_on_box(t.centres, t.min_lengths, t.max_lengths, start, step, allowance)
        if state == 1:
            inside += step[0] * step[1] * step[2]
        elif state == -1:
            outside += step[0] * step[1] * step[2]
        elif level < depth:
            top = push_children(stack, top, level, i, j, k, NOTHING)
        else:
            within, beyond = _finest_volumes(t, start, step)
            inside += within
            outside += beyond
    return inside, outside


@kernel
def _crossing_wires(t, low, size):
    """Return a mask (n,) of the wires a length limit crosses the box for (neither state)."""
    allowance = _allowance(t)
    crossing = np.zeros(len(t.centres), dtype=np.bool_)
    one = np.zeros((1, 3))
    for w in range(len(t.centres)):
        one[0] = t.centres[w]
        crossing[w] = lengths_on_box(one, t.min_lengths[w:w + 1], t.max_lengths[w:w + 1], low,
                                     size, allowance) == 0
    return crossing


@kernel
def _finest_volumes(t, low, size):
    """
    Return the volumes of a box a limit crosses proved within every limit, and outside one.

    One limit crossing the box: its sphere between two planes (``_sphere_planes``).
    Otherwise the box is split BORDER_LEVELS times more, by the exact length test alone of
    the wires whose limits cross the box (the others are within on all of it); what neither
    proves stays undecided.
    """
    centres, min_lengths, max_lengths = t.centres, t.min_lengths, t.max_lengths
    allowance = _allowance(t)
    wires = np.flatnonzero(_crossing_wires(t, low, size))
    if len(wires) == 1:
        within, beyond = np.zeros(4), np.zeros(4)
        if _sphere_planes(centres[wires[0]], min_lengths[wires[0]], max_lengths[wires[0]], low,
                          size, allowance, within, beyond):
            return half_volume(low, size, within), half_volume(low, size, beyond)
    near, lower, upper = centres[wires], min_lengths[wires], max_lengths[wires]
    stack = np.zeros((8 * BORDER_LEVELS + 1, 5), dtype=np.int64)
    top = 1
    inside, outside = 0.0, 0.0
    start, step = np.zeros(3), np.zeros(3)
    while top > 0:
        top -= 1
        level, i, j, k = box_of(stack, top, low, size, start, step)
        state = lengths_on_box(near, lower, upper, start, step, allowance)
        volume = step[0] * step[1] * step[2]
        if state == 1:
            inside += volume
        elif state == -1:
            outside += volume
        elif level < BORDER_LEVELS:
            top = push_children(stack, top, level, i, j, k, NOTHING)
    return inside, outside


@kernel
def _limit_plane(t, low, size, plane):
    """
    Write into ``plane`` (4,) the half-space of the box proved within the limits; or False.

    Only where one limit sphere alone crosses the box (``_sphere_planes``).
    """
    wires = np.flatnonzero(_crossing_wires(t, low, size))
    if len(wires) != 1:
        return False
    beyond = np.zeros(4)
    return _sphere_planes(t.centres[wires[0]], t.min_lengths[wires[0]], t.max_lengths[wires[0]],
                          low, size, _allowance(t), plane, beyond)


@kernel
def _cut_volumes(t, low, size):
    """
    Return the volumes of an undecided box proved free and proved in a body region.

    Where one plane alone cuts the regions open on the box (``_region_cut``), the parts of
    the box on its two sides beyond the slack (closed forms); else (0, 0).
    """
    free, inside = np.zeros(4), np.zeros(4)
    state = _region_cut(t, low, size, free, inside)
    if state == 0:
        return 0.0, 0.0
    if state == 2:  # both sides in regions
        return 0.0, half_volume(low, size, free) + half_volume(low, size, inside)
    return half_volume(low, size, free), half_volume(low, size, inside)


@kernel
def _region_cut(t, low, size, free, inside):
    """
    Return how one plane cuts the body regions on a box: 0 not so, 1 or 2; write its sides.

    Not 0 when every length is within its limits on the box and every region its centre
    leaves open (``_open``, as in ``_classify_box``) is a known convex one that misses the
    box or that one plane alone cuts, the same plane for all: each side of that plane then
    lies wholly in or out of every region. Writes the half-spaces ``p . C + p[3] > 0`` of
    the box beyond the slack: ``free`` the side in no region and ``inside`` the other (1),
    or both sides, each in a region (2).
    """
    n, p, b = ints_table(t.ints, SIZES)
    if lengths_on_box(t.centres, t.min_lengths, t.max_lengths, low, size, _allowance(t)) != 1:
        return 0
    spaces, ranges, slacks = t.spaces, t.ranges, t.slacks
    half_diagonal = _evaluate_centre(t, low, size)
    body_margins = field(t.values, ints_table(t.ints, POSE_FIELDS), BODY_MARGINS)
    cut, slack = -1, 0.0
    below, above = False, False  # a region holds the side where the cut is negative, positive
    for m in range(b * n):
        if not _open(t, m, body_margins[m], half_diagonal) or _region_state(
                spaces, ranges[m, 0], ranges[m, 1], slacks[m], low, size) == -1:
            continue
        if ranges[m, 0] < 0:
            return 0
        own = -1
        for row in range(ranges[m, 0], ranges[m, 1]):
            value, reach = _row_range(spaces[row], low, size)
            if value + reach > -slacks[m]:  # not holding on the whole box: it cuts it
                if own >= 0:
                    return 0
                own = row
        if cut < 0:
            cut = own
        sign = _same_plane(spaces[own], spaces[cut])
        if sign == 0:
            return 0
        below, above = below or sign > 0, above or sign < 0
        slack = max(slack, slacks[m])
    if cut < 0:
        return 0
    # The region rows are g . C + g[3] <= 0 inside: their positive side is outside.
    positive, negative = (inside, free) if above else (free, inside)
    for axis in range(4):
        positive[axis], negative[axis] = spaces[cut, axis], -spaces[cut, axis]
    positive[3] -= slack
    negative[3] -= slack
    return 2 if below and above else 1


@kernel
def _evaluate_centre(t, low, size):
    """Evaluate the pose at the box's centre into ``t.values``; return its half diagonal."""
    position = field(t.values, ints_table(t.ints, POSE_FIELDS), POSITION)
    for axis in range(3):
        position[axis] = low[axis] + 0.5 * size[axis]
    half_diagonal = 0.5 * math.sqrt(size[0] ** 2 + size[1] ** 2 + size[2] ** 2)
    # A body margin proved clear beyond the half diagonal is left as a bound: decided.
    evaluate_into(t.floats, t.ints, t.values, t.verdicts, half_diagonal)
    return half_diagonal


@kernel(inline=True)
def _same_plane(first, second):
    """Return 1 when two rows of unit g are one plane (SAME_PLANE), -1 when opposite, or 0."""
    same, opposite = True, True
    for axis in range(4):
        same = same and abs(first[axis] - second[axis]) <= SAME_PLANE * (
            1.0 + abs(first[axis]))
        opposite = opposite and abs(first[axis] + second[axis]) <= SAME_PLANE * (
            1.0 + abs(first[axis]))
    return 1 if same else (-1 if opposite else 0)


@kernel
def _sphere_planes(centre, shortest, longest, low, size, allowance, within, beyond):
    """
    Write the half-spaces of a box proved within one wire's limits and proved beyond them.

    Planes ``p . C + p[3] > 0`` (4,) each; return False (nothing written) unless exactly one
    limit sphere |C - c| = r crosses the box and r and the distance rho from c to the box's
    centre m both exceed its half diagonal h. With n the direction from c to m and
    s = n . (C - c), |C - c|^2 = s^2 + t^2 where t <= h is the part of C - m across n:
    s <= sqrt(r'^2 - h^2) proves |C - c| <= r' and s > r' proves it exceeds r'; the parts of
    the box on their sides are closed forms (``octree.half_volume``). A limit is decided
    beyond the proof allowance: r' = r - allowance for the part inside the sphere,
    r + allowance for the part outside it.
    """
    near, far, rho, half = 0.0, 0.0, 0.0, 0.0
    middle = np.zeros(3)
    for axis in range(3):
        start, end = low[axis], low[axis] + size[axis]
        c = centre[axis]
        gap = start - c if c < start else (c - end if c > end else 0.0)
        reach = max(abs(c - start), abs(c - end))
        near += gap * gap
        far += reach * reach
        middle[axis] = start + 0.5 * size[axis] - c
        rho += middle[axis] ** 2
        half += 0.25 * size[axis] ** 2
    near, far, rho, half = math.sqrt(near), math.sqrt(far), math.sqrt(rho), math.sqrt(half)
    short, long = near < shortest, far > longest
    radius = longest if long else shortest
    inner_radius = radius - allowance
    if short == long or rho <= half or inner_radius <= half:
        return False
    # Inside: s < sqrt(r'^2 - h^2); outside: s > r'. Within a maximum length inside its
    # sphere, within a minimum one outside it.
    inside, outside = (within, beyond) if long else (beyond, within)
    offset = 0.0
    for axis in range(3):
        direction = middle[axis] / rho
        offset += direction * centre[axis]
        inside[axis], outside[axis] = -direction, direction
    inside[3] = offset + math.sqrt(inner_radius * inner_radius - half * half)
    outside[3] = -offset - (radius + allowance)
    return True


@kernel(inline=True)
def _inherited_code(t, low, size, inherited):
    """
    Return a box's class from what its parent proved, or UNKNOWN when it must be classified.

    What holds on a box holds on its parts. A parent proved free of every body region
    (BODIES_FREE, a length-border box) leaves the lengths to decide, unless they are all
    within their limits, when the walls must be looked at; a parent wholly in a body region
    (IN_BODY) leaves only the lengths.
    """
    if inherited == NOTHING:
        return UNKNOWN
    lengths = lengths_on_box(t.centres, t.min_lengths, t.max_lengths, low, size, _allowance(t))
    if lengths == -1:
        return _OUT
    if inherited == IN_BODY:
        return _BODY if lengths == 1 else BODY_BORDER
    return UNKNOWN if lengths == 1 else _LENGTH_BORDER


@kernel
def _classify_box(t, low, size):
    """
    Return the class code of one box (-2 - pair for a split one; see the module doc).

    Body region m (wire m % n, body m // n) is ``g . C + g[3] <= 0`` for rows ``ranges[m]``
    of ``spaces`` (q, 4) when they are known (``_region_table``). A pair is clear on the box
    when its distance at the centre proves it so (``margins.proved_clear``, the distance
    being 1-Lipschitz in C at a fixed orientation) or the box lies beyond its contact slab
    (``_wall_state``).
    """
    n, p, b = ints_table(t.ints, SIZES)
    lengths = lengths_on_box(t.centres, t.min_lengths, t.max_lengths, low, size, _allowance(t))
    if lengths == -1:
        return _OUT
    lengths_free = lengths == 1
    if b == 0 and not lengths_free:
        return _LENGTH_BORDER  # no body to decide, and walls do not matter there
    half_diagonal = _evaluate_centre(t, low, size)
    fields = ints_table(t.ints, POSE_FIELDS)
    body_margins = field(t.values, fields, BODY_MARGINS)
    bodies_free = True
    for m in range(b * n):
        if not _open(t, m, body_margins[m], half_diagonal):
            continue
        state = _region_state(t.spaces, t.ranges[m, 0], t.ranges[m, 1], t.slacks[m], low, size)
        if state == 1:
            return _BODY if lengths_free else BODY_BORDER
        bodies_free = bodies_free and state == -1
    if not bodies_free:
        return _UNDECIDED
    if not lengths_free:
        return _LENGTH_BORDER
    return _walls_code(t, low, size, half_diagonal)


@kernel
def _walls_code(t, low, size, half_diagonal):
    """
    Return _FREE when every pair is clear on the box, -2 - k when one wall alone crosses it.

    Pair k's wall must cross the box whole; anything else is _WALLS (``_classify_box``; the
    pose at the box's centre is in ``t.values``).
    """
    n, p, b = ints_table(t.ints, SIZES)
    distances = field(t.values, ints_table(t.ints, POSE_FIELDS), PAIR_DISTANCES)
    limits = floats_table(t.floats, t.ints, ITEM_LIMITS)
    allowance = _allowance(t)
    crossing = -1
    for k in range(p):
        if proved_clear(distances[k] - half_diagonal, limits[n + k], allowance):
            continue
        if t.distances_only or t.kinds[k] != GENERAL_CODE:
            return _WALLS
        state = _wall_state(t.walls[k], low, size, t.thickness[k])
        if state == 0 or (state == 2 and _beside_region(t, k, low, size, half_diagonal)):
            continue
        if state == 2 or crossing >= 0:
            return _WALLS
        crossing = k
    return _FREE if crossing < 0 else -2 - crossing


#: The turn axes of one orientation (``clear_of_region``): none.
_NO_TURN = np.zeros((3, 3))


@kernel
def _beside_region(t, k, low, size, half_diagonal):
    """Return whether pair k is clear on the box beside its region (``clear_of_region``)."""
    n = ints_table(t.ints, SIZES)[0]
    anchors = rows(floats_table(t.floats, t.ints, ANCHORS), 3)
    attachments = rows(floats_table(t.floats, t.ints, ATTACHMENTS), 3)
    pairs = rows(ints_table(t.ints, PAIRS), 2)
    constants = floats_table(t.floats, t.ints, CONSTANTS)
    contact = floats_table(t.floats, t.ints, ITEM_LIMITS)[n + k] + constants[DIAMETER] + (
        constants[ALLOWANCE])
    i, j = pairs[k, 0], pairs[k, 1]
    middle, half = np.empty(3), np.empty(3)
    for axis in range(3):
        half[axis] = 0.5 * size[axis]
        middle[axis] = low[axis] + half[axis]
    return clear_of_region(anchors[i], anchors[j], attachments[i], attachments[j], t.rotation,
                           0.0, _NO_TURN, 0.0, middle, half, half_diagonal, contact,
                           t.max_lengths[i], t.max_lengths[j])


@kernel(inline=True)
def _open(t, m, margin, half_diagonal):
    """
    Return whether body item m's margin at a box's centre leaves its region open on the box.

    Open unless the margin, 1-Lipschitz in C at a fixed orientation, proves the item clear
    on the box (``margins.proved_clear``). Evaluated with ``needed_below`` the half diagonal,
    a margin so proved is left as minus a bound (``evaluation.evaluate_into``): closed too.
    """
    n, p, b = ints_table(t.ints, SIZES)
    limit = floats_table(t.floats, t.ints, ITEM_LIMITS)[n + p + m]
    return margin >= 0.0 and not proved_clear(margin - half_diagonal, limit, _allowance(t))


@kernel(inline=True)
def _region_state(spaces, start, end, slack, low, size):
    """
    Return 1 when the closed box lies in a convex region, -1 when outside it, else 0.

    The region is rows ``start`` to ``end`` of ``spaces`` (``g . C + g[3] <= 0``; start -1:
    not known, 0), widened by ``slack`` (the evaluation's contact tolerance): inside when
    every row holds at every corner, outside when one fails at every corner.
    """
    if start < 0:
        return 0
    state = 1
    for row in range(start, end):
        value, reach = _row_range(spaces[row], low, size)
        if value - reach > slack:
            return -1
        if value + reach > -slack:
            state = 0
    return state


@kernel(inline=True)
def _row_range(row, low, size):
    """Return (value at the centre, half its range) of ``row . C + row[3]`` on a box."""
    value, reach = row[3], 0.0
    for axis in range(3):
        value += row[axis] * (low[axis] + 0.5 * size[axis])
        reach += abs(row[axis]) * 0.5 * size[axis]
    return value, reach


@kernel
def _wall_state(wall, low, size, thickness):
    """
    Return 0 when a pair is clear on the closed box, 1 when its wall crosses it whole, else 2.

    ``wall`` is a row of ``_wall_table``, ``thickness`` its contact slab's half thickness:
    clear when ``n . (C - apex)`` exceeds it in size on the whole box (a linear function: its
    range over the box is its value at the centre, plus or minus the half widths). The box
    meets P in a convex polygon whose vertices are where P cuts the box's edges; the wall
    crosses the box whole when the box lies on both sides of P and the vertices all lie in
    one wedge (the polygon then does); the pair is then clear on either side of its slab.
    """
    centre, reach = 0.0, 0.0
    for axis in range(3):
        centre += wall[axis] * (low[axis] + 0.5 * size[axis] - wall[3 + axis])
        reach += abs(wall[axis]) * 0.5 * size[axis]
    if centre - reach > thickness or centre + reach < -thickness:
        return 0
    values = np.zeros(8)
    above, below = False, False
    for corner in range(8):
        value = 0.0
        for axis in range(3):
            value += wall[axis] * (low[axis] + ((corner >> axis) & 1) * size[axis]
                                   - wall[3 + axis])
        values[corner] = value
        above = above or value > 0.0
        below = below or value < 0.0
    if not (above and below):
        return 2
    normal_squared = wall[0] ** 2 + wall[1] ** 2 + wall[2] ** 2
    in_first, in_second = True, True
    vertex = np.zeros(3)
    for edge in range(12):
        a, c = _EDGES[edge, 0], _EDGES[edge, 1]
        va, vc = values[a], values[c]
        if (va > 0.0) == (vc > 0.0) and va != 0.0 and vc != 0.0:
            continue
        t = 0.0 if va == vc else va / (va - vc)
        for axis in range(3):
            start = low[axis] + ((a >> axis) & 1) * size[axis]
            end = low[axis] + ((c >> axis) & 1) * size[axis]
            vertex[axis] = start + t * (end - start) - wall[3 + axis]
        alpha = _triple(vertex, wall[9:12], wall[0:3]) / normal_squared
        beta = _triple(wall[6:9], vertex, wall[0:3]) / normal_squared
        in_first = in_first and alpha > WEDGE_SLACK and beta > WEDGE_SLACK
        in_second = in_second and alpha < -1.0 - WEDGE_SLACK and beta < -1.0 - WEDGE_SLACK
    return 1 if in_first or in_second else 2


@kernel(inline=True)
def _triple(a, b, c):
    """Return (a x b) . c for 3-vectors."""
    return ((a[1] * b[2] - a[2] * b[1]) * c[0] + (a[2] * b[0] - a[0] * b[2]) * c[1]
            + (a[0] * b[1] - a[1] * b[0]) * c[2])


def _pieces(leaves, walls, thickness):
    """
    Return the pieces of the leaves and the faces that join them (see the module doc).

    A free leaf is one piece, a split one two: the parts of its box beyond its wall's
    contact slab, ``plane . (C, 1) > 0`` for each piece's oriented ``plane`` (side +1 and
    -1 of P), but for a side the slab covers (none; both: one unknown piece); a limit- or
    region-split leaf two: the side of its plane proved free (known) and its whole box
    (unknown: the rest may hold free points), which may meet; an undecided, walls or
    length-border leaf one *unknown* piece (its volume: less what is proved outside the
    limits or in a body and, in a limit- or region-split leaf, less the known piece); out
    and body leaves have none.
    """
    classes = leaves['class']
    split = np.flatnonzero(classes == _SPLIT)
    # A side of a split leaf that its wall's slab covers whole holds no point: no piece. The
    # most of n . (C - apex) over the box is the centre's value plus the half widths'.
    rows = walls[leaves['wall'][split]]
    half = 0.5 * (leaves['upper'][split] - leaves['lower'][split])
    centre = np.einsum('ij,ij->i', rows[:, :3], leaves['lower'][split] + half - rows[:, 3:6])
    reach = np.einsum('ij,ij->i', np.abs(rows[:, :3]), half)
    slab = thickness[leaves['wall'][split]]
    sides = np.stack([centre + reach > slab, centre - reach < -slab], axis=1)  # +1, -1
    counts = np.isin(classes, (_FREE, _WALLS, _UNDECIDED, _LENGTH_BORDER)).astype(np.int64)
    counts[split] = np.maximum(sides.sum(axis=1), 1)
    # A limit- or region-split leaf whose box lies beyond its plane has no known piece.
    limited = np.flatnonzero(np.isin(classes, (_LIMIT_SPLIT, _REGION_SPLIT)))
    plane = leaves['plane'][limited]
    half = 0.5 * (leaves['upper'][limited] - leaves['lower'][limited])
    most = (np.einsum('ij,ij->i', plane[:, :3], leaves['lower'][limited] + half) + plane[:, 3]
            + np.einsum('ij,ij->i', np.abs(plane[:, :3]), half))
    counts[limited[most <= 0.0]] = 1
    limited = limited[most > 0.0]
    counts[limited] = 2
    first = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64)
    total = int(counts.sum())
    leaf = np.repeat(np.arange(len(classes)), counts)
    side = np.zeros(total, dtype=np.int64)
    side[first[split]] = np.where(sides[:, 0], 1, np.where(sides[:, 1], -1, 0))
    both = split[sides.all(axis=1)]
    side[first[both] + 1] = -1
    side[first[limited]] = 1
    known = np.isin(classes[leaf], (_FREE, _SPLIT, _LIMIT_SPLIT, _REGION_SPLIT)) & (
        (classes[leaf] == _FREE) | (side != 0)) & leaves['held'][leaf]
    planes = np.zeros((total, 4))
    planes[first[limited]] = leaves['plane'][limited]
    wall = leaves['wall'][leaf]
    has_wall = wall >= 0
    rows = walls[wall[has_wall]]
    oriented = side[has_wall][:, None]
    planes[has_wall, :3] = oriented * rows[:, :3]
    planes[has_wall, 3] = (-oriented[:, 0] * np.einsum('ij,ij->i', rows[:, :3], rows[:, 3:6])
                           - thickness[wall[has_wall]])
    slack = np.where(has_wall, thickness[np.maximum(wall, 0)], 0.0)
    capacity = 8 * max(total, 1)
    while True:
        faces = FaceTables(leaves['key'], leaves['packed'], leaves['lower'], leaves['upper'],
                           first, counts, side, planes, slack,
                           np.zeros((capacity, 2), dtype=np.int64), np.zeros((capacity, 3)),
                           np.zeros(capacity, dtype=np.bool_))
        count = faces_into(faces)
        if count >= 0:
            break
        capacity *= 2
    # A limit-split leaf's two pieces may meet: the known one lies in the other.
    inner = np.stack([first[limited], first[limited] + 1], axis=1)
    ends = np.concatenate([faces.ends[:count], inner])
    vias = np.concatenate([faces.vias[:count], np.zeros((len(limited), 3))])
    sure = np.concatenate([faces.sure[:count], np.zeros(len(limited), dtype=bool)])
    volumes = _piece_volumes(leaves['lower'][leaf], leaves['upper'][leaf], side, planes)
    volumes -= np.where(side == 0, leaves['border'][leaf, 1] + leaves['border'][leaf, 2], 0.0)
    volumes[first[limited] + 1] = np.maximum(volumes[first[limited] + 1]
                                             - volumes[first[limited]], 0.0)
    return {'leaf': leaf, 'side': side, 'plane': planes, 'known': known, 'first': first,
            'count': counts, 'ends': ends, 'vias': vias, 'sure': sure, 'volume': volumes}


def _plane_value(plane, point):
    return float(plane[:3] @ np.asarray(point, dtype=float) + plane[3])


@kernel
def _piece_volumes(lower, upper, side, planes):
    """Return each piece's volume (k,): its box's, or the part of it on its side of its plane."""
    volume = np.empty(len(side))
    size = np.empty(3)
    for row in range(len(side)):
        for axis in range(3):
            size[axis] = upper[row, axis] - lower[row, axis]
        volume[row] = (size[0] * size[1] * size[2] if side[row] == 0
                       else half_volume(lower[row], size, planes[row]))
    return volume


def _cells(leaves, pieces):
    """
    Return (cells, fragments): the parts of the known pieces, sorted (``octree.grouped_parts``).

    Known pieces are joined across a face where a motion between them is free (``sure``);
    every piece (known, or unknown: undecided, walls, length border) may meet another across
    any face they share. Writes each piece's ``part``, ``group``, ``cell`` and ``fragment``
    (their indices, -1 where none) into ``pieces``.
    """
    known, volume, ends = pieces['known'], pieces['volume'], pieces['ends']
    sure = pieces['sure'] & known[ends[:, 0]] & known[ends[:, 1]] if len(ends) else \
        np.zeros(0, dtype=bool)
    part, group, cells, fragments = grouped_parts(known, volume, ends[sure], ends)
    pieces['part'], pieces['group'] = part, group
    group_volume = np.bincount(group, weights=volume, minlength=len(part))
    results = []
    for name, listed in (('cell', cells), ('fragment', fragments)):
        index = np.full(len(part), -1, dtype=np.int64)
        found = []
        for number, (root, g) in enumerate(listed):
            members = np.flatnonzero(part == root)
            index[members] = number
            boxes = pieces['leaf'][members]
            largest = members[np.argmax(volume[members])]
            found.append(Cell(float(volume[members].sum()), float(group_volume[g]),
                              (*leaves['lower'][boxes].min(axis=0),
                               *leaves['upper'][boxes].max(axis=0)),
                              tuple(_inner_point(leaves, pieces, largest)), members))
        pieces[name] = index
        results.append(tuple(found))
    return tuple(results)


def _inner_point(leaves, pieces, piece):
    """Return a point strictly inside a piece (its box's centre, moved to its side)."""
    leaf = pieces['leaf'][piece]
    low, high = leaves['lower'][leaf], leaves['upper'][leaf]
    centre = 0.5 * (low + high)
    if pieces['side'][piece] == 0:
        return centre
    plane = pieces['plane'][piece]
    corners = low + _CORNERS * (high - low)
    values = corners @ plane[:3] + plane[3]
    toward = corners[values > 0.0].mean(axis=0)
    start, end = _plane_value(plane, toward), _plane_value(plane, centre)
    weight = 0.5 if end >= 0.0 else 0.5 * start / (start - end)
    return toward + weight * (centre - toward)
