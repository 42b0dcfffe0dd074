"""
Everything about one pose, for all wires and pairs at once: lengths, distances, margins.

``PoseEvaluator`` packs what depends on the geometry only, once (``geometry.jit.pack``); a
compiled kernel then computes a whole pose in one call, writing into the pose's two arrays,
its figures (laid out by ``POSE``) and its verdicts (``VERDICTS``): the per-pose path of the
monitor, of the path check and of ``wire-interference check``. Whoever evaluates owns the
arrays; ``PoseReport`` reads them by the layouts' names.

The figures are the margins of ``analysis.margins`` (lengths, pairs, bodies: what each
measures, its contact rule and its lever are declared there; ``item_values_into`` gives
them in the model's order), all in the frame's units, and two more:

- translational margin of a pair: the distance from C to the pair's interference region at
  the current orientation (§3): how far the platform can translate before the wires meet; 0
  for a pair crossing everywhere. It is never below the wire distance (the wires' points
  move by at most the translation), so it decides no state and no minimum margin, and it is
  computed when first read (diagnostics, ``check``) rather than at every pose;
- the smallest margin of the pose. A body margin that cannot matter to the pose (a lower
  bound of it beyond ``evaluate_into``'s ``needed_below`` and the pose's smaller margins, by
  the contact limit and the proof allowance) is left as minus that bound;
  ``PoseReport.body_margins`` computes such margins when first read.
"""

from dataclasses import dataclass
import math

import numpy as np

from wire_interference.analysis.margins import ItemTable, touching
from wire_interference.bodies.interference import body_interference, wire_body_contact
from wire_interference.geometry.jit import floats_table, ints_table, kernel, pack, rows
from wire_interference.geometry.layout import field, FieldViews, Layout, places
from wire_interference.geometry.segments import offset_segment_distance
from wire_interference.geometry.vectors import (cross, difference, dot, rotated, scaled, sum_of,
                                                vector)
from wire_interference.tensions.capacity import (CapacityEvaluator, TABLE_COUNT as CAPACITY_TABLES,
                                                 tables_off)
from wire_interference.wires.pair import ANTIPARALLEL_CODE, GENERAL_CODE, pair_kind

#: A pose's figures (float64): C and R (row-major) as given, then what ``evaluate_into``
#: computes from them; the smallest margin last. Each field's index is named below it.
POSE = Layout(position=3, rotation=(3, 3), attachment_points=('n', 3), lengths='n',
              length_margins='n', pair_distances='p', body_margins=('b', 'n'), min_margin=1)
(POSITION, ROTATION, ATTACHMENT_POINTS, LENGTHS, LENGTH_MARGINS, PAIR_DISTANCES, BODY_MARGINS,
 MIN_MARGIN) = range(len(POSE.names))
#: A pose's verdicts (int8, 0 or 1): a pair in contact, a wire in a body (row by row).
VERDICTS = Layout(pair_interfering='p', body_interfering=('b', 'n'))
PAIR_INTERFERING, BODY_INTERFERING = range(len(VERDICTS.names))

#: Float tables of the evaluator's pack, the margin model's limits and levers among them ...
(ANCHORS, ATTACHMENTS, MIN_LENGTHS, MAX_LENGTHS, CONSTANTS, APEXES, TRIANGLES, TRIANGLE_PIECES,
 SHADOW_PIECES, CONE_NORMALS, ITEM_LIMITS, ITEM_LEVERS) = range(12)
#: ... and its int tables: sizes (n, p, b), pairs (p, 2), the frame of each body row, each
#: row's offsets into the body tables, each wire's ranges in its row (bodies.interference),
#: which items are anchored and which pairs share their attachment (``margins.ItemTable``),
#: and the field offsets of the two per-pose layouts for this robot.
(SIZES, PAIRS, ROW_FRAMES, ROW_OFFSETS, RANGES, TRIANGLE_LISTS, EXCLUDED, ITEM_ANCHORED,
 SHARED_PAIRS, POSE_FIELDS, VERDICT_FIELDS) = range(12, 23)
#: Then the tension analysis' tables (``tensions.capacity``, empty when it is off), from
#: CAPACITY_BASE on. How many tables the evaluator packs: a kernel that needs more packs them
#: after these.
CAPACITY_BASE = 23
TABLE_COUNT = CAPACITY_BASE + CAPACITY_TABLES
#: CONSTANTS: the proof allowance (``margins``), the wire diameter, the robot's scale.
ALLOWANCE, DIAMETER, SCALE = range(3)
#: A body row's frame: the end-effector's (free end ``R^T (A_j - C)``), or the base frame.
PLATFORM_FRAME, BASE_FRAME = 0, 1
#: Row offsets: pairs (start, end) into triangles (and their pieces), shadows, cone normals,
#: triangle lists and excluded triangles.
ROW_WIDTH = 10


@dataclass(frozen=True)
class BodyRow:
    """
    A body that every wire is checked against: the end-effector or one obstacle.

    ``label`` names it in the statuses' keys (``end_effector``, ``obstacle.<name>``);
    ``obstacle`` is the obstacle's name, None for the end-effector.
    """

    label: str
    obstacle: str = None


class PoseReport:
    """
    The figures of one pose, for n wires, p pairs (in ``robot.pairs`` order) and b bodies.

    Each field of the pose's two arrays (``values``, laid out by POSE; ``verdicts``, by
    VERDICTS) is a property of its name, a view in its shape: ``position`` (3,), ``rotation``
    (3, 3), ``attachment_points`` (n, 3); ``lengths`` and ``length_margins`` (n,);
    ``pair_distances`` and ``pair_interfering`` (p,); ``body_interfering`` and
    ``body_margins`` (b, n), row k for ``body_rows[k]`` (the end-effector first, then the
    obstacles); ``min_margin`` is a number. ``pair_margins`` and ``pair_kinds`` (p,; kinds as
    PairKind codes) are computed when first read.

    What is computed when first read (translational margins, body margins the evaluation
    left as bounds) is kept by the report, never written into its arrays, which belong to
    whoever evaluates: the monitor reuses its arrays for the next pose and calls ``renew``.
    """

    __slots__ = ('_evaluator', 'values', 'verdicts', 'fields', '_translational', '_bodies')

    def __init__(self, evaluator, values, verdicts):
        self._evaluator, self.values, self.verdicts = evaluator, values, verdicts
        #: Every field of the two arrays by name, in its shape (verdicts as booleans), each
        #: view made when first read: a report per pose reads a few of them.
        self.fields = FieldViews((values, verdicts.view(np.bool_)), evaluator.places)
        self._translational = self._bodies = None

    def renew(self):
        """Forget what was computed from the arrays: they now hold another pose."""
        self._translational = self._bodies = None

    @property
    def evaluator(self):
        """Return the PoseEvaluator whose pose this is."""
        return self._evaluator

    @property
    def body_margins(self):
        """Return the body margins (b, n), those left as bounds (``evaluate_into``) computed."""
        margins = self.fields['body_margins']
        if not margins.size or margins.min() >= 0.0:
            return margins
        if self._bodies is None:
            values = self.values.copy()
            complete_body_margins(self._evaluator.floats, self._evaluator.ints, values)
            self._bodies = POSE.views(values, self._evaluator.sizes)['body_margins']
        return self._bodies

    @property
    def body_rows(self):
        """Return the BodyRow of each row of ``body_interfering`` and ``body_margins``."""
        return self._evaluator.body_rows

    def translational_margins(self, wanted=None):
        """
        Return (margins, kinds) of the pairs, (p,) each (``pair_margins``, ``pair_kinds``).

        Each pair's are computed once per pose, when first asked for: of every pair, or only
        of those ``wanted`` (indices, (k,)), whose entries alone are then meaningful.
        """
        if self._translational is None:
            p = self._evaluator.sizes['p']
            self._translational = (np.empty(p), np.empty(p, dtype=np.int64),
                                   np.zeros(p, dtype=bool))
        margins, kinds, known = self._translational
        todo = np.flatnonzero(~known) if wanted is None else wanted[~known[wanted]]
        if todo.size:
            pair_margins_into(self._evaluator.floats, self._evaluator.ints, self.values,
                              margins, kinds, todo)
            known[todo] = True
        return margins, kinds

    @property
    def pair_margins(self):
        """Return the translational margins of the pairs."""
        return self.translational_margins()[0]

    @property
    def pair_kinds(self):
        """Return the kinds of the pairs at this orientation (PairKind codes)."""
        return self.translational_margins()[1]

    @property
    def within_limits(self):
        """Return, per wire, whether its length lies within its limits."""
        return self.length_margins >= 0.0

    @property
    def interfering(self):
        """Return True when any pair, or any wire with the end-effector or an obstacle, is."""
        return bool(self.verdicts.any())

    @property
    def min_margin(self):
        """
        Return the smallest margin of the pose: lengths, pairs, end-effector and obstacles.

        Translational margins of pairs are never below their wire distances and are left out.
        """
        return float(self.fields['min_margin'][0])


def _field_property(name):
    """Return the property of a report that reads field ``name`` of its arrays."""
    return property(lambda report: report.fields[name],
                    doc=f'The field {name!r} of the pose (a view, in its shape).')


# Every other field of the two layouts is a property of its own name.
for _name in POSE.names + VERDICTS.names:
    if not hasattr(PoseReport, _name):
        setattr(PoseReport, _name, _field_property(_name))


class PoseEvaluator:
    """The per-pose computations of one robot (see the module documentation)."""

    def __init__(self, robot):
        self.robot = robot
        n, p = robot.wire_count, len(robot.pairs)
        regions, frames = [], []
        if robot.platform is not None:
            regions.append(body_interference(robot.platform, robot.attachments))
            frames.append(PLATFORM_FRAME)
        regions += [body_interference(o.body, robot.anchors) for o in robot.obstacles]
        frames += [BASE_FRAME] * len(robot.obstacles)
        #: The bodies of ``PoseReport.body_interfering`` and ``body_margins``, by row.
        self.body_rows = (((BodyRow('end_effector'),) if robot.platform is not None else ())
                          + tuple(BodyRow(f'obstacle.{o.name}', o.name)
                                  for o in robot.obstacles))
        #: The robot's sizes by the layouts' names: wires, pairs, bodies.
        self.sizes = {'n': n, 'p': p, 'b': len(regions)}
        #: Where each field of a report's two arrays lies (``layout.FieldViews``).
        self.places = places((POSE, VERDICTS), self.sizes)
        self._lengths = POSE.size(self.sizes), VERDICTS.size(self.sizes)
        #: The margin model's items of this robot (``margins.ItemTable``).
        self.items = ItemTable(robot, [r.body.diagonal for r in regions],
                               {row for row, frame in enumerate(frames)
                                if frame == PLATFORM_FRAME})
        #: The tables of the pack (``geometry.jit.pack``), numbered as the constants above;
        #: a kernel that needs more packs them after these (the monitor does).
        self.tables = [np.asarray(table, dtype=np.float64) for table in (
            robot.anchors, robot.attachments, robot.min_lengths, robot.max_lengths,
            [self.items.allowance, robot.wire_diameter, robot.scale],
            _stacked([r.apexes for r in regions], (0, 3)),
            _stacked([r.triangles for r in regions], (0, 9)),
            _stacked([r.triangle_pieces for r in regions], (0, 39)),
            _stacked([r.shadow_pieces for r in regions], (0, 39)),
            _stacked([r.cone_normals for r in regions], (0, 3)),
            self.items.limits, self.items.levers)] + [
                np.asarray(table, dtype=np.int64) for table in (
                    [n, p, len(regions)], np.array(robot.pairs, dtype=np.int64).reshape(-1, 2),
                    frames, _row_offsets(regions), _stacked([r.ranges for r in regions], (0, 8)),
                    _stacked([r.triangle_list for r in regions], (0,)),
                    _stacked([r.excluded for r in regions], (0,)), self.items.anchored,
                    self.items.shared, POSE.offsets(self.sizes), VERDICTS.offsets(self.sizes))]
        #: The robot's tension analysis (None: off); its tables follow, from CAPACITY_BASE.
        self.tensions = CapacityEvaluator.of_robot(robot)
        self.tables += tables_off() if self.tensions is None else self.tensions.tables
        self.floats, self.ints = pack(self.tables)

    def evaluate(self, position, rotation):
        """Return the PoseReport of C = ``position`` (3,) at orientation ``rotation`` (3, 3)."""
        report = PoseReport(self, np.empty(self._lengths[0]),
                            np.empty(self._lengths[1], dtype=np.int8))
        report.position[:] = position
        report.rotation[:] = rotation
        evaluate_into(self.floats, self.ints, report.values, report.verdicts, math.inf)
        return report


def _stacked(arrays, empty_shape):
    """Return arrays concatenated along their first axis (an empty table if none)."""
    return np.concatenate(arrays) if arrays else np.zeros(empty_shape)


def _row_offsets(regions):
    """Return, per body row, the (start, end) of its part of each body table."""
    offsets = np.zeros((len(regions), ROW_WIDTH), dtype=np.int64)
    starts = np.zeros(5, dtype=np.int64)
    for row, region in enumerate(regions):
        sizes = (len(region.triangles), len(region.shadow_pieces), len(region.cone_normals),
                 len(region.triangle_list), len(region.excluded))
        for k, size in enumerate(sizes):
            offsets[row, 2 * k:2 * k + 2] = starts[k], starts[k] + size
            starts[k] += size
    return offsets


@kernel
def evaluate_into(floats, ints, values, verdicts, needed_below):
    """
    Fill a pose's arrays from C and R already in ``values``; return whether it interferes.

    ``values`` laid out by POSE, ``verdicts`` by VERDICTS (the field offsets are tables of
    the pack): lengths and their margins, every pair's wire distance and contact, every wire
    against every body (``bodies.interference.wire_body_contact``), the smallest margin; the
    contacts by the margin model's rules (``margins.touching``, its limits a table of the
    pack). A body margin proved clear beyond ``needed_below`` and the smaller margins before
    it (``margins.proved_clear``) decides nothing of the pose and is left as minus its lower
    bound (``inf``: every margin computed; the monitor gives its warning distance).
    """
    n, p, b = ints_table(ints, SIZES)
    anchors = rows(floats_table(floats, ints, ANCHORS), 3)
    attachments = rows(floats_table(floats, ints, ATTACHMENTS), 3)
    min_lengths = floats_table(floats, ints, MIN_LENGTHS)
    max_lengths = floats_table(floats, ints, MAX_LENGTHS)
    constants = floats_table(floats, ints, CONSTANTS)
    limits = floats_table(floats, ints, ITEM_LIMITS)
    pairs = rows(ints_table(ints, PAIRS), 2)
    shared = ints_table(ints, SHARED_PAIRS)
    fields, marks = ints_table(ints, POSE_FIELDS), ints_table(ints, VERDICT_FIELDS)
    position, r = field(values, fields, POSITION), field(values, fields, ROTATION)
    points = rows(field(values, fields, ATTACHMENT_POINTS), 3)
    lengths, margins = field(values, fields, LENGTHS), field(values, fields, LENGTH_MARGINS)
    distances = field(values, fields, PAIR_DISTANCES)
    contacts = field(verdicts, marks, PAIR_INTERFERING)
    c = vector(position)
    minimum = math.inf
    for k in range(n):
        px, py, pz = sum_of(c, rotated(r, attachments[k]))
        points[k, 0], points[k, 1], points[k, 2] = px, py, pz
        ux, uy, uz = px - anchors[k, 0], py - anchors[k, 1], pz - anchors[k, 2]
        length = math.sqrt(ux * ux + uy * uy + uz * uz)
        lengths[k] = length
        margins[k] = min(length - min_lengths[k], max_lengths[k] - length)
        minimum = min(minimum, margins[k])
    interfering = False
    for k in range(p):
        i, j = pairs[k, 0], pairs[k, 1]
        rx, ry, rz = (anchors[i, 0] - anchors[j, 0], anchors[i, 1] - anchors[j, 1],
                      anchors[i, 2] - anchors[j, 2])
        ux, uy, uz = (points[i, 0] - anchors[i, 0], points[i, 1] - anchors[i, 1],
                      points[i, 2] - anchors[i, 2])
        vx, vy, vz = (points[j, 0] - anchors[j, 0], points[j, 1] - anchors[j, 1],
                      points[j, 2] - anchors[j, 2])
        if shared[k]:  # from each anchor to the other wire (``margins``: a shared pair)
            distance = min(offset_segment_distance(rx, ry, rz, 0.0, 0.0, 0.0, vx, vy, vz),
                           offset_segment_distance(-rx, -ry, -rz, 0.0, 0.0, 0.0, ux, uy, uz))
        else:
            distance = offset_segment_distance(rx, ry, rz, ux, uy, uz, vx, vy, vz)
        distance -= constants[DIAMETER]
        distances[k] = distance
        contacts[k] = touching(distance, limits[n + k], False)
        interfering = interfering or contacts[k] != 0
        minimum = min(minimum, distance)
    minimum, bodies_interfering = _bodies_into(
        floats, ints, values, field(values, fields, BODY_MARGINS),
        field(verdicts, marks, BODY_INTERFERING), n, b, needed_below, minimum, False)
    field(values, fields, MIN_MARGIN)[0] = minimum
    return interfering or bodies_interfering


@kernel
def item_values_into(floats, ints, values, margins, violated):
    """
    Write a pose's margins in the model's order (``margins``), and which are touching.

    ``margins`` and ``violated`` (items,): the lengths' margins, the pairs' distances, the
    body margins (a margin left as minus a lower bound gives that bound, a lower bound too).
    """
    n, p, b = ints_table(ints, SIZES)
    fields = ints_table(ints, POSE_FIELDS)
    limits = floats_table(floats, ints, ITEM_LIMITS)
    lengths = field(values, fields, LENGTH_MARGINS)
    distances = field(values, fields, PAIR_DISTANCES)
    bodies = field(values, fields, BODY_MARGINS)
    for k in range(n):
        margins[k] = lengths[k]
    for k in range(p):
        margins[n + k] = distances[k]
    for k in range(b * n):
        margins[n + p + k] = abs(bodies[k])
    for k in range(n + p + b * n):
        violated[k] = touching(margins[k], limits[k], k < n)


@kernel
def complete_body_margins(floats, ints, values):
    """Compute the body margins of a pose that ``evaluate_into`` left as bounds (negative)."""
    n, p, b = ints_table(ints, SIZES)
    fields = ints_table(ints, POSE_FIELDS)
    _bodies_into(floats, ints, values, field(values, fields, BODY_MARGINS),
                 np.zeros(b * n, dtype=np.int8), n, b, math.inf, math.inf, True)


@kernel
def _bodies_into(floats, ints, values, margins, contacts, n, b, needed_below, minimum,
                 only_bounds):
    """
    Fill the body rows of a pose (margins and contacts (b n,)); return (minimum, contact).

    ``minimum`` is the pose's smallest margin so far; a margin is left as a bound where it
    is proved clear (``margins.proved_clear``) beyond it and beyond ``needed_below``
    (``wire_body_contact``). With ``only_bounds``, only the margins left as bounds before
    are computed.
    """
    anchors = rows(floats_table(floats, ints, ANCHORS), 3)
    apexes = rows(floats_table(floats, ints, APEXES), 3)
    triangles = rows(floats_table(floats, ints, TRIANGLES), 9)
    triangle_pieces = rows(floats_table(floats, ints, TRIANGLE_PIECES), 39)
    shadow_pieces = rows(floats_table(floats, ints, SHADOW_PIECES), 39)
    cone_normals = rows(floats_table(floats, ints, CONE_NORMALS), 3)
    limits = floats_table(floats, ints, ITEM_LIMITS)
    allowance = floats_table(floats, ints, CONSTANTS)[ALLOWANCE]
    frames = ints_table(ints, ROW_FRAMES)
    offsets = rows(ints_table(ints, ROW_OFFSETS), ROW_WIDTH)
    ranges = rows(ints_table(ints, RANGES), 8)
    lists = ints_table(ints, TRIANGLE_LISTS)
    excluded = ints_table(ints, EXCLUDED)
    fields = ints_table(ints, POSE_FIELDS)
    position, r = field(values, fields, POSITION), field(values, fields, ROTATION)
    points = rows(field(values, fields, ATTACHMENT_POINTS), 3)
    items = len(limits) - b * n  # the body items come after the lengths and the pairs
    cx, cy, cz = position[0], position[1], position[2]
    touching_any = False
    for row in range(b):
        o = offsets[row]
        row_triangles, row_pieces = triangles[o[0]:o[1]], triangle_pieces[o[0]:o[1]]
        row_shadows, row_cones = shadow_pieces[o[2]:o[3]], cone_normals[o[4]:o[5]]
        row_lists, row_excluded = lists[o[6]:o[7]], excluded[o[8]:o[9]]
        row_apexes = apexes[row * n:(row + 1) * n]
        row_ranges = ranges[row * n:(row + 1) * n]
        for k in range(n):
            if only_bounds and margins[row * n + k] >= 0.0:
                continue
            if frames[row] == PLATFORM_FRAME:
                # The anchor seen from the platform: q = R^T (A_k - C).
                ax, ay, az = anchors[k, 0] - cx, anchors[k, 1] - cy, anchors[k, 2] - cz
                qx = r[0] * ax + r[3] * ay + r[6] * az
                qy = r[1] * ax + r[4] * ay + r[7] * az
                qz = r[2] * ax + r[5] * ay + r[8] * az
            else:
                qx, qy, qz = points[k, 0], points[k, 1], points[k, 2]
            limit = limits[items + row * n + k]
            hit, margin = wire_body_contact(
                row_apexes, k, qx, qy, qz, limit, row_triangles, row_pieces, row_shadows,
                row_cones, row_lists, row_excluded, row_ranges,
                max(needed_below, minimum) + limit + allowance)
            margins[row * n + k] = margin
            contacts[row * n + k] = hit
            if margin >= 0.0:
                minimum = min(minimum, margin)
            touching_any = touching_any or hit
    return minimum, touching_any


@kernel
def pair_margins_into(floats, ints, values, margins, kinds, wanted):
    """
    Fill the distance from C to the regions of the pairs ``wanted`` (indices), and their kinds.

    The region is two wedges (apexes A_j - p_i and A_i - p_j, edges d, e and -d, -e), two
    rays for a parallel pair; an antiparallel pair crosses everywhere (margin 0).
    """
    anchors = rows(floats_table(floats, ints, ANCHORS), 3)
    attachments = rows(floats_table(floats, ints, ATTACHMENTS), 3)
    pairs = rows(ints_table(ints, PAIRS), 2)
    fields = ints_table(ints, POSE_FIELDS)
    position, r = vector(field(values, fields, POSITION)), field(values, fields, ROTATION)
    for k in wanted:
        i, j = pairs[k, 0], pairs[k, 1]
        # p = R b itself, not B - C: C's size would take the digits of a small p.
        a_i, a_j = vector(anchors[i]), vector(anchors[j])
        p_i, p_j = rotated(r, attachments[i]), rotated(r, attachments[j])
        d, e = difference(a_j, a_i), difference(p_j, p_i)
        kinds[k] = pair_kind(d, e)
        if kinds[k] == ANTIPARALLEL_CODE:
            margins[k] = 0.0
            continue
        degenerate = kinds[k] != GENERAL_CODE
        normal = cross(d, e)
        safe = 1.0 if degenerate else dot(normal, normal)
        # C relative to the apexes A_j - p_i and A_i - p_j.
        near = sum_of(difference(position, a_j), p_i)
        far = sum_of(difference(position, a_i), p_j)
        margins[k] = min(_wedge_distance(near, d, e, normal, safe, degenerate),
                         _wedge_distance(far, scaled(d, -1.0), scaled(e, -1.0), normal, safe,
                                         degenerate))


@kernel
def _wedge_distance(offset, first, second, normal, area, degenerate):
    """Distance of a point at ``offset`` from the apex to the wedge apex + cone(first, second)."""
    a = dot(cross(offset, second), normal) / area
    b = dot(cross(first, offset), normal) / area
    if a >= 0.0 and b >= 0.0 and not degenerate:
        return abs(dot(offset, normal)) / math.sqrt(area)
    return min(_ray_distance(offset, first), _ray_distance(offset, second))


@kernel(inline=True)
def _ray_distance(offset, direction):
    """Distance of a point at ``offset`` from a ray's origin to the ray (a point: its origin)."""
    squared = dot(direction, direction)
    t = max(dot(offset, direction) / squared, 0.0) if squared > 0.0 else 0.0
    gap = difference(offset, scaled(direction, t))
    return math.sqrt(dot(gap, gap))
