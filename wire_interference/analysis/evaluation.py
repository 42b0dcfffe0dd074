"""
Everything about one pose, for all wires and pairs at once: lengths, distances, margins.

``PoseEvaluator`` packs what depends on the geometry only, once (``geometry.jit.pack``); a
compiled kernel then computes a whole pose in one call, writing into one float and one flag
array per pose (the per-pose path of the monitor and of ``wire-interference check``).

Figures, all in the frame's units:

- length margin of wire i: ``min(l_i - l_min, l_max - l_i)``, negative outside the limits;
- wire distance of a pair: the distance between the two wire segments minus
  ``wire_diameter``; the pair is *interfering* when it is at most RELATIVE_TOLERANCE x the
  robot's scale (contact);
- translational margin of a pair: the distance from C to the pair's interference region at
  the current orientation (§3): how far the platform can translate before the wires meet; 0
  for a pair crossing everywhere. It is never below the wire distance (the wires' points
  move by at most the translation), so it decides no state and no minimum margin, and it is
  computed when first read (diagnostics, ``check``) rather than at every pose;
- end-effector and obstacle margins of a wire: the distance the platform can translate before
  the wire touches the body (``bodies.interference``), 0 when it does.
"""

from dataclasses import dataclass
import math

import numpy as np

from wire_interference.bodies.interference import body_interference, wire_body_contact
from wire_interference.geometry.jit import floats_table, ints_table, kernel, pack
from wire_interference.geometry.segments import offset_segment_distance
from wire_interference.geometry.tolerances import RELATIVE_TOLERANCE
from wire_interference.geometry.vectors import cross, difference, dot, scaled, vector
from wire_interference.wires.pair import ANTIPARALLEL_CODE, GENERAL_CODE, PARALLEL_CODE

#: Float tables of the evaluator's pack ...
(ANCHORS, ATTACHMENTS, MIN_LENGTHS, MAX_LENGTHS, CONSTANTS, APEXES, TRIANGLES, TRIANGLE_PIECES,
 SHADOW_PIECES, CONE_NORMALS, TOLERANCES) = range(11)
#: ... and its int tables: sizes (n, p, b), pairs (p, 2), the frame of each body row, each
#: row's offsets into the body tables, each wire's ranges in its row (bodies.interference).
SIZES, PAIRS, ROW_FRAMES, ROW_OFFSETS, RANGES, TRIANGLE_LISTS, EXCLUDED = range(11, 18)
#: CONSTANTS: the contact distance, the wire diameter, the robot's scale.
CONTACT, DIAMETER, SCALE = range(3)
#: A body row's frame: the end-effector's (free end ``R^T (A_j - C)``), or the base frame.
PLATFORM_FRAME, BASE_FRAME = 0, 1
#: Row offsets: pairs (start, end) into triangles (and their pieces), shadows, cone normals,
#: triangle lists and excluded triangles.
ROW_WIDTH = 10
#: Offsets of the per-pose float array: C, R (row-major), then tables sized by the robot.
POSITION, ROTATION, POINTS = 0, 3, 12


@kernel(inline=True)
def output_layout(n, p, b):
    """
    Return the offsets of a pose's float array for n wires, p pairs and b bodies.

    (points, lengths, length margins, pair distances, body margins, moves, min margin,
    total): ``moves`` is how far each attachment point moved since the monitor's previous
    pose (0 without one); the flag array holds pair_interfering (p), then body_interfering
    (b n).
    """
    lengths = POINTS + 3 * n
    margins = lengths + n
    distances = margins + n
    bodies = distances + p
    moves = bodies + b * n
    minimum = moves + n
    return POINTS, lengths, margins, distances, bodies, moves, minimum, minimum + 1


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

    ``attachment_points`` (n, 3); ``lengths`` and ``length_margins`` (n,); ``pair_distances``
    and ``pair_interfering`` (p,); ``body_interfering`` and ``body_margins`` (b, n), row k
    for ``body_rows[k]`` (the end-effector first, then the obstacles). ``pair_margins`` and
    ``pair_kinds`` (p,; kinds as PairKind codes) are computed when first read. All are views
    of the pose's two arrays (``values``; ``flags``, int8, whose first p + b n entries are
    the verdicts), made when first read.
    """

    __slots__ = ('_evaluator', 'values', 'flags', '_views', '_translational')

    def __init__(self, evaluator, values, flags):
        self._evaluator, self.values, self.flags = evaluator, values, flags
        self._views = self._translational = None

    def _view(self, index):
        if self._views is None:
            n, p, b = self._evaluator.sizes
            points, lengths, margins, distances, bodies, _, _, _ = output_layout(n, p, b)
            values, flags = self.values, self.flags[:p + b * n].view(np.bool_)
            self._views = (
                values[points:lengths].reshape(n, 3), values[lengths:margins],
                values[margins:distances], values[distances:bodies],
                values[bodies:bodies + b * n].reshape(b, n), flags[:p], flags[p:].reshape(b, n))
        return self._views[index]

    attachment_points = property(lambda self: self._view(0), doc='B_i (n, 3).')
    lengths = property(lambda self: self._view(1), doc='Wire lengths (n,).')
    length_margins = property(lambda self: self._view(2), doc='Length margins (n,).')
    pair_distances = property(lambda self: self._view(3), doc='Wire distances (p,).')
    body_margins = property(lambda self: self._view(4), doc='Body margins (b, n).')
    pair_interfering = property(lambda self: self._view(5), doc='Pairs in contact (p,).')
    body_interfering = property(lambda self: self._view(6), doc='Wires in bodies (b, n).')

    @property
    def position(self):
        """Return C (3,)."""
        return self.values[POSITION:ROTATION]

    @property
    def rotation(self):
        """Return R (3, 3)."""
        return self.values[ROTATION:POINTS].reshape(3, 3)

    @property
    def body_rows(self):
        """Return the BodyRow of each row of ``body_interfering`` and ``body_margins``."""
        return self._evaluator.body_rows

    def translational_margins(self):
        """Return (margins, kinds) of the pairs (``pair_margins``, ``pair_kinds``), once."""
        if self._translational is None:
            p = self._evaluator.sizes[1]
            margins, kinds = np.empty(p), np.empty(p, dtype=np.int64)
            pair_margins_into(self._evaluator.floats, self._evaluator.ints, self.values,
                              margins, kinds)
            self._translational = margins, kinds
        return self._translational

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
        return bool(self.pair_interfering.any() or self.body_interfering.any())

    @property
    def min_margin(self):
        """
        Return the smallest margin of the pose: lengths, pairs, end-effector and obstacles.

        Translational margins of pairs are never below their wire distances and are left out.
        """
        return float(self.values[-1])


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
        self.sizes = (n, p, len(regions))
        self.contact = RELATIVE_TOLERANCE * robot.scale
        self.floats, self.ints = pack(
            [robot.anchors, robot.attachments, robot.min_lengths, robot.max_lengths,
             [self.contact, robot.wire_diameter, robot.scale],
             _stacked([r.apexes for r in regions], (0, 3)),
             _stacked([r.triangles for r in regions], (0, 9)),
             _stacked([r.triangle_pieces for r in regions], (0, 39)),
             _stacked([r.shadow_pieces for r in regions], (0, 39)),
             _stacked([r.cone_normals for r in regions], (0, 3)),
             [r.tolerance for r in regions]],
            [[n, p, len(regions)], np.array(robot.pairs, dtype=np.int64).reshape(-1, 2),
             frames, _row_offsets(regions), _stacked([r.ranges for r in regions], (0, 8)),
             _stacked([r.triangle_list for r in regions], (0,)),
             _stacked([r.excluded for r in regions], (0,))])
        #: The length of a pose's float array.
        self.value_count = output_layout(n, p, len(regions))[-1]

    def evaluate(self, position, rotation):
        """Return the PoseReport of C = ``position`` (3,) at orientation ``rotation`` (3, 3)."""
        values = np.empty(self.value_count)
        values[POSITION:ROTATION] = position
        values[ROTATION:POINTS] = np.asarray(rotation, dtype=float).ravel()
        flags = np.empty(self.sizes[1] + self.sizes[2] * self.sizes[0], dtype=np.int8)
        evaluate_into(self.floats, self.ints, values, flags)
        return PoseReport(self, values, flags)

    def report(self, values, flags):
        """Return the PoseReport of arrays that a kernel filled (``evaluate_into``)."""
        return PoseReport(self, values, flags)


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
def evaluate_into(floats, ints, values, flags):
    """
    Fill a pose's arrays from C and R already in ``values``; return whether it interferes.

    ``flags`` (int8, at least p + b n) gets the pairs' and the bodies' verdicts (0 or 1).
    Lengths and their margins, every pair's wire distance, every wire against every body
    (``bodies.interference.wire_body_contact``), and the smallest margin.
    """
    n, p, b = ints_table(ints, SIZES)
    anchors = floats_table(floats, ints, ANCHORS).reshape((n, 3))
    attachments = floats_table(floats, ints, ATTACHMENTS).reshape((n, 3))
    min_lengths = floats_table(floats, ints, MIN_LENGTHS)
    max_lengths = floats_table(floats, ints, MAX_LENGTHS)
    constants = floats_table(floats, ints, CONSTANTS)
    pairs = ints_table(ints, PAIRS).reshape((p, 2))
    o_points, o_lengths, o_margins, o_distances, o_bodies, o_moves, o_minimum, _ = \
        output_layout(n, p, b)
    cx, cy, cz = values[POSITION], values[POSITION + 1], values[POSITION + 2]
    r = values[ROTATION:POINTS]
    minimum = math.inf
    for k in range(n):
        bx, by, bz = attachments[k, 0], attachments[k, 1], attachments[k, 2]
        px = cx + r[0] * bx + r[1] * by + r[2] * bz
        py = cy + r[3] * bx + r[4] * by + r[5] * bz
        pz = cz + r[6] * bx + r[7] * by + r[8] * bz
        values[o_points + 3 * k], values[o_points + 3 * k + 1] = px, py
        values[o_points + 3 * k + 2] = pz
        ux, uy, uz = px - anchors[k, 0], py - anchors[k, 1], pz - anchors[k, 2]
        length = math.sqrt(ux * ux + uy * uy + uz * uz)
        values[o_lengths + k] = length
        margin = min(length - min_lengths[k], max_lengths[k] - length)
        values[o_margins + k] = margin
        values[o_moves + k] = 0.0
        minimum = min(minimum, margin)
    points = values[o_points:o_lengths].reshape((n, 3))
    interfering = False
    for k in range(p):
        i, j = pairs[k, 0], pairs[k, 1]
        distance = offset_segment_distance(
            anchors[i, 0] - anchors[j, 0], anchors[i, 1] - anchors[j, 1],
            anchors[i, 2] - anchors[j, 2], points[i, 0] - anchors[i, 0],
            points[i, 1] - anchors[i, 1], points[i, 2] - anchors[i, 2],
            points[j, 0] - anchors[j, 0], points[j, 1] - anchors[j, 1],
            points[j, 2] - anchors[j, 2]) - constants[DIAMETER]
        values[o_distances + k] = distance
        flags[k] = distance <= constants[CONTACT]
        interfering = interfering or flags[k] != 0
        minimum = min(minimum, distance)
    minimum = min(minimum, _bodies_into(floats, ints, values, flags, n, p, b, o_bodies))
    for k in range(p, p + b * n):
        interfering = interfering or flags[k] != 0
    values[o_minimum] = minimum
    return interfering


@kernel
def _bodies_into(floats, ints, values, flags, n, p, b, o_bodies):
    """Fill the body rows of a pose; return their smallest margin."""
    anchors = floats_table(floats, ints, ANCHORS).reshape((n, 3))
    apexes = floats_table(floats, ints, APEXES).reshape((b * n, 3))
    triangles = floats_table(floats, ints, TRIANGLES).reshape((-1, 9))
    triangle_pieces = floats_table(floats, ints, TRIANGLE_PIECES).reshape((-1, 39))
    shadow_pieces = floats_table(floats, ints, SHADOW_PIECES).reshape((-1, 39))
    cone_normals = floats_table(floats, ints, CONE_NORMALS).reshape((-1, 3))
    tolerances = floats_table(floats, ints, TOLERANCES)
    frames = ints_table(ints, ROW_FRAMES)
    rows = ints_table(ints, ROW_OFFSETS).reshape((b, ROW_WIDTH))
    ranges = ints_table(ints, RANGES).reshape((b * n, 8))
    lists = ints_table(ints, TRIANGLE_LISTS)
    excluded = ints_table(ints, EXCLUDED)
    cx, cy, cz = values[POSITION], values[POSITION + 1], values[POSITION + 2]
    r = values[ROTATION:POINTS]
    points = values[POINTS:POINTS + 3 * n].reshape((n, 3))
    minimum = math.inf
    for row in range(b):
        o = rows[row]
        row_triangles, row_pieces = triangles[o[0]:o[1]], triangle_pieces[o[0]:o[1]]
        row_shadows, row_cones = shadow_pieces[o[2]:o[3]], cone_normals[o[4]:o[5]]
        row_lists, row_excluded = lists[o[6]:o[7]], excluded[o[8]:o[9]]
        row_apexes = apexes[row * n:(row + 1) * n]
        row_ranges = ranges[row * n:(row + 1) * n]
        for k in range(n):
            if frames[row] == PLATFORM_FRAME:
                # The anchor seen from the platform: q = R^T (A_k - C).
                ax, ay, az = anchors[k, 0] - cx, anchors[k, 1] - cy, anchors[k, 2] - cz
                qx = r[0] * ax + r[3] * ay + r[6] * az
                qy = r[1] * ax + r[4] * ay + r[7] * az
                qz = r[2] * ax + r[5] * ay + r[8] * az
            else:
                qx, qy, qz = points[k, 0], points[k, 1], points[k, 2]
            hit, margin = wire_body_contact(
                row_apexes, k, qx, qy, qz, tolerances[row], row_triangles, row_pieces,
                row_shadows, row_cones, row_lists, row_excluded, row_ranges)
            values[o_bodies + row * n + k] = margin
            flags[p + row * n + k] = hit
            minimum = min(minimum, margin)
    return minimum


@kernel
def pair_margins_into(floats, ints, values, margins, kinds):
    """
    Fill the distance from C to every pair's region, and the pairs' kinds (codes).

    The region is two wedges (apexes A_j - p_i and A_i - p_j, edges d, e and -d, -e), two
    rays for a parallel pair; an antiparallel pair crosses everywhere (margin 0).
    """
    n, p, b = ints_table(ints, SIZES)
    anchors = floats_table(floats, ints, ANCHORS).reshape((n, 3))
    pairs = ints_table(ints, PAIRS).reshape((p, 2))
    position = vector(values[POSITION:ROTATION])
    points = values[POINTS:POINTS + 3 * n].reshape((n, 3))
    for k in range(p):
        i, j = pairs[k, 0], pairs[k, 1]
        a_i, a_j, b_i, b_j = (vector(anchors[i]), vector(anchors[j]), vector(points[i]),
                              vector(points[j]))
        d, e = difference(a_j, a_i), difference(b_j, b_i)
        normal = cross(d, e)
        area = dot(normal, normal)
        degenerate = area <= (RELATIVE_TOLERANCE * math.sqrt(dot(d, d))
                              * math.sqrt(dot(e, e))) ** 2
        if degenerate and dot(d, e) < 0.0:
            margins[k], kinds[k] = 0.0, ANTIPARALLEL_CODE
            continue
        kinds[k] = PARALLEL_CODE if degenerate else GENERAL_CODE
        safe = 1.0 if degenerate else area
        # C relative to the apexes A_j - p_i and A_i - p_j, with p = B - C.
        near = difference(position, difference(a_j, difference(b_i, position)))
        far = difference(position, difference(a_i, difference(b_j, position)))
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
    """Distance of a point at ``offset`` from a ray's origin to the ray."""
    t = max(dot(offset, direction) / dot(direction, direction), 0.0)
    gap = difference(offset, scaled(direction, t))
    return math.sqrt(dot(gap, gap))
