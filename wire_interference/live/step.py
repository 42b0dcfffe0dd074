"""
The monitor's per-pose kernel and its arrays: check, evaluate, cross and judge one pose.

One compiled kernel, ``monitor_step``, does all of a pose in the monitor's own arrays
(``StepArrays``): two buffers for the poses, the newest and the one before it (POSE and
VERDICTS of the evaluation, this module's JUDGEMENT and INPUTS), taken in turn, and the
MEMORY kept from pose to pose. Nothing is allocated per pose.

- A pose is refused (its code says why, in this order) when a value is not finite, C lies
  farther than the reach from the anchors' centre, its quaternion is not a rotation
  (``geometry.rotation.quaternion_problem``; a nearly unit one is normalised), its stamp is
  not finite or zero, or it differs from the clock by more than the skew (0: no check).
- An accepted pose is evaluated (``analysis.evaluation.evaluate_into``); with BRIDGED, the
  motion from the other buffer's pose is checked for crossings
  (``wires.crossing.pair_crossed``), latched in the memory until the monitor's reset; with
  the tension analysis on, its tensions are computed (``tensions.capacity.capacity_into``),
  or with DEFERRED carried from the newest computed for an earlier pose; then the pose is
  judged (``states_into``, by ``analysis.states``' rules): every pair's State,
  every status's Level.
- Its code then carries INTERFERENCE, LEVELS_CHANGED (levels other than those published),
  NEWLY_CROSSED and ESCALATION (``escalates``: what ``live.publication`` sends at once).
"""

import math

import numpy as np

from wire_interference.analysis.evaluation import (ANCHORS, ATTACHMENT_POINTS, BODY_INTERFERING,
                                                   BODY_MARGINS, CAPACITY_BASE, CONSTANTS,
                                                   DIAMETER, evaluate_into, ITEM_LIMITS,
                                                   LENGTH_MARGINS, LENGTHS,
                                                   PAIR_DISTANCES, PAIR_INTERFERING, PAIRS,
                                                   POSE, POSE_FIELDS, PoseReport, POSITION,
                                                   ROTATION, SCALE, SIZES, TABLE_COUNT,
                                                   VERDICT_FIELDS, VERDICTS)
from wire_interference.analysis.path_check import turn_bound
from wire_interference.analysis.states import (capacity_level, contact_state, CROSSED_CODE,
                                               ERROR_LEVEL, length_level, length_state,
                                               OK_LEVEL, state_level, summary_level)
from wire_interference.geometry.jit import entry, floats_table, ints_table, kernel, pack, rows
from wire_interference.geometry.layout import field, Layout
from wire_interference.geometry.rotation import quaternion_matrix_into, QUATERNION_OK
from wire_interference.geometry.rotation import quaternion_problem
from wire_interference.geometry.tolerances import MAX_REACH, QUATERNION_NORM_TOLERANCE
from wire_interference.tensions.capacity import (capacity_into, carried_into,
                                                 DISTRIBUTED, MARGIN, output_size, RESULT_SIZE,
                                                 STATE as CAPACITY_STATE, WORK)
from wire_interference.wires.crossing import pair_crossed

#: The monitor's limits (float64): the anchors' centre, the reach, the quaternion tolerance,
#: the stamp skew, the warning distance and capacity, and the oldest tensions a pose may
#: carry (s, the pose timeout: see DEFERRED).
LIMITS = Layout(centre=3, reach=1, norm_tolerance=1, skew=1, warning_distance=1,
                warning_capacity=1, tension_age=1)
(CENTRE, REACH, NORM_TOLERANCE, SKEW, WARNING_DISTANCE, WARNING_CAPACITY,
 TENSION_AGE) = range(len(LIMITS.names))
#: What a pose came with, besides C (in POSE): its quaternion (x, y, z, w), its stamp and
#: the monitor's clock when it came (float64), so that it can be judged again.
INPUTS = Layout(quaternion=4, stamp=1, arrival=1)
QUATERNION, STAMP, ARRIVAL = range(len(INPUTS.names))
#: A pose's judgement (int8): the pairs' States (latched crossings included), then the
#: Levels of the statuses: each pair's, each wire's bodies' (``w`` = n when the robot has
#: bodies, else none), the lengths', the tensions' (``t`` = 1 with the tension analysis on,
#: else none) and the summary's, in the statuses' order.
JUDGEMENT = Layout(pair_states='p', pair_levels='p', body_levels='w', length_level=1,
                   tension_level='t', summary_level=1)
PAIR_STATES, PAIR_LEVELS, BODY_LEVELS, LENGTH_LEVEL, TENSION_LEVEL, SUMMARY_LEVEL = range(
    len(JUDGEMENT.names))
#: What the monitor keeps from pose to pose (int8): the latched crossings, the Levels of the
#: statuses as last published (``live.published``), and the worst Level of each status since
#: the window of the status publication began (``live.publication``).
MEMORY = Layout(latched='p', published='levels', worst='levels')
LATCHED, PUBLISHED, WORST = range(len(MEMORY.names))
#: What a pose's tensions say of the pose they were computed for, after their output
#: (``tensions.capacity.capacity_into``): its stamp, C, unit quaternion and wire lengths.
TENSION_POSE = Layout(tension_stamp=1, tension_position=3, tension_quaternion=4,
                      tension_lengths='n')
TENSION_STAMP, TENSION_POSITION, TENSION_QUATERNION, TENSION_LENGTHS = range(
    len(TENSION_POSE.names))
_TENSION_OFFSETS = TENSION_POSE.offsets({'n': 0})  # the lengths come last
#: The monitor's two arrays, as the kernel takes them: the floats (its limits, each wire's
#: move since the pose before, two pose buffers, their inputs and their tensions, the newest
#: tensions computed and each wire's shortest length on a motion) and the bytes (its memory,
#: then two buffers of verdicts and of judgements); buffer k is the newest pose or the one
#: before it, in turn. Tensions, with the tension analysis on (else none), are an output of
#: ``capacity_into`` and the TENSION_POSE of the pose it was computed for.
FLOATS = Layout(limit_values=LIMITS.size({}), moves='n', poses=(2, 'pose'),
                input_buffers=(2, INPUTS.size({})), capacities=(2, 'capacity'),
                newest_tensions='capacity', shortest='n')
BYTES = Layout(memory_bytes='memory', verdict_buffers=(2, 'verdicts'),
               judgement_buffers=(2, 'judgement'))
LIMIT_VALUES, MOVES, POSES, INPUT_BUFFERS, CAPACITIES, NEWEST_TENSIONS, SHORTEST = range(
    len(FLOATS.names))
MEMORY_BYTES, VERDICT_BUFFERS, JUDGEMENT_BUFFERS = range(len(BYTES.names))
#: The monitor's own tables, after the evaluator's in its pack (the tension analysis' among
#: those, from CAPACITY_BASE): its floats (FLOATS), and the field offsets of its layouts.
STATE, FLOAT_FIELDS, BYTE_FIELDS, JUDGEMENT_FIELDS, MEMORY_FIELDS = range(TABLE_COUNT,
                                                                          TABLE_COUNT + 5)
_LIMIT_OFFSETS = LIMITS.offsets({})
_INPUT_OFFSETS = INPUTS.offsets({})
#: ``monitor_step``'s flags: the buffer to fill (the other holds the pose before), whether
#: the motion from that pose is checked for crossings, whether a callback error is latched,
#: and whether the tensions are deferred: a pose is then judged on the newest tensions
#: computed (by ``install_tensions``, or at a pose), and their bounds over the motion from
#: their pose (``tensions.capacity.carried_into``), when that pose is stamped at most the
#: tension age before it, and has its own computed otherwise.
SPARE, BRIDGED, ERRORS, DEFERRED = 1, 2, 4, 8

#: What ``monitor_step`` finds wrong with a pose (QUATERNION_* codes plus QUATERNION_BASE),
#: in the order it checks; an accepted pose's code carries the flags below.
(ACCEPTED, POSITION_NOT_FINITE, POSITION_UNREACHABLE, STAMP_NOT_FINITE, STAMP_ZERO,
 STAMP_SKEWED) = range(6)
QUATERNION_BASE = 10
#: Flags of an accepted pose's code: it interferes (or a crossing is latched), its levels
#: differ from those published, a crossing was latched at it, and an escalation
#: (``escalates``).
INTERFERENCE, LEVELS_CHANGED, NEWLY_CROSSED, ESCALATION = 1 << 8, 1 << 9, 1 << 10, 1 << 11
REFUSAL = (1 << 8) - 1


class PoseUpdate:
    """
    The outcome of an accepted pose: its report, the pairs' State codes, its verdict.

    ``report`` (``analysis.evaluation.PoseReport``) has every figure of the pose;
    ``pair_states`` (p,) the States with latched crossings; ``pair_levels``, ``body_levels``,
    ``length_level`` and ``summary_level`` the Levels of the statuses; ``newly_crossed`` the
    pairs whose wires passed through each other since the previous pose; ``levels_changed``
    that the levels differ from the statuses last published. With the tension analysis on,
    ``tension_buffer`` holds the pose's output of ``tensions.capacity.capacity_into``,
    ``capacity`` (``tension_state``, ``capacity_margin``, ``tensions``; empty when the
    analysis is off), then the TENSION_POSE of the pose it was computed for
    (``tension_stamp``: this pose's, or with DEFERRED tensions an earlier one's, from whose
    output this pose's state and margins are bounds: ``tensions.capacity.carried_into``),
    and ``tension_level`` is its Level.

    An update of a monitor is a view of one of its two buffers: it holds until the monitor's
    next pose, which may reuse its buffer; ``copy()`` keeps one for longer.
    """

    __slots__ = ('report', 'judgement', 'fields', 'sizes', 'code', 'newly_crossed',
                 'tension_buffer', 'capacity')

    def __init__(self, report, judgement, sizes, tension_buffer):
        self.report, self.judgement, self.sizes = report, judgement, sizes
        self.fields = JUDGEMENT.views(judgement, sizes)
        self.code, self.newly_crossed = 0, ()
        self.tension_buffer = tension_buffer
        self.capacity = tension_buffer[:output_size(sizes['n']) if len(tension_buffer) else 0]

    interference = property(lambda self: bool(self.code & INTERFERENCE),
                            doc='Any pair or wire interfering, or a crossing latched.')
    levels_changed = property(lambda self: bool(self.code & LEVELS_CHANGED),
                              doc='The levels differ from the statuses last published.')
    min_margin = property(lambda self: self.report.min_margin, doc='The smallest margin.')
    position = property(lambda self: self.report.position, doc='C (3,).')
    rotation = property(lambda self: self.report.rotation, doc='R (3, 3).')
    pair_states = property(lambda self: self.fields['pair_states'], doc='States (p,).')
    pair_levels = property(lambda self: self.fields['pair_levels'], doc='Levels (p,).')
    body_levels = property(lambda self: self.fields['body_levels'], doc='Levels (w,).')
    length_level = property(lambda self: int(self.fields['length_level'][0]),
                            doc='The level of the lengths.')
    summary_level = property(lambda self: int(self.fields['summary_level'][0]),
                             doc='The level of the summary.')

    @property
    def tension_level(self):
        """Return the level of the tensions (None: the analysis is off)."""
        level = self.fields['tension_level']
        return int(level[0]) if len(level) else None

    @property
    def tension_state(self):
        """Return the tensions' state code (``tensions.capacity``; None: off)."""
        return int(self.capacity[CAPACITY_STATE]) if len(self.capacity) else None

    @property
    def capacity_margin(self):
        """Return the capacity margin in N (-inf when singular; None: off)."""
        return float(self.capacity[MARGIN]) if len(self.capacity) else None

    @property
    def tension_stamp(self):
        """Return the stamp (s) of the pose whose tensions this one carries (None: off)."""
        if not len(self.tension_buffer):
            return None
        return float(self.tension_buffer[len(self.capacity) + _TENSION_OFFSETS[TENSION_STAMP]])

    @property
    def tensions(self):
        """Return the tension distribution (n,) in N, a view; None: none, or off."""
        if not len(self.capacity) or not self.capacity[DISTRIBUTED]:
            return None
        return self.capacity[RESULT_SIZE:RESULT_SIZE + len(self.report.lengths)]

    @property
    def levels(self):
        """Return the Levels of the statuses, in their order (a view)."""
        return self.judgement[len(self.pair_states):]

    def copy(self):
        """Return an update of the same pose with arrays of its own."""
        report = self.report
        update = PoseUpdate(PoseReport(report.evaluator, report.values.copy(),
                                       report.verdicts.copy()),
                            self.judgement.copy(), self.sizes, self.tension_buffer.copy())
        update.code, update.newly_crossed = self.code, self.newly_crossed
        return update


def step_sizes(evaluator):
    """Return the sizes of the monitor's layouts for an evaluator's robot."""
    n, p, b = evaluator.sizes['n'], evaluator.sizes['p'], evaluator.sizes['b']
    t = 0 if evaluator.robot.statics is None else 1
    sizes = dict(evaluator.sizes, w=n if b else 0, t=t,
                 capacity=t * (output_size(n) + TENSION_POSE.size({'n': n})))
    sizes.update(levels=JUDGEMENT.size(sizes) - p, pose=POSE.size(sizes),
                 verdicts=VERDICTS.size(sizes), judgement=JUDGEMENT.size(sizes))
    sizes['memory'] = MEMORY.size(sizes)
    return sizes


class StepArrays:
    """
    The arrays of one monitor's kernel, of its robot and settings, and the calls into them.

    ``memory`` is the MEMORY by field (latched as booleans); ``updates`` the two buffers'
    PoseUpdates.
    """

    def __init__(self, evaluator, settings):
        robot = evaluator.robot
        self.sizes = sizes = step_sizes(evaluator)
        # The pack is the monitor's own copy: the capacity's work arrays among its tables too.
        self._floats, self._ints = pack(evaluator.tables + [
            np.zeros(FLOATS.size(sizes))] + [offsets.astype(np.int64) for offsets in (
                FLOATS.offsets(sizes), BYTES.offsets(sizes), JUDGEMENT.offsets(sizes),
                MEMORY.offsets(sizes))])
        state = self._floats[self._ints[2 * STATE]:self._ints[2 * STATE + 1]]
        self._bytes = np.zeros(BYTES.size(sizes), dtype=np.int8)
        floats, marks = FLOATS.views(state, sizes), BYTES.views(self._bytes, sizes)
        limits = LIMITS.views(floats['limit_values'], {})
        limits['centre'][:] = robot.anchors.mean(axis=0)
        #: How far from the anchors' centre a pose may lie (MAX_REACH lengths and sizes).
        self.reach = MAX_REACH * (float(robot.max_lengths.max()) + robot.scale)
        limits['reach'][0] = self.reach
        limits['norm_tolerance'][0] = QUATERNION_NORM_TOLERANCE
        limits['skew'][0] = settings.max_stamp_skew
        limits['warning_distance'][0] = settings.warning_distance
        limits['warning_capacity'][0] = settings.warning_capacity
        limits['tension_age'][0] = settings.pose_timeout
        self._newest = floats['newest_tensions']
        self._stamp_at = output_size(robot.wire_count) + _TENSION_OFFSETS[TENSION_STAMP]
        if len(self._newest):  # none yet: the first pose computes its own
            self._newest[self._stamp_at] = math.nan
        self.memory = MEMORY.views(marks['memory_bytes'], sizes)
        self.memory['latched'] = self.memory['latched'].view(np.bool_)
        self._inputs = [INPUTS.views(floats['input_buffers'][k], {}) for k in range(2)]
        self.updates = tuple(
            PoseUpdate(PoseReport(evaluator, floats['poses'][k], marks['verdict_buffers'][k]),
                       marks['judgement_buffers'][k], sizes, floats['capacities'][k])
            for k in range(2))

    def step(self, flags, x, y, z, qx, qy, qz, qw, stamp, now):
        """Check, evaluate and judge one pose into buffer ``flags & SPARE``; return its code."""
        return _step(self._floats, self._ints, self._bytes, flags, x, y, z, qx, qy, qz, qw,
                     stamp, now)

    def install_tensions(self, tensions):
        """
        Make ``tensions`` (an output and its TENSION_POSE) the newest, unless they are older.

        For DEFERRED tensions: the caller holds the monitor's lock around this and ``step``.
        """
        newest, at = self._newest, self._stamp_at
        if tensions[at] <= newest[at]:
            return False
        newest[:] = tensions
        return True

    def judge(self, k, errors):
        """Judge the pose of buffer k again (after a reset, or an error); return the latch."""
        return states_into(self._floats, self._ints, self._bytes, k, errors)

    def inputs(self, k):
        """Return (C, quaternion, stamp, arrival) of the pose in buffer k."""
        inputs = self._inputs[k]
        return (tuple(self.updates[k].position.tolist()), tuple(inputs['quaternion'].tolist()),
                float(inputs['stamp'][0]), float(inputs['arrival'][0]))


@kernel(inline=True)
def _half(buffers, k):
    """Return buffer k (0 or 1) of a field that holds two buffers one after the other."""
    size = len(buffers) // 2
    return buffers[k * size:(k + 1) * size]


@kernel(inline=True)
def _float_buffer(floats, ints, which, k):
    """Return buffer k (0 or 1) of the monitor's poses or inputs (``which``)."""
    return _half(field(floats_table(floats, ints, STATE), ints_table(ints, FLOAT_FIELDS),
                       which), k)


@kernel(inline=True)
def _buffer(marks, ints, which, k):
    """Return buffer k (0 or 1) of the monitor's verdicts or judgements (``which``)."""
    return _half(field(marks, ints_table(ints, BYTE_FIELDS), which), k)


@kernel(inline=True)
def _memory(marks, ints):
    """Return the monitor's memory (MEMORY) in its bytes."""
    return field(marks, ints_table(ints, BYTE_FIELDS), MEMORY_BYTES)


@kernel
def _crossings_into(floats, ints, previous, values, moves, marks):
    """
    Latch the pairs whose wires passed through each other; return whether one was.

    Each wire point moves by at most its attachment point's displacement (``moves``, filled
    here), so only a pair whose previous distance is within the two displacements (and the
    contact) of touching can have met on the way (``wires.crossing.pair_crossed``).
    """
    n, p, b = ints_table(ints, SIZES)
    anchors = rows(floats_table(floats, ints, ANCHORS), 3)
    pairs = rows(ints_table(ints, PAIRS), 2)
    constants = floats_table(floats, ints, CONSTANTS)
    limits = floats_table(floats, ints, ITEM_LIMITS)
    fields = ints_table(ints, POSE_FIELDS)
    before = rows(field(previous, fields, ATTACHMENT_POINTS), 3)
    after = rows(field(values, fields, ATTACHMENT_POINTS), 3)
    start, end = field(previous, fields, POSITION), field(values, fields, POSITION)
    distances = field(previous, fields, PAIR_DISTANCES)
    latched = field(_memory(marks, ints), ints_table(ints, MEMORY_FIELDS), LATCHED)
    for k in range(n):
        moves[k] = math.sqrt((after[k, 0] - before[k, 0]) ** 2
                             + (after[k, 1] - before[k, 1]) ** 2
                             + (after[k, 2] - before[k, 2]) ** 2)
    newly = False
    for k in range(p):
        i, j = pairs[k, 0], pairs[k, 1]
        touch = limits[n + k]
        if latched[k] or distances[k] - moves[i] - moves[j] > touch:
            continue
        if pair_crossed(anchors, before, after, start, end, i, j, touch + constants[DIAMETER],
                        constants[SCALE]):
            latched[k] = True
            newly = True
    return newly


@kernel
def _tensions_into(floats, ints, flags, values, qx, qy, qz, qw, stamp, tensions, oldest):
    """
    Write a pose's tensions (``tensions``: output and TENSION_POSE) with its figures in values.

    With DEFERRED and the newest tensions computed for a pose stamped at most ``oldest``
    seconds before it, bounds from them (``carried_into``); otherwise its own, computed
    (``capacity_into``), which with DEFERRED become the newest, its TENSION_POSE recorded
    (without, only its stamp: nothing else reads it). ``qx`` .. ``qw``: its quaternion.
    """
    n = ints_table(ints, SIZES)[0]
    state = floats_table(floats, ints, STATE)
    state_fields = ints_table(ints, FLOAT_FIELDS)
    fields = ints_table(ints, POSE_FIELDS)
    position, lengths = field(values, fields, POSITION), field(values, fields, LENGTHS)
    newest = field(state, state_fields, NEWEST_TENSIONS)
    size = output_size(n)
    output, pose, computed = tensions[:size], tensions[size:], newest[size:]
    at_stamp, at_position, at_quaternion, at_lengths = (
        _TENSION_OFFSETS[TENSION_STAMP], _TENSION_OFFSETS[TENSION_POSITION],
        _TENSION_OFFSETS[TENSION_QUATERNION], _TENSION_OFFSETS[TENSION_LENGTHS])
    deferred = flags & DEFERRED != 0
    if deferred:
        norm = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
        qx, qy, qz, qw = qx / norm, qy / norm, qz / norm, qw / norm
    age = stamp - computed[at_stamp]  # not a number before the first tensions
    if deferred and 0.0 <= age <= oldest:
        before = computed[at_position:at_position + 3]
        q = computed[at_quaternion:at_quaternion + 4]
        step = math.sqrt((position[0] - before[0]) ** 2 + (position[1] - before[1]) ** 2
                         + (position[2] - before[2]) ** 2)
        carried_into(floats, ints, CAPACITY_BASE, newest[:size], step,
                     turn_bound(q[0], q[1], q[2], q[3], qx, qy, qz, qw),
                     computed[at_lengths:at_lengths + n], lengths,
                     field(state, state_fields, SHORTEST), output)
        pose[:] = computed
        return
    capacity_into(floats, ints, CAPACITY_BASE, position, rows(field(values, fields, ROTATION), 3),
                  floats_table(floats, ints, CAPACITY_BASE + WORK), output)
    pose[at_stamp] = stamp
    if not deferred:
        return
    for axis in range(3):
        pose[at_position + axis] = position[axis]
    at = at_quaternion
    pose[at], pose[at + 1], pose[at + 2], pose[at + 3] = qx, qy, qz, qw
    for k in range(n):
        pose[at_lengths + k] = lengths[k]
    newest[:] = tensions


@kernel
def states_into(floats, ints, marks, k, errors):
    """
    Write the judgement of the pose in buffer k: the pairs' States, the statuses' Levels.

    The rules are ``analysis.states``'; a latched crossing (the memory) makes its pair
    CROSSED, ``errors`` the summary ERROR (``summary_level``). Return whether a crossing is
    latched.
    """
    n, p, b = ints_table(ints, SIZES)
    state = floats_table(floats, ints, STATE)
    limits = field(state, ints_table(ints, FLOAT_FIELDS), LIMIT_VALUES)
    warning = limits[_LIMIT_OFFSETS[WARNING_DISTANCE]]
    values = _float_buffer(floats, ints, POSES, k)
    fields, marks_fields = ints_table(ints, POSE_FIELDS), ints_table(ints, VERDICT_FIELDS)
    verdicts = _buffer(marks, ints, VERDICT_BUFFERS, k)
    judgement = _buffer(marks, ints, JUDGEMENT_BUFFERS, k)
    judged = ints_table(ints, JUDGEMENT_FIELDS)
    latched = field(_memory(marks, ints), ints_table(ints, MEMORY_FIELDS), LATCHED)
    contacts = field(verdicts, marks_fields, PAIR_INTERFERING)
    distances = field(values, fields, PAIR_DISTANCES)
    states = field(judgement, judged, PAIR_STATES)
    pair_levels = field(judgement, judged, PAIR_LEVELS)
    worst, any_latched = 0, False
    for m in range(p):
        state_code = (CROSSED_CODE if latched[m]
                      else contact_state(contacts[m], distances[m], warning))
        states[m] = state_code
        pair_levels[m] = state_level(state_code)
        worst = max(worst, pair_levels[m])
        any_latched = any_latched or latched[m] != 0
    if b:
        body_levels = field(judgement, judged, BODY_LEVELS)
        body_contacts = field(verdicts, marks_fields, BODY_INTERFERING)
        body_margins = field(values, fields, BODY_MARGINS)
        for w in range(n):
            level = 0
            for row in range(b):
                # A margin left as a bound (negative, see the evaluation) is beyond warning.
                level = max(level, state_level(contact_state(
                    body_contacts[row * n + w], abs(body_margins[row * n + w]), warning)))
            body_levels[w] = level
            worst = max(worst, level)
    margins = field(values, fields, LENGTH_MARGINS)
    level = 0
    for w in range(n):
        level = max(level, length_level(length_state(margins[w], warning)))
    field(judgement, judged, LENGTH_LEVEL)[0] = level
    tension_level = field(judgement, judged, TENSION_LEVEL)
    if len(tension_level):
        capacity = _float_buffer(floats, ints, CAPACITIES, k)
        tension_level[0] = capacity_level(capacity[CAPACITY_STATE], capacity[MARGIN],
                                          limits[_LIMIT_OFFSETS[WARNING_CAPACITY]])
        level = max(level, tension_level[0])
    field(judgement, judged, SUMMARY_LEVEL)[0] = summary_level(max(worst, level), errors)
    return any_latched


@kernel(inline=True)
def escalates(levels, published):
    """
    Return whether levels escalate from those published: the rule of ``live.publication``.

    A status above its published level at ERROR or worse, or the summary (the last) above a
    published OK.
    """
    summary = len(levels) - 1
    for k in range(len(levels)):
        if levels[k] > published[k] and (levels[k] >= ERROR_LEVEL or (
                k == summary and published[k] <= OK_LEVEL)):
            return True
    return False


#: The types of ``monitor_step``, compiled when the module is imported (after the kernels
#: it calls): the monitor's pack, its bytes, its flags, then the pose's numbers.
STEP_SIGNATURE = ('int64(float64[::1], int64[::1], int8[::1], int64, float64, float64, '
                  'float64, float64, float64, float64, float64, float64, float64)')


@kernel(signature=STEP_SIGNATURE)
def monitor_step(floats, ints, marks, flags, x, y, z, qx, qy, qz, qw, stamp, now):
    """
    Check, evaluate and judge one pose into buffer ``flags & SPARE``; return its code.

    The code is ACCEPTED with the flags INTERFERENCE, LEVELS_CHANGED, NEWLY_CROSSED and
    ESCALATION, or why the pose is refused (checked in this order; then nothing else is
    done). For an accepted pose the buffer gets the pose's figures and verdicts
    (``evaluate_into``), its inputs and its judgement (``states_into``); the motion from
    the other buffer's pose, with BRIDGED, is checked for crossings, which stay latched in
    the memory. ``floats`` and ``ints`` are the monitor's pack (its state among them),
    ``marks`` its bytes.
    """
    spare = flags & SPARE
    limit_fields = _LIMIT_OFFSETS
    state = floats_table(floats, ints, STATE)
    state_fields = ints_table(ints, FLOAT_FIELDS)
    limits = field(state, state_fields, LIMIT_VALUES)
    cx, cy, cz = (limits[limit_fields[CENTRE]], limits[limit_fields[CENTRE] + 1],
                  limits[limit_fields[CENTRE] + 2])
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
        return POSITION_NOT_FINITE
    if math.sqrt((x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2) > limits[limit_fields[REACH]]:
        return POSITION_UNREACHABLE
    problem = quaternion_problem(qx, qy, qz, qw, limits[limit_fields[NORM_TOLERANCE]])
    if problem != QUATERNION_OK:
        return QUATERNION_BASE + problem
    if not math.isfinite(stamp):
        return STAMP_NOT_FINITE
    if stamp == 0.0:
        return STAMP_ZERO
    skew = limits[limit_fields[SKEW]]
    if skew > 0.0 and abs(now - stamp) > skew:
        return STAMP_SKEWED
    n, p, b = ints_table(ints, SIZES)
    values = _float_buffer(floats, ints, POSES, spare)
    fields = ints_table(ints, POSE_FIELDS)
    position = field(values, fields, POSITION)
    position[0], position[1], position[2] = x, y, z
    quaternion_matrix_into(qx, qy, qz, qw, field(values, fields, ROTATION))
    inputs = _float_buffer(floats, ints, INPUT_BUFFERS, spare)
    at = _INPUT_OFFSETS[QUATERNION]
    inputs[at], inputs[at + 1], inputs[at + 2], inputs[at + 3] = qx, qy, qz, qw
    inputs[_INPUT_OFFSETS[STAMP]], inputs[_INPUT_OFFSETS[ARRIVAL]] = stamp, now
    verdicts = _buffer(marks, ints, VERDICT_BUFFERS, spare)
    interfering = evaluate_into(floats, ints, values, verdicts,
                                limits[limit_fields[WARNING_DISTANCE]])
    capacity = _float_buffer(floats, ints, CAPACITIES, spare)
    if len(capacity):
        _tensions_into(floats, ints, flags, values, qx, qy, qz, qw, stamp, capacity,
                       limits[limit_fields[TENSION_AGE]])
    code = ACCEPTED
    if flags & BRIDGED and _crossings_into(floats, ints,
                                           _float_buffer(floats, ints, POSES, 1 - spare),
                                           values, field(state, state_fields, MOVES), marks):
        code |= NEWLY_CROSSED
    if states_into(floats, ints, marks, spare, flags & ERRORS != 0) or interfering:
        code |= INTERFERENCE
    judgement = _buffer(marks, ints, JUDGEMENT_BUFFERS, spare)
    levels = judgement[p:]
    memory, memory_fields = _memory(marks, ints), ints_table(ints, MEMORY_FIELDS)
    published, worst = field(memory, memory_fields, PUBLISHED), field(memory, memory_fields,
                                                                      WORST)
    for k in range(len(levels)):
        worst[k] = max(worst[k], levels[k])
        if levels[k] != published[k]:
            code |= LEVELS_CHANGED
    if escalates(levels, published):
        code |= ESCALATION
    return code


#: ``monitor_step`` called past numba's dispatcher (``geometry.jit.entry``): its arrays are
#: a monitor's own, made of the signature's types.
_step = entry(monitor_step)
