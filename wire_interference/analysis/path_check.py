"""
Certified check of a planned path: the whole interpolated motion, free of interference.

**Motion model.** A path is a list of poses (C, unit quaternion). Between poses k and k + 1,
C moves on the straight segment and the orientation by slerp along the shorter rotation,
both with the same parameter s in [0, 1]: C(s) = C_k + s (C_k+1 - C_k), R(s) turns at the
constant rate theta_k (the angle between the two orientations) per unit s: ``slerp_into`` is
exact slerp at every angle, and theta_k is bounded above, its rounding included, by
``turn_bound`` (a well-conditioned arc, grown by ANGLE_ROUNDING).

**Guarantee.** ``valid`` means that along the whole motion no two wires touch or cross, no
wire touches the end-effector or an obstacle, every wire length stays within its limits and,
with the tension analysis on, the wires hold the platform (a capacity margin >= 0, proved
by its own rate bound, ``tensions.capacity.margin_rate``, as the others are by theirs).
It rests on a bound, not on samples: every margin item of ``analysis.margins`` is
1-Lipschitz in the displacement of the points it measures, and on a piece of length h
those move by at most ``(|dC| + lever theta) h`` (a chord is never longer than its arc), with
|dC| and theta per unit s and the item's lever of a turn (for the end-effector's items
|A_j - C|, its maximum over the segment's ends: |A_j - C(s)| is convex in s). A margin m with
values m0 and m1 at the piece's ends and rate r is therefore at least
``min(m0, m1, (m0 + m1 - r h) / 2)`` on the whole piece. A piece where every margin's bound
proves its item clear (``margins.proved_clear``: beyond its contact limit by the proof
allowance) is certified; otherwise it is halved, the new pose evaluated exactly, until
either a pose in violation is found or the piece is within ``resolution`` of motion (the
largest such displacement over the piece). There, a pair is tested for crossing on the
piece's chord with the exact test of the live monitor (``wires.crossing``: exact at
constant orientation, within ``|b| (theta h)^2 / 8`` of the arc otherwise), and any margin
still not proved is reported ``unresolved`` with its interval, unless it lies within
``resolution`` of a violation of the same item found on its segment (the pieces beside a
crossing cannot be proved clear either: they locate it). The check never says valid without
a proof for every piece.

**Violations** are reported where they start, in path order: a pair touching (at a pose)
or crossing (within a piece of at most ``resolution``), a wire touching the end-effector or
an obstacle, a length below or above its limits, a pose the wires cannot hold
(``not_held``), and unresolved intervals. A violation
that lasts is reported once, when it begins: a piece whose end is in violation and whose
start is not is halved too, until it is within ``resolution``, so that the violation's
``fraction`` (the first point found in it) and ``clear_until`` (the last point before,
found clear of the same item) are at most ``resolution`` of motion apart.
"""

from dataclasses import dataclass
import math
from typing import NamedTuple

import numpy as np

from wire_interference.analysis.evaluation import (ALLOWANCE, ANCHORS, ATTACHMENT_POINTS,
                                                   CAPACITY_BASE, CONSTANTS, DIAMETER,
                                                   evaluate_into,
                                                   ITEM_ANCHORED, ITEM_LEVERS, ITEM_LIMITS,
                                                   item_values_into, LENGTHS, MIN_LENGTHS, PAIRS,
                                                   PLATFORM_FRAME, POSE_FIELDS, PoseEvaluator,
                                                   POSITION, ROTATION, ROW_FRAMES, SCALE, SIZES,
                                                   VERDICT_FIELDS)
from wire_interference.analysis.margins import Item, proved_clear, turn_lever
from wire_interference.analysis.states import Labelled
from wire_interference.errors import InputError
from wire_interference.geometry.jit import floats_table, ints_table, kernel, rows
from wire_interference.geometry.layout import field, Layout
from wire_interference.geometry.rotation import quaternion_matrix_into, quaternion_to_matrix
from wire_interference.geometry.tolerances import (ANGLE_ROUNDING, QUATERNION_NORM_TOLERANCE,
                                                   TINY)
from wire_interference.tensions.capacity import (CAPACITY_ALLOWANCE, capacity_into, HELD,
                                                 MARGIN as CAPACITY_MARGIN, margin_rate,
                                                 output_size, SIZES as CAPACITY_SIZES,
                                                 STATE as CAPACITY_STATE, work_size)
from wire_interference.tensions.capacity import CONSTANTS as CAPACITY_CONSTANTS
from wire_interference.wires.crossing import pair_crossed

#: Default resolution: the largest motion (frame units, metres for the example robot) of a
#: piece that the check still subdivides to certify it.
DEFAULT_RESOLUTION = 1e-3
#: The most pieces one check evaluates; beyond, the rest of the path is ``unresolved``.
MAX_PIECES = 2_000_000
#: The most violations a report lists (a report says how many more there were).
MAX_VIOLATIONS = 1000
#: Halvings of one segment at most (2^-60 of a segment is below any resolution).
_DEPTH = 60
#: A record of the check (float64, a row per violation): its segment, the start and end
#: fraction of its piece, its ViolationKind, its item (a pair, a body row's wire, a length,
#: as ``check_path_into`` numbers them), its value, and the fraction of the segment's last
#: pose before it found clear of the item (-1: none, the path's first pose). Items are the
#: margin model's (``margins``: lengths, pairs, body rows).
RECORD = Layout(segment=1, start=1, end=1, kind=1, item=1, value=1, clear=1)
SEGMENT, START, END, KIND, ITEM, VALUE, CLEAR = range(len(RECORD.names))
#: The check's summary (float64): the smallest margin at an evaluated pose, its segment and
#: fraction, and how many unresolved intervals were found.
SUMMARY = Layout(min_margin_found=1, min_margin_segment=1, min_margin_fraction=1,
                 unresolved_count=1)
MIN_MARGIN_FOUND, MIN_MARGIN_SEGMENT, MIN_MARGIN_FRACTION, UNRESOLVED_COUNT = range(
    len(SUMMARY.names))


class PathArrays(NamedTuple):
    """
    The arrays of one check (``check_path_into``): the path, the resolution, the answers.

    ``positions`` (m, 3) and unit ``quaternions`` (m, 4); ``resolution`` and ``max_pieces``
    (module documentation); the kernel writes ``records`` (r, RECORD), ``summary``
    (SUMMARY), ``speeds`` (m - 1) each segment's largest displacement per unit s,
    ``waypoints`` (m) the smallest margin at each pose and ``violated`` (m) whether one is
    violated there.
    """

    positions: np.ndarray
    quaternions: np.ndarray
    resolution: float
    max_pieces: int
    records: np.ndarray
    summary: np.ndarray
    speeds: np.ndarray
    waypoints: np.ndarray
    violated: np.ndarray


class ViolationKind(Labelled):
    """What a violation is (the JSON and the node's report use the names)."""

    PAIR_TOUCHING = 0
    PAIR_CROSSING = 1
    END_EFFECTOR = 2
    OBSTACLE = 3
    LENGTH_BELOW = 4
    LENGTH_ABOVE = 5
    UNRESOLVED = 6
    NOT_HELD = 7


#: The kinds as the kernels' integer codes.
(PAIR_TOUCHING, PAIR_CROSSING, END_EFFECTOR, OBSTACLE, LENGTH_BELOW, LENGTH_ABOVE,
 UNRESOLVED, NOT_HELD) = (int(kind) for kind in ViolationKind)


@dataclass(frozen=True)
class PathViolation:
    """
    One violation: where it starts (segment, fraction; ``fraction_end`` for an interval).

    ``fraction`` is the first point of the segment found in violation (for a crossing, and
    an ``unresolved`` interval, the start of its piece) and ``clear_until`` the last point
    before it found clear of the same item (None before the path's first pose): the
    violation begins between the two, at most ``resolution`` of motion apart.
    ``subject`` is what it concerns, for every kind including ``unresolved``: ``pair``
    (``wires`` (i, j)), ``end_effector`` or ``obstacle`` (``wire``; ``obstacle`` names it),
    ``length`` (``wire``) or ``tensions``; ``value`` is the distance or margin at
    ``fraction`` (N for the tensions; for ``unresolved``, the bound that was not clear).
    ``position`` (3,) and ``quaternion`` (x, y, z, w) are the pose at ``fraction``.
    """

    segment: int
    fraction: float
    kind: ViolationKind
    value: float
    position: np.ndarray
    quaternion: np.ndarray
    subject: str
    wires: tuple = None
    wire: int = None
    obstacle: str = None
    fraction_end: float = None
    clear_until: float = None


@dataclass(frozen=True)
class PathReport:
    """
    The answer of ``check_path``.

    ``certified``: every piece was proved clear or a violation was found on it (no
    ``unresolved`` interval); ``valid``: certified and no violation. ``min_margin`` is the
    smallest geometric margin at the evaluated poses (pairs, bodies and lengths alike; 0 on
    a piece where two wires cross; not the tensions', in N) and ``min_margin_at`` its
    (segment, fraction); ``pieces`` is
    how many pieces were checked, ``waypoint_margins`` (m) the smallest margin at each pose
    of the path and ``waypoint_violated`` (m) whether one is violated there, and
    ``violations_left_out`` how many violations beyond MAX_VIOLATIONS were not listed.
    """

    valid: bool
    certified: bool
    violations: tuple
    min_margin: float
    min_margin_at: tuple
    segments_checked: int
    pieces: int
    waypoint_margins: np.ndarray
    waypoint_violated: np.ndarray
    violations_left_out: int = 0


def path_poses(positions, quaternions, labels=None):
    """
    Return (positions (m, 3), unit quaternions (m, 4)) of a path, or raise InputError.

    Refused, naming the pose (``labels[k]``, default ``pose k``): fewer than two poses, a
    non-finite value, a quaternion whose norm is 0 or further than QUATERNION_NORM_TOLERANCE
    from 1 (as the live monitor refuses it; one within the tolerance is normalised).
    """
    positions = np.asarray(positions, dtype=float)
    quaternions = np.asarray(quaternions, dtype=float)
    if positions.ndim != 2 or positions.shape[1] != 3:
        raise InputError('path', f'positions must be (m, 3), got shape {positions.shape}')
    if quaternions.shape != (len(positions), 4):
        raise InputError('path', f'quaternions must be ({len(positions)}, 4), got shape '
                                 f'{quaternions.shape}')
    if len(positions) < 2:
        raise InputError('path', f'{len(positions)} pose(s), at least 2 are needed')

    def name(k):
        return f'pose {k}' if labels is None else labels[k]
    bad = ~(np.isfinite(positions).all(axis=1) & np.isfinite(quaternions).all(axis=1))
    if bad.any():
        k = int(np.argmax(bad))
        raise InputError('path', f'{name(k)}: non-finite value in position '
                                 f'{positions[k].tolist()} or quaternion '
                                 f'{quaternions[k].tolist()}')
    norms = np.linalg.norm(quaternions, axis=1)
    off = np.abs(norms - 1.0) > QUATERNION_NORM_TOLERANCE
    if off.any():
        k = int(np.argmax(off))
        what = 'zero quaternion' if norms[k] == 0.0 else (
            f'quaternion {quaternions[k].tolist()} has norm {norms[k]:.6g}, more than '
            f'{QUATERNION_NORM_TOLERANCE:g} from 1')
        raise InputError('path', f'{name(k)}: {what}')
    return positions, quaternions / norms[:, None]


def check_path(robot, positions, quaternions, resolution=DEFAULT_RESOLUTION,
               max_pieces=MAX_PIECES, labels=None, evaluator=None):
    """
    Check the interpolated motion through poses (positions (m, 3), quaternions (m, 4)).

    Return a PathReport (see the module documentation for the model and the guarantee);
    raise InputError for a bad path (naming the pose by ``labels``, see ``path_poses``) or a
    resolution that is not a positive number. ``evaluator``: the robot's PoseEvaluator, when
    the caller has one (the live look-ahead), rather than a new one.
    """
    if not (isinstance(resolution, (int, float)) and math.isfinite(resolution)
            and resolution > 0.0):
        raise InputError('resolution', f'{resolution!r} is not a positive number')
    positions, quaternions = path_poses(positions, quaternions, labels)
    evaluator = PoseEvaluator(robot) if evaluator is None else evaluator
    arrays = PathArrays(positions, quaternions, float(resolution), int(max_pieces),
                        np.zeros((MAX_VIOLATIONS, RECORD.size({}))), np.zeros(SUMMARY.size({})),
                        np.zeros(len(positions) - 1), np.zeros(len(positions)),
                        np.zeros(len(positions), dtype=np.bool_))
    listed, total, pieces = check_path_into(evaluator.floats, evaluator.ints, arrays)
    records, summary, speeds = arrays.records, arrays.summary, arrays.speeds
    kept = _absorbed(records[:listed], speeds, resolution)
    unresolved = int(summary[UNRESOLVED_COUNT]) - (listed - len(kept))
    violations = tuple(_violation(robot, evaluator, positions, quaternions, row)
                       for row in kept)
    total -= listed - len(kept)
    return PathReport(
        valid=unresolved == 0 and total == 0, certified=unresolved == 0,
        violations=violations, min_margin=float(summary[MIN_MARGIN_FOUND]),
        min_margin_at=(int(summary[MIN_MARGIN_SEGMENT]), float(summary[MIN_MARGIN_FRACTION])),
        segments_checked=len(positions) - 1, pieces=int(pieces),
        waypoint_margins=arrays.waypoints, waypoint_violated=arrays.violated,
        violations_left_out=int(total - len(kept)))


def _absorbed(records, speeds, resolution):
    """
    Return the records without the unresolved intervals that lie next to a violation.

    Around a crossing or a contact found at a pose, the pieces just beside it cannot be
    proved clear of the same pair or body either (the margin rises from zero no faster than
    its bound): an unresolved interval of the same item within ``resolution`` of motion of
    such a violation on its segment is part of that violation's location, not a separate
    unknown.
    """
    found = records[records[:, KIND] != UNRESOLVED]
    keep = []
    for row in records:
        if row[KIND] == UNRESOLVED:
            near = found[(found[:, SEGMENT] == row[SEGMENT]) & (found[:, ITEM] == row[ITEM])]
            reach = resolution / max(speeds[int(row[SEGMENT])], TINY)
            if len(near) and np.any((near[:, START] <= row[END] + reach)
                                    & (near[:, END] >= row[START] - reach)):
                continue
        keep.append(row)
    return np.array(keep).reshape(-1, RECORD.size({}))


def subject_words(robot, violation):
    """Return what a violation is and what it concerns, naming wires as the robot does."""
    if violation.wires is not None:
        what = f'wires {robot.pair_name(*violation.wires)}'
    elif violation.subject == 'tensions':
        what = 'the tensions'
    else:
        what = f'wire {robot.wire_names[violation.wire]}'
        what += {'end_effector': ' against the end-effector', 'length': ' length',
                 'obstacle': f' against obstacle {violation.obstacle!r}'}[violation.subject]
    return f'{violation.kind.label} of {what}'


def describe(robot, violation):
    """Return one line saying what a violation is and where (``subject_words``, the place)."""
    where = f'segment {violation.segment} at {violation.fraction:.4f}'
    if violation.fraction_end is not None:
        where += f'-{violation.fraction_end:.4f}'
    if violation.clear_until is not None:
        where += f' (clear until {violation.clear_until:.4f})'
    return f'{subject_words(robot, violation)}, {where} (value {violation.value:.4g})'


def pose_along(positions, quaternions, segment, fraction):
    """Return (C (3,), unit quaternion (4,)) at ``fraction`` of ``segment`` of a path."""
    start, end = positions[segment], positions[segment + 1]
    q0, q1 = quaternions[segment], quaternions[segment + 1]
    out = np.empty(4)
    slerp_into(q0[0], q0[1], q0[2], q0[3], q1[0], q1[1], q1[2], q1[3], fraction, out)
    return start + fraction * (end - start), out


def path_margins(robot, positions, quaternions, samples_per_segment=20):
    """
    Return (segment, fraction, pair, body, length margins) at evenly spaced poses of a path.

    The smallest pair distance, body margin and length margin at each sample (NaN where the
    robot has no such figure): for plotting a path, never for deciding on it.
    """
    positions, quaternions = path_poses(positions, quaternions)
    evaluator = PoseEvaluator(robot)
    p, b = evaluator.sizes['p'], evaluator.sizes['b']
    rows = []
    for segment in range(len(positions) - 1):
        last = segment == len(positions) - 2
        for fraction in np.linspace(0.0, 1.0, samples_per_segment + 1)[:None if last else -1]:
            position, quaternion = pose_along(positions, quaternions, segment, fraction)
            report = evaluator.evaluate(position, quaternion_to_matrix(quaternion))
            rows.append((segment, fraction,
                         float(report.pair_distances.min()) if p else math.nan,
                         float(report.body_margins.min()) if b else math.nan,
                         float(report.length_margins.min())))
    return np.array(rows)


def _violation(robot, evaluator, positions, quaternions, row):
    """Return the PathViolation of a kernel record."""
    segment, fraction, end, value = int(row[SEGMENT]), row[START], row[END], row[VALUE]
    clear = None if row[CLEAR] < 0.0 else float(row[CLEAR])
    kind, item = ViolationKind(int(row[KIND])), int(row[ITEM])
    position, quaternion = pose_along(positions, quaternions, segment, fraction)
    subject, index = evaluator.items.subject(item)
    details = {}
    if subject == Item.PAIR:
        details['subject'] = 'pair'
        details['wires'] = tuple(int(w) for w in robot.pairs[index])
    elif subject == Item.TENSION:
        details['subject'] = 'tensions'
    elif subject == Item.BODY:
        body, wire = index
        obstacle = evaluator.body_rows[body].obstacle
        details['subject'] = 'end_effector' if obstacle is None else 'obstacle'
        details['wire'] = wire
        details['obstacle'] = obstacle
    else:
        details['subject'] = 'length'
        details['wire'] = index
    if kind == ViolationKind.UNRESOLVED:
        details['fraction_end'] = float(end)
    return PathViolation(segment, float(fraction), kind, float(value), position, quaternion,
                         clear_until=clear, **details)


@kernel(inline=True)
def quaternion_arc(ax, ay, az, aw, bx, by, bz, bw):
    """
    Return the arc between two unit quaternions on the unit sphere, b of the sign nearer a.

    Half the rotation angle between them, in [0, pi / 2], as ``2 atan2(|b - a|, |b + a|)``:
    well conditioned at every angle, where ``acos`` of the cosine loses half the digits
    near 0 (an angle of 1e-9 rad came out 0).
    """
    if ax * bx + ay * by + az * bz + aw * bw < 0.0:
        bx, by, bz, bw = -bx, -by, -bz, -bw
    apart = math.sqrt((bx - ax) ** 2 + (by - ay) ** 2 + (bz - az) ** 2 + (bw - aw) ** 2)
    along = math.sqrt((bx + ax) ** 2 + (by + ay) ** 2 + (bz + az) ** 2 + (bw + aw) ** 2)
    return 2.0 * math.atan2(apart, along)


@kernel(inline=True)
def slerp_into(ax, ay, az, aw, bx, by, bz, bw, s, out):
    """
    Write the slerp of two unit quaternions at s, along the shorter rotation, into out.

    Exact at every angle (its rate is constant, as the rate bounds assume): the weights
    ``sin((1 - s) arc) / sin(arc)`` and ``sin(s arc) / sin(arc)`` keep their digits for the
    smallest arcs; an arc of 0 means the two quaternions are equal.
    """
    if ax * bx + ay * by + az * bz + aw * bw < 0.0:
        bx, by, bz, bw = -bx, -by, -bz, -bw
    arc = quaternion_arc(ax, ay, az, aw, bx, by, bz, bw)
    if arc == 0.0:
        wa, wb = 1.0 - s, s
    else:
        sine = math.sin(arc)
        wa, wb = math.sin((1.0 - s) * arc) / sine, math.sin(s * arc) / sine
    x, y, z, w = wa * ax + wb * bx, wa * ay + wb * by, wa * az + wb * bz, wa * aw + wb * bw
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    out[0], out[1], out[2], out[3] = x / norm, y / norm, z / norm, w / norm


@kernel(inline=True)
def turn_bound(ax, ay, az, aw, bx, by, bz, bw):
    """
    Return a bound of the rotation angle from a to b (rad) that covers its rounding.

    Twice ``quaternion_arc``, grown by ANGLE_ROUNDING of itself and of a full turn: the
    rate of every point of the platform on a segment is at most its distance from C times
    this (module documentation).
    """
    return (2.0 * quaternion_arc(ax, ay, az, aw, bx, by, bz, bw)) * (1.0 + ANGLE_ROUNDING) + (
        2.0 * math.pi * ANGLE_ROUNDING)


@kernel
def _evaluate_at(floats, ints, positions, quaternions, segment, s, values, verdicts,
                 quaternion):
    """Evaluate the pose at s of a segment into ``values`` (POSE) and ``verdicts``."""
    fields = ints_table(ints, POSE_FIELDS)
    position = field(values, fields, POSITION)
    for axis in range(3):
        position[axis] = (positions[segment, axis] + s * (
            positions[segment + 1, axis] - positions[segment, axis]))
    a, c = quaternions[segment], quaternions[segment + 1]
    slerp_into(a[0], a[1], a[2], a[3], c[0], c[1], c[2], c[3], s, quaternion)
    quaternion_matrix_into(quaternion[0], quaternion[1], quaternion[2], quaternion[3],
                           field(values, fields, ROTATION))
    evaluate_into(floats, ints, values, verdicts, math.inf)


@kernel
def _margins_into(floats, ints, values, min_lengths, margins, bad, below, capacity):
    """
    Copy a pose's margins in the model's order (``item_values_into``) and their verdicts.

    ``bad`` marks an item in violation at this pose, ``below`` a wire shorter than its
    minimum. With the TENSION item (``margins`` one longer than the geometric items), the
    capacity margin is computed (``capacity``: a work array and an output of
    ``tensions.capacity``, the check's own) and is in violation when not held.
    """
    geometric = len(margins) - 1 if len(capacity[1]) else len(margins)
    item_values_into(floats, ints, values, margins[:geometric], bad[:geometric])
    fields = ints_table(ints, POSE_FIELDS)
    lengths = field(values, fields, LENGTHS)
    for k in range(len(below)):
        below[k] = lengths[k] < min_lengths[k]
    if geometric < len(margins):
        work, out = capacity
        capacity_into(floats, ints, CAPACITY_BASE, field(values, fields, POSITION),
                      rows(field(values, fields, ROTATION), 3), work, out)
        margins[geometric] = out[CAPACITY_MARGIN]
        bad[geometric] = out[CAPACITY_STATE] != HELD


@kernel
def check_path_into(floats, ints, path):
    """
    Check every segment of a path (module documentation); return (listed, total, pieces).

    ``path`` (PathArrays): ``records`` (r, RECORD) gets the violations in path order
    (segment, fraction, end fraction, ViolationKind, item, value, clear; items in the margin
    model's order: lengths, pairs, body rows), at most r of them, ``total`` counting all;
    ``summary`` the smallest margin at an evaluated pose, its segment and fraction, and the
    number of unresolved intervals. Once ``max_pieces`` pieces are spent no piece is halved
    any more: what is left unproved is reported unresolved.
    """
    positions, quaternions = path.positions, path.quaternions
    resolution, max_pieces = path.resolution, path.max_pieces
    records, summary, speeds = path.records, path.summary, path.speeds
    waypoints, violated = path.waypoints, path.violated
    n, p, b = ints_table(ints, SIZES)
    min_lengths = floats_table(floats, ints, MIN_LENGTHS)
    limits = floats_table(floats, ints, ITEM_LIMITS)
    allowance = floats_table(floats, ints, CONSTANTS)[ALLOWANCE]
    frames = ints_table(ints, ROW_FRAMES)
    size, verdict_size = ints_table(ints, POSE_FIELDS)[-1], ints_table(ints, VERDICT_FIELDS)[-1]
    geometric = n + p + b * n
    tension_sizes = ints_table(ints, CAPACITY_BASE + CAPACITY_SIZES)
    # The TENSION item, last, with the tension analysis on: its own work arrays, its limit
    # 0 and its allowance in N (``margins``).
    if len(tension_sizes):
        m, d = tension_sizes[0], tension_sizes[1]
        capacity = (np.empty(work_size(m, d)), np.empty(output_size(m)))
        items = geometric + 1
    else:
        capacity = (np.empty(0), np.empty(0))
        items = geometric
    item_limits, allowances = np.zeros(items), np.full(items, allowance)
    item_limits[:geometric] = limits
    if items > geometric:
        allowances[geometric] = floats_table(floats, ints, CAPACITY_BASE + CAPACITY_CONSTANTS)[
            CAPACITY_ALLOWANCE]
    # Each item's kind when a pose violates it (a length's: below or above, at the pose).
    kinds = np.empty(items, dtype=np.int64)
    kinds[:n] = LENGTH_ABOVE
    kinds[n:n + p] = PAIR_TOUCHING
    for row in range(b):
        kinds[n + p + row * n:n + p + (row + 1) * n] = (
            END_EFFECTOR if frames[row] == PLATFORM_FRAME else OBSTACLE)
    kinds[geometric:] = NOT_HELD
    left_values, left_flags = np.empty(size), np.zeros(verdict_size, dtype=np.int8)
    stack_s = np.empty(_DEPTH + 1)
    stack_values = np.empty((_DEPTH + 1, size))
    stack_flags = np.zeros((_DEPTH + 1, verdict_size), dtype=np.int8)
    left_margins, right_margins = np.empty(items), np.empty(items)
    left_bad, right_bad = np.zeros(items, dtype=np.bool_), np.zeros(items, dtype=np.bool_)
    below = np.zeros(n, dtype=np.bool_)
    rates, quaternion, motion = np.empty(items), np.empty(4), np.empty(2)
    shortest, pose_fields = np.empty(n), ints_table(ints, POSE_FIELDS)
    active = np.zeros(items, dtype=np.bool_)
    # The record of an item's unresolved interval that ends where the next piece starts
    # (-1: none), so that adjacent unresolved pieces make one interval.
    open_interval = np.full(items, -1)
    listed = total = pieces = 0
    summary[MIN_MARGIN_FOUND], summary[MIN_MARGIN_SEGMENT] = math.inf, 0.0
    summary[MIN_MARGIN_FRACTION], summary[UNRESOLVED_COUNT] = 0.0, 0.0
    _evaluate_at(floats, ints, positions, quaternions, 0, 0.0, left_values, left_flags,
                 quaternion)
    _margins_into(floats, ints, left_values, min_lengths, left_margins, left_bad, below,
                  capacity)
    listed, total = _sample_into(records, listed, total, active, left_bad, left_margins,
                                 below, kinds, 0, 0.0, -1.0, summary, n, geometric)
    waypoints[0], violated[0] = _waypoint(left_margins, left_bad, geometric)
    for segment in range(len(positions) - 1):
        fastest = _rates_into(floats, ints, positions, quaternions, segment, rates, motion)
        speeds[segment] = fastest
        left_s = 0.0
        depth = 0
        stack_s[0] = 1.0
        _evaluate_at(floats, ints, positions, quaternions, segment, 1.0, stack_values[0],
                     stack_flags[0], quaternion)
        while depth >= 0:
            right_s = stack_s[depth]
            right_values, right_flags = stack_values[depth], stack_flags[depth]
            _margins_into(floats, ints, right_values, min_lengths, right_margins, right_bad,
                          below, capacity)
            h = right_s - left_s
            pieces += 1
            if items > geometric:  # the tensions' rate: from the wires' lengths on the piece
                before = field(left_values, pose_fields, LENGTHS)
                after = field(right_values, pose_fields, LENGTHS)
                for k in range(n):
                    shortest[k] = _bound(before[k], after[k], rates[k], h)
                rates[geometric] = margin_rate(floats, ints, CAPACITY_BASE, motion[0],
                                               motion[1], shortest)
            fine = fastest * h <= resolution or depth == _DEPTH or pieces >= max_pieces
            halve = False
            for k in range(items):
                if fine or halve:
                    break
                # Not proved clear, or a violation begins on the piece: where, to within
                # the resolution.
                halve = (right_bad[k] and not left_bad[k]) or (
                    not (left_bad[k] or right_bad[k]) and not proved_clear(_bound(
                        left_margins[k], right_margins[k], rates[k], h), item_limits[k],
                        allowances[k]))
            if halve:
                # Not proved yet: halve the piece; the left half is checked first.
                depth += 1
                stack_s[depth] = 0.5 * (left_s + right_s)
                _evaluate_at(floats, ints, positions, quaternions, segment, stack_s[depth],
                             stack_values[depth], stack_flags[depth], quaternion)
                continue
            # The piece is done: proved clear, in violation at an end, or at its finest.
            for k in range(items):
                if left_bad[k] or right_bad[k]:
                    open_interval[k] = -1  # reported at its pose
                    continue
                bound = _bound(left_margins[k], right_margins[k], rates[k], h)
                if proved_clear(bound, item_limits[k], allowances[k]):
                    active[k] = False
                    open_interval[k] = -1
                elif n <= k < n + p and _crossed_on_chord(floats, ints, left_values,
                                                          right_values, k - n):
                    open_interval[k] = -1
                    listed, total = _record(records, listed, total, segment, left_s, right_s,
                                            PAIR_CROSSING, k, min(left_margins[k],
                                                                  right_margins[k]), left_s)
                    # The wires meet on the piece: their distance is zero there.
                    if summary[MIN_MARGIN_FOUND] > 0.0:
                        summary[MIN_MARGIN_FOUND], summary[MIN_MARGIN_SEGMENT] = 0.0, segment
                        summary[MIN_MARGIN_FRACTION] = left_s
                elif open_interval[k] >= 0:
                    records[open_interval[k], END] = right_s
                    records[open_interval[k], VALUE] = min(records[open_interval[k], VALUE],
                                                           bound)
                else:
                    open_interval[k] = listed if listed < len(records) else -1
                    summary[UNRESOLVED_COUNT] += 1
                    listed, total = _record(records, listed, total, segment, left_s, right_s,
                                            UNRESOLVED, k, bound, left_s)
            listed, total = _sample_into(records, listed, total, active, right_bad,
                                         right_margins, below, kinds, segment, right_s,
                                         left_s, summary, n, geometric)
            if depth == 0:
                waypoints[segment + 1], violated[segment + 1] = _waypoint(
                    right_margins, right_bad, geometric)
            left_s = right_s
            left_values[:] = right_values
            left_flags[:] = right_flags
            left_margins[:] = right_margins
            left_bad[:] = right_bad
            depth -= 1
        # An unresolved interval does not run on across a waypoint (it names one segment).
        open_interval[:] = -1
    return listed, total, pieces


@kernel(inline=True)
def _waypoint(margins, bad, geometric):
    """Return the smallest geometric margin at a pose and whether an item is violated."""
    smallest, violated = math.inf, False
    for k in range(len(margins)):
        if k < geometric:
            smallest = min(smallest, margins[k])
        violated = violated or bad[k]
    return smallest, violated


@kernel(inline=True)
def _bound(left, right, rate, h):
    """Return the lower bound of a margin with these end values and rate on a piece of h."""
    return min(left, right, 0.5 * (left + right - rate * h))


@kernel
def _rates_into(floats, ints, positions, quaternions, segment, rates, motion):
    """
    Fill each geometric item's rate per unit s on a segment (module documentation).

    Return the largest displacement rate, which decides when a piece is within the
    resolution; ``motion`` gets C's rate and the turn's (rad) per unit s.
    """
    n, p, b = ints_table(ints, SIZES)
    anchors = rows(floats_table(floats, ints, ANCHORS), 3)
    levers = floats_table(floats, ints, ITEM_LEVERS)
    anchored = ints_table(ints, ITEM_ANCHORED)
    dx = positions[segment + 1, 0] - positions[segment, 0]
    dy = positions[segment + 1, 1] - positions[segment, 1]
    dz = positions[segment + 1, 2] - positions[segment, 2]
    step = math.sqrt(dx * dx + dy * dy + dz * dz)
    a, c = quaternions[segment], quaternions[segment + 1]
    theta = turn_bound(a[0], a[1], a[2], a[3], c[0], c[1], c[2], c[3])
    motion[0], motion[1] = step, theta
    fastest = 0.0
    for k in range(n + p + b * n):
        far = 0.0
        if anchored[k]:
            wire = (k - n - p) % n
            for end in range(2):
                ex = anchors[wire, 0] - positions[segment + end, 0]
                ey = anchors[wire, 1] - positions[segment + end, 1]
                ez = anchors[wire, 2] - positions[segment + end, 2]
                far = max(far, math.sqrt(ex * ex + ey * ey + ez * ez))
        rates[k] = step + theta * turn_lever(levers[k], anchored[k], far)
        fastest = max(fastest, rates[k])
    return fastest


@kernel
def _crossed_on_chord(floats, ints, left, right, k):
    """Whether pair k's wires pass through each other on the chord between two poses."""
    n = ints_table(ints, SIZES)[0]
    anchors = rows(floats_table(floats, ints, ANCHORS), 3)
    pairs = rows(ints_table(ints, PAIRS), 2)
    constants = floats_table(floats, ints, CONSTANTS)
    touch = floats_table(floats, ints, ITEM_LIMITS)[n + k] + constants[DIAMETER]
    fields = ints_table(ints, POSE_FIELDS)
    return pair_crossed(anchors, rows(field(left, fields, ATTACHMENT_POINTS), 3),
                        rows(field(right, fields, ATTACHMENT_POINTS), 3),
                        field(left, fields, POSITION), field(right, fields, POSITION),
                        pairs[k, 0], pairs[k, 1], touch, constants[SCALE])


@kernel(inline=True)
def _record(records, listed, total, segment, start, end, kind, item, value, clear):
    """Append a record (if there is room); return the new (listed, total)."""
    if listed < len(records):
        records[listed, SEGMENT], records[listed, START], records[listed, END] = (
            segment, start, end)
        records[listed, KIND], records[listed, ITEM], records[listed, VALUE] = kind, item, value
        records[listed, CLEAR] = clear
        listed += 1
    return listed, total + 1


@kernel
def _sample_into(records, listed, total, active, bad, margins, below, kinds, segment, s,
                 before, summary, n, geometric):
    """
    Record the violations that start at an evaluated pose; track the smallest margin.

    ``before`` is the fraction of the pose evaluated before it on the segment (-1: none);
    the smallest margin is of the ``geometric`` items (the tensions' is in N).
    """
    for k in range(len(margins)):
        if k < geometric and margins[k] < summary[MIN_MARGIN_FOUND]:
            summary[MIN_MARGIN_FOUND], summary[MIN_MARGIN_SEGMENT] = margins[k], segment
            summary[MIN_MARGIN_FRACTION] = s
        if bad[k] and not active[k]:
            kind = kinds[k]
            if k < n:
                kind = LENGTH_BELOW if below[k] else LENGTH_ABOVE
            listed, total = _record(records, listed, total, segment, s, s, kind, k,
                                    margins[k], before)
        active[k] = bad[k]
    return listed, total
