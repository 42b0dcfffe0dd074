"""
The live monitor's logic, without ROS: pose checks, states, latching, staleness, diagnostics.

The node (``wire_interference.ros.node``) converts messages to calls of ``Monitor`` and its
results to messages; everything that decides something is here and tested without rclpy.

- A pose is *rejected* (counted, with the reason kept) when its frame is not the robot's
  ``frame_id``, a value is not finite, C lies more than ``MAX_REACH`` times the longest wire
  from the anchors (a pose no wire could reach: garbage, not a robot outside its limits), its
  quaternion's norm differs from 1 by more than ``QUATERNION_NORM_TOLERANCE`` (it is
  normalised otherwise), its stamp is zero or not finite, or its stamp differs from the
  monitor's clock by more than ``max_stamp_skew`` (0 disables that check).
  A rejected pose is never used for a state.
- An accepted pose is evaluated (``analysis.evaluation.PoseEvaluator``); the motion from the
  previous accepted pose, if it came within ``pose_timeout``, is checked for crossings
  (``wires.crossing.crossed``, pair by pair), which stay latched until ``reset``.
- Without an accepted pose for ``pose_timeout`` every status is STALE.
- An exception caught by the node in a callback is counted and keeps the summary at ERROR
  until ``reset``, like a crossing.
"""

from dataclasses import dataclass
import math

import numpy as np

from wire_interference.analysis.evaluation import (ANCHORS, CONSTANTS, CONTACT, DIAMETER,
                                                   evaluate_into, output_layout, PAIRS, POINTS,
                                                   PoseEvaluator, POSITION, ROTATION, SCALE, SIZES)
from wire_interference.analysis.parameter_file import DEFAULT_NODE_NAME
from wire_interference.analysis.path_check import check_path
from wire_interference.analysis.robot import WireRobot
from wire_interference.analysis.states import (CLEAR_CODE, CROSSED_CODE, ERROR_LEVEL,
                                               interference_states, INTERFERING_CODE,
                                               length_states, LengthState, Level, OK_LEVEL, State,
                                               WARN_LEVEL, WARNING_CODE)
from wire_interference.geometry.jit import floats_table, ints_table, kernel
from wire_interference.geometry.rotation import (quaternion_matrix_into, quaternion_message,
                                                 QUATERNION_OK, quaternion_problem)
from wire_interference.geometry.tolerances import QUATERNION_NORM_TOLERANCE
from wire_interference.geometry.vectors import difference, vector
from wire_interference.live.log_throttle import shortened
from wire_interference.live.scene import section_scene
from wire_interference.live.settings import MonitorSettings
from wire_interference.wires.crossing import crossed
from wire_interference.wires.pair import PAIR_KINDS

#: A pose whose C lies further than this many longest wires (plus the robot's size) from the
#: anchors' centre is rejected: no wire could reach it.
MAX_REACH = 100.0
#: What ``monitor_step`` finds wrong with a pose (QUATERNION_* codes plus QUATERNION_BASE),
#: in the order it checks.
(ACCEPTED, POSITION_NOT_FINITE, POSITION_UNREACHABLE, STAMP_NOT_FINITE, STAMP_ZERO,
 STAMP_SKEWED) = range(6)
QUATERNION_BASE = 10


@dataclass(frozen=True)
class Status:
    """One diagnostic status, as plain data: level, name, message and key-value pairs."""

    level: Level
    name: str
    message: str
    values: tuple = ()


class PoseUpdate:
    """
    The outcome of an accepted pose: its report, the pairs' State codes, its verdict.

    ``position`` (3,) and ``rotation`` (3, 3) are C and R; ``pair_states`` (p,) the States
    with latched crossings; ``levels`` the Levels of the statuses (pairs, then the wires'
    bodies when there are bodies, then the lengths and the summary); ``newly_crossed`` the
    pairs whose wires passed through each other since the previous pose;
    ``levels_changed`` that the levels differ from the statuses last published. States and
    levels are views of the pose's marks, made when first read.
    """

    __slots__ = ('report', '_marks', '_start', '_pairs', 'interference', 'min_margin',
                 'newly_crossed', 'levels_changed')

    def __init__(self, report, marks, start, pairs, interference, newly_crossed=(),
                 levels_changed=True):
        self.report, self._marks, self._start, self._pairs = report, marks, start, pairs
        self.interference, self.min_margin = interference, report.min_margin
        self.newly_crossed, self.levels_changed = newly_crossed, levels_changed

    @property
    def pair_states(self):
        """Return the pairs' State codes (p,)."""
        return self._marks[self._start:self._start + self._pairs]

    @property
    def levels(self):
        """Return the statuses' Levels."""
        return self._marks[self._start + self._pairs:]

    @property
    def position(self):
        """Return C (3,)."""
        return self.report.position

    @property
    def rotation(self):
        """Return R (3, 3)."""
        return self.report.rotation


@dataclass
class _Counters:
    accepted: int = 0
    rejected: int = 0
    last_rejection: str = ''
    errors: int = 0
    errors_since_reset: int = 0
    last_error: str = ''
    updates_accepted: int = 0
    updates_rejected: int = 0
    last_update_rejection: str = ''
    paths_checked: int = 0
    paths_refused: int = 0
    last_path_refusal: str = ''


class Monitor:
    """State of one monitored robot (see the module documentation)."""

    def __init__(self, robot: WireRobot, settings: MonitorSettings = None,
                 name: str = DEFAULT_NODE_NAME):
        self.robot = robot
        self.settings = MonitorSettings() if settings is None else settings
        #: The monitor's name (the node's, without its leading ``/``); statuses are named
        #: ``<name>: <task>``, as diagnostic_updater names them.
        self.name = name
        self.prefix = f'{name}: '
        self._evaluator = PoseEvaluator(robot)
        n, p, b = self._evaluator.sizes
        self._has_bodies = b > 0
        #: Per pose: the bodies' verdicts and the pairs' (flags), States, Levels.
        self._flag_count = p + b * n
        self._level_count = p + (n if b else 0) + 2
        self._reach = MAX_REACH * (float(robot.max_lengths.max()) + robot.scale)
        self._limits = np.array([*robot.anchors.mean(axis=0), self._reach,
                                 QUATERNION_NORM_TOLERANCE, self.settings.max_stamp_skew,
                                 self.settings.warning_distance])
        # Kept between poses: the latched crossings, then the levels last published.
        self._memory = np.zeros(p + self._level_count, dtype=np.int8)
        self._memory[p:] = -1
        self.counters = _Counters()
        self.last = None
        self._last_time = None
        self._newest_refused = False
        self._published_levels = ()
        self._no_previous = np.zeros(self._evaluator.value_count)
        # Read at every pose.
        self._timeout = self.settings.pose_timeout
        self._value_count = self._evaluator.value_count
        self._mark_count = self._flag_count + len(self._memory)

    def warm_up(self):
        """
        Compile, or load from the cache, every kernel of the monitor, markers and path checks.

        On scratch arrays, at the anchors' centre: nothing of the monitor changes. The node
        calls it before it subscribes, so that its first pose is as fast as the thousandth.
        """
        memory, values = self._memory.copy(), np.empty(self._value_count)
        marks = np.empty(self._mark_count, dtype=np.int8)
        x, y, z = self._limits[CENTRE:CENTRE + 3]
        for bridged in (False, True):
            monitor_step(self._evaluator.floats, self._evaluator.ints, self._limits, memory,
                         values, marks, values.copy(), bridged, x, y, z, 0.0, 0.0, 0.0, 1.0,
                         1.0, 1.0, False)
        self._evaluator.report(values, marks).translational_margins()
        states_into(self._evaluator.floats, self._evaluator.ints, self._limits, memory, values,
                    marks, False)
        section_scene(self.robot, np.eye(3), (z,))
        check_path(self.robot, [[x, y, z], [x, y, z + self.robot.scale]],
                   [[0.0, 0.0, 0.0, 1.0]] * 2)

    @property
    def crossed(self):
        """Return, per pair, whether a crossing is latched (until ``reset``)."""
        return self._memory[:len(self.robot.pairs)].view(np.bool_)

    def replace(self, robot, settings):
        """
        Return a monitor for new geometry or settings that keeps this one's history.

        Latched crossings carry over when the wires are the same; counters always do.
        """
        successor = Monitor(robot, settings, self.name)
        successor.counters = self.counters
        if robot.pairs == self.robot.pairs:
            successor.crossed[:] = self.crossed
        return successor

    def reject(self, reason):
        """Count a pose that could not be used, keeping the reason (shortened)."""
        self._newest_refused = True
        self.counters.rejected += 1
        self.counters.last_rejection = shortened(reason)

    def record_update(self, rejection=None):
        """Count a parameter update: accepted, or refused for the reason ``rejection``."""
        if rejection is None:
            self.counters.updates_accepted += 1
        else:
            self.counters.updates_rejected += 1
            self.counters.last_update_rejection = shortened(rejection)

    def record_path(self, refusal=None):
        """Count a path sent to ``~/check_path``: checked, or refused for ``refusal``."""
        if refusal is None:
            self.counters.paths_checked += 1
        else:
            self.counters.paths_refused += 1
            self.counters.last_path_refusal = shortened(refusal)

    def record_error(self, where, error):
        """Count an unexpected exception caught by the node in callback ``where``."""
        self.counters.errors += 1
        self.counters.errors_since_reset += 1
        self.counters.last_error = shortened(f'{where}: {type(error).__name__}: {error}')

    def pose(self, frame_id: str, stamp: float, now: float, position,
             quaternion) -> PoseUpdate | None:
        """
        Check and evaluate one pose; return a PoseUpdate, or None when it was rejected.

        ``stamp`` and ``now`` are in seconds (the pose's header stamp, the monitor's clock);
        ``position`` is C (3 numbers) and ``quaternion`` (x, y, z, w) the orientation. One
        compiled kernel checks the numbers, evaluates the pose, checks the motion from the
        previous accepted pose for crossings and computes the states and levels.
        """
        if frame_id != self.robot.frame_id:
            self.reject(f'frame: pose in {frame_id!r}, expected {self.robot.frame_id!r}')
            return None
        x, y, z = position
        qx, qy, qz, qw = quaternion
        evaluator, last = self._evaluator, self.last
        bridged = last is not None and now - self._last_time <= self._timeout
        values = np.empty(self._value_count)
        marks = np.empty(self._mark_count, dtype=np.int8)
        code, newly, interference, changed = monitor_step(
            evaluator.floats, evaluator.ints, self._limits, self._memory, values, marks,
            last.report.values if bridged else self._no_previous, bridged, float(x),
            float(y), float(z), float(qx), float(qy), float(qz), float(qw), float(stamp),
            float(now), self.counters.errors_since_reset > 0)
        if code != ACCEPTED:
            self.reject(self._rejection(code, (x, y, z), (qx, qy, qz, qw), stamp, now))
            return None
        self.counters.accepted += 1
        self._newest_refused = False
        self.last = self._update(values, marks, interference, changed, last if newly else None)
        self._last_time = now
        return self.last

    def _update(self, values, marks, interference, changed, before=None):
        """
        Return the PoseUpdate of a pose's arrays as a kernel filled them.

        ``before``, the previous update when the pose latched crossings, tells which pairs
        it latched: crossed now, not then.
        """
        update = PoseUpdate(self._evaluator.report(values, marks), marks, self._flag_count,
                            len(self._memory) - self._level_count, interference, (), changed)
        if before is not None:
            update.newly_crossed = tuple(int(k) for k in np.flatnonzero(
                (update.pair_states == State.CROSSED) & (before.pair_states != State.CROSSED)))
        return update

    def _rejection(self, code, position, quaternion, stamp, now):
        """Return the reason for a pose that ``monitor_step`` refused with ``code``."""
        position = [float(v) for v in position]
        if code == POSITION_NOT_FINITE:
            return f'position: non-finite coordinate in {position}'
        if code == POSITION_UNREACHABLE:
            distance = math.dist(position, self._limits[CENTRE:CENTRE + 3])
            return (f"position: {position} is {distance:.3g} from the anchors' centre: no wire "
                    f'reaches beyond {self._reach:.4g}')
        if code >= QUATERNION_BASE:
            return 'orientation: ' + quaternion_message(code - QUATERNION_BASE, quaternion,
                                                        QUATERNION_NORM_TOLERANCE)
        if code == STAMP_NOT_FINITE:
            return f'stamp: {stamp} is not finite'
        if code == STAMP_ZERO:
            return 'stamp: zero stamp'
        return (f'stamp: {now - stamp:+.3g} s from the clock (more than max_stamp_skew '
                f'{self.settings.max_stamp_skew:g} s)')

    def reset(self):
        """Clear latched crossings and the error latch; return how many crossings there were."""
        count = int(self.crossed.sum())
        self.crossed[:] = False
        self.counters.errors_since_reset = 0
        last = self.last
        if last is not None:
            report = last.report
            marks = np.empty(self._flag_count + len(self._memory), dtype=np.int8)
            marks[:self._flag_count] = report.flags[:self._flag_count]
            states_into(self._evaluator.floats, self._evaluator.ints, self._limits,
                        self._memory, report.values, marks, False)
            self.last = self._update(report.values, marks, report.interfering, True)
        return count

    def stale(self, now):
        """Return True when no pose was accepted within ``pose_timeout`` of ``now``."""
        return self._last_time is None or now - self._last_time > self.settings.pose_timeout

    def safe(self, now):
        """
        Return what the ~/safe heartbeat says at ``now``.

        True only when the newest pose was accepted and every status of ``levels(now)`` is
        OK or WARN: the pose is fresh (within ``pose_timeout``), every pair, wire and length
        is clear or in warning, no crossing is latched (an ERROR pair) and no callback error
        happened since ``reset`` (an ERROR summary).
        """
        return not self._newest_refused and max(self.levels(now)) <= Level.WARN

    def levels(self, now):
        """Return the levels of ``statuses(now)``, cheaply (to detect level changes)."""
        if self.stale(now):
            return (Level.STALE,)
        levels = self.last.levels.tolist()
        if self.counters.errors_since_reset:
            levels[-1] = Level.ERROR
        return tuple(levels)

    def levels_changed(self, now):
        """Return whether the levels differ from those of the statuses last returned."""
        return self.levels(now) != self._published_levels

    def statuses(self, now):
        """
        Return the diagnostic statuses: see docs/node.md for names, levels and values.

        Their levels are remembered: ``levels_changed`` and the next poses compare with them.
        """
        pairs, bodies, lengths = self._levels()
        statuses = (self._pair_statuses(pairs) + self._body_statuses(bodies)
                    + [self._length_status(lengths)])
        if self.stale(now):
            age = ('no pose accepted yet' if self._last_time is None
                   else f'no pose accepted for {now - self._last_time:.3g} s')
            statuses = [Status(Level.STALE, s.name, f'stale: {age}', s.values)
                        for s in statuses]
        statuses.append(self._summary_status(statuses))
        self._published_levels = self.levels(now)
        published = self._memory[len(self.robot.pairs):]
        published[:] = self._published_levels if len(self._published_levels) > 1 else -1
        return statuses

    def _levels(self):
        """Return the levels of the pair statuses, the body statuses and the length status."""
        last, p = self.last, len(self.crossed)
        if last is None:
            return (np.zeros(p, dtype=int),
                    np.zeros(self.robot.wire_count if self._has_bodies else 0, dtype=int),
                    Level.OK)
        return last.levels[:p], last.levels[p:-2], Level(last.levels[-2])

    def _body_states(self, report):
        """Return the State codes (bodies, n) of every wire against every body."""
        return interference_states(report.body_interfering, report.body_margins,
                                   self.settings.warning_distance)

    def _pair_statuses(self, levels):
        statuses = []
        for k, (i, j) in enumerate(self.robot.pairs):
            name = f'{self.prefix}wires {self.robot.pair_name(i, j)}'
            if self.last is None:
                statuses.append(Status(Level.OK, name, 'no pose yet'))
                continue
            report, state = self.last.report, State(self.last.pair_states[k])
            distance, margin = report.pair_distances[k], report.pair_margins[k]
            message = {State.CROSSED: 'crossed (latched until ~/reset)',
                       State.INTERFERING: 'interfering',
                       State.WARNING: f'warning: {min(distance, margin):.4g} from '
                                      'interference'}.get(state, 'clear')
            statuses.append(Status(Level(levels[k]), name, message, (
                ('state', state.label), ('distance', status_number(distance)),
                ('translational_margin', status_number(margin)),
                ('kind', PAIR_KINDS[report.pair_kinds[k]].value),
                ('crossed', str(bool(self.crossed[k])).lower()))))
        return statuses

    def _body_statuses(self, levels):
        if not len(levels):
            return []
        labels = [row.label for row in self._evaluator.body_rows]
        statuses = []
        for k, wire in enumerate(self.robot.wire_names):
            name = f'{self.prefix}wire {wire} bodies'
            if self.last is None:
                statuses.append(Status(Level.OK, name, 'no pose yet'))
                continue
            report = self.last.report
            states = [State(code) for code in self._body_states(report)[:, k]]
            values = []
            for label, state, margin in zip(labels, states, report.body_margins[:, k]):
                values += [(f'{label}.state', state.label),
                           (f'{label}.margin', status_number(margin))]
            touching = [label.replace('.', ' ') for label, state in zip(labels, states)
                        if state == State.INTERFERING]
            message = ('touching ' + ', '.join(touching) if touching else
                       'warning: near a body' if State.WARNING in states else 'clear')
            statuses.append(Status(Level(levels[k]), name, message, tuple(values)))
        return statuses

    def _length_status(self, level):
        name = f'{self.prefix}wire lengths'
        if self.last is None:
            return Status(Level.OK, name, 'no pose yet')
        margins = self.last.report.length_margins
        states = [LengthState(code)
                  for code in length_states(margins, self.settings.warning_distance)]
        values = []
        for k, wire in enumerate(self.robot.wire_names):
            values += [(f'{wire}.length', status_number(self.last.report.lengths[k])),
                       (f'{wire}.margin', status_number(margins[k])),
                       (f'{wire}.state', states[k].label)]
        outside = [w for w, s in zip(self.robot.wire_names, states) if s == LengthState.OUTSIDE]
        message = (f'outside limits: {", ".join(outside)}' if outside else
                   'near a limit' if level == Level.WARN else 'within limits')
        return Status(level, name, message, tuple(values))

    def _summary_status(self, statuses):
        counters = self.counters
        level = max((s.level for s in statuses), default=Level.OK)
        if counters.errors_since_reset:
            level = max(level, Level.ERROR)
        last = self.last
        values = (
            ('interference', str(bool(last and last.interference)).lower()),
            ('min_margin', status_number(last.min_margin if last else math.nan)),
            ('crossed_pairs', ', '.join(self.robot.pair_name(i, j) for k, (i, j)
                                        in enumerate(self.robot.pairs) if self.crossed[k])),
            ('poses_accepted', str(counters.accepted)),
            ('poses_rejected', str(counters.rejected)),
            ('last_rejection', counters.last_rejection),
            ('callback_errors', str(counters.errors)),
            ('last_error', counters.last_error),
            ('updates_accepted', str(counters.updates_accepted)),
            ('updates_rejected', str(counters.updates_rejected)),
            ('last_update_rejection', counters.last_update_rejection),
            ('paths_checked', str(counters.paths_checked)),
            ('paths_refused', str(counters.paths_refused)),
            ('last_path_refusal', counters.last_path_refusal),
        )
        if level == Level.STALE:
            message = 'stale: no valid pose'
        elif last and last.interference:
            message = 'INTERFERENCE'
        elif counters.errors_since_reset:
            message = f'internal error: {counters.last_error}'
        else:
            message = {Level.WARN: 'warning', Level.OK: 'ok'}.get(level, 'error')
        return Status(level, f'{self.prefix}summary', message, values)


def status_number(value):
    """Return a number as the statuses write it (9 significant digits)."""
    return f'{float(value):.9g}'


#: The monitor's limits (``Monitor._limits``): the anchors' centre (3), the reach, the
#: quaternion tolerance, the stamp skew, the warning distance.
CENTRE, REACH, NORM_TOLERANCE, SKEW, WARNING_DISTANCE = 0, 3, 4, 5, 6


@kernel
def monitor_step(floats, ints, limits, memory, values, marks, previous, bridged, x, y, z, qx,
                 qy, qz, qw, stamp, now, errors):
    """
    Check, evaluate and judge one pose: return (code, newly crossed, interference, changed).

    ``code`` is ACCEPTED, or why the pose is refused (checked in this order, and then
    nothing else is done). For an accepted pose the pose's arrays are filled: ``values``
    (``evaluation.evaluate_into``), and ``marks``: its flags, then the pairs' States, then
    the statuses' Levels (``states_into``). The motion from the ``previous`` pose's values,
    when ``bridged``, is checked for crossings, which stay latched in ``memory`` (its first
    p entries; the rest are the Levels last published). ``changed``: the Levels differ from
    those published.
    """
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
        return POSITION_NOT_FINITE, 0, False, False
    if math.sqrt((x - limits[CENTRE]) ** 2 + (y - limits[CENTRE + 1]) ** 2
                 + (z - limits[CENTRE + 2]) ** 2) > limits[REACH]:
        return POSITION_UNREACHABLE, 0, False, False
    problem = quaternion_problem(qx, qy, qz, qw, limits[NORM_TOLERANCE])
    if problem != QUATERNION_OK:
        return QUATERNION_BASE + problem, 0, False, False
    if not math.isfinite(stamp):
        return STAMP_NOT_FINITE, 0, False, False
    if stamp == 0.0:
        return STAMP_ZERO, 0, False, False
    if limits[SKEW] > 0.0 and abs(now - stamp) > limits[SKEW]:
        return STAMP_SKEWED, 0, False, False
    values[POSITION], values[POSITION + 1], values[POSITION + 2] = x, y, z
    quaternion_matrix_into(qx, qy, qz, qw, values[ROTATION:POINTS])
    interfering = evaluate_into(floats, ints, values, marks)
    newly = _crossings_into(floats, ints, previous, values, memory) if bridged else 0
    any_latched = states_into(floats, ints, limits, memory, values, marks, errors)
    n, p, b = ints_table(ints, SIZES)
    start = p + b * n + p
    changed = False
    for k in range(len(memory) - p):
        changed = changed or memory[p + k] != marks[start + k]
    return ACCEPTED, newly, interfering or any_latched, changed


@kernel
def _crossings_into(floats, ints, previous, values, latched):
    """
    Latch (``latched[k] = 1``) the pairs whose wires passed through each other.

    Each wire point moves by at most its attachment point's displacement, so only a pair
    whose previous distance is within the two displacements (and the contact) of touching
    can have met on the way (``wires.crossing.crossed``). Return the number newly latched.
    """
    n, p, b = ints_table(ints, SIZES)
    anchors = floats_table(floats, ints, ANCHORS).reshape((n, 3))
    pairs = ints_table(ints, PAIRS).reshape((p, 2))
    constants = floats_table(floats, ints, CONSTANTS)
    touch = constants[CONTACT]
    _, _, _, o_distances, _, o_moves, _, _ = output_layout(n, p, b)
    before = previous[POINTS:POINTS + 3 * n].reshape((n, 3))
    after = values[POINTS:POINTS + 3 * n].reshape((n, 3))
    start, end = previous[POSITION:ROTATION], values[POSITION:ROTATION]
    for k in range(n):
        values[o_moves + k] = math.sqrt((after[k, 0] - before[k, 0]) ** 2
                                        + (after[k, 1] - before[k, 1]) ** 2
                                        + (after[k, 2] - before[k, 2]) ** 2)
    moves = values[o_moves:o_moves + n]
    newly = 0
    for k in range(p):
        i, j = pairs[k, 0], pairs[k, 1]
        if previous[o_distances + k] - moves[i] - moves[j] > touch:
            continue
        if crossed(anchors[i], anchors[j], before[i], before[j], after[i], after[j], start,
                   end, difference(vector(after[i]), vector(end)),
                   difference(vector(after[j]), vector(end)), touch + constants[DIAMETER],
                   constants[SCALE]) and not latched[k]:
            latched[k] = True
            newly += 1
    return newly


@kernel
def states_into(floats, ints, limits, latched, values, marks, errors):
    """
    Write the pairs' States, then the statuses' Levels, into ``marks`` after its flags.

    Levels: one per pair, one per wire for its bodies (when there are bodies), the lengths',
    the summary's (the worst, ERROR while ``errors`` are latched). ``latched`` starts with
    the pairs' latched crossings. Return whether a crossing is latched.
    """
    n, p, b = ints_table(ints, SIZES)
    warning = limits[WARNING_DISTANCE]
    flags = marks
    states = marks[p + b * n:]
    _, _, o_margins, o_distances, o_bodies, _, _, _ = output_layout(n, p, b)
    worst = 0
    any_latched = False
    for k in range(p):
        if latched[k]:
            state = CROSSED_CODE
        elif flags[k]:
            state = INTERFERING_CODE
        elif values[o_distances + k] < warning:
            state = WARNING_CODE
        else:
            state = CLEAR_CODE
        states[k] = state
        level = min(state, ERROR_LEVEL)
        states[p + k] = level
        worst = max(worst, level)
        any_latched = any_latched or latched[k] != 0
    at = 2 * p
    if b:
        for k in range(n):
            level = 0
            for row in range(b):
                if flags[p + row * n + k]:
                    level = ERROR_LEVEL
                elif values[o_bodies + row * n + k] < warning:
                    level = max(level, WARN_LEVEL)
            states[at + k] = level
            worst = max(worst, level)
        at += n
    level = OK_LEVEL
    for k in range(n):
        if values[o_margins + k] < 0.0:
            level = ERROR_LEVEL
        elif values[o_margins + k] < warning:
            level = max(level, WARN_LEVEL)
    states[at] = level
    worst = max(worst, level)
    states[at + 1] = ERROR_LEVEL if errors else worst
    return any_latched
