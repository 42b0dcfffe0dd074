"""
The live monitor's per-pose pipeline, without ROS: checks, evaluation, crossings, states.

The node (``wire_interference.ros.node``) converts messages to calls of ``Monitor`` and its
results to messages; everything that decides something is here and tested without rclpy.

- A pose is *rejected* (counted, with the reason kept) when its frame is not the robot's
  ``frame_id``, a value is not finite, C lies farther than ``MAX_REACH`` times (the longest
  wire + the robot's size) from the anchors' centre (a pose no wire could reach: garbage,
  not a robot outside its limits), its quaternion's norm differs from 1 by more than
  ``QUATERNION_NORM_TOLERANCE`` (it is normalised otherwise), its stamp is zero or not
  finite, or its stamp differs from the monitor's clock by more than ``max_stamp_skew`` (0
  disables that check). A rejected pose is never used for a state.
- An accepted pose is evaluated (``analysis.evaluation``); the motion from the previous
  accepted pose, if it came within ``pose_timeout``, is checked for crossings
  (``wires.crossing.pair_crossed``), which stay latched until ``reset``; then every pair's
  State and every status's Level (``analysis.states``: the rules).
- Without an accepted pose for ``pose_timeout`` every status is STALE.
- An exception caught by the node in a callback is counted and keeps the summary at ERROR
  until ``reset``, like a crossing.
- The look-ahead (``analysis.approach``), when ``approach_horizon`` is not 0: at most every
  ``approach_period`` (the node's timer), ``approach_job`` takes the newest accepted pose and
  a twist, the one of the ``twist`` topic if it came within ``pose_timeout``, otherwise the
  estimate from the pose the previous look-ahead started from to this one (``twist_between``:
  over one period, about); ``look_ahead`` runs it (the node, in a thread of its own) and
  keeps the answer, whose time ``time_to_interference`` counts from a later pose's stamp.

One compiled kernel (``monitor_step``) does all of it per pose, in the monitor's own arrays:
two buffers for the poses, the newest and the one before it (POSE and VERDICTS of the
evaluation, and this module's JUDGEMENT), taken in turn, and the MEMORY kept from pose to
pose. Nothing is allocated per pose. The statuses' text is ``live.statuses``.
"""

import dataclasses
from dataclasses import dataclass
import math

import numpy as np

from wire_interference.analysis.approach import time_to_interference, twist_between
from wire_interference.analysis.evaluation import (ANCHORS, ATTACHMENT_POINTS, BODY_INTERFERING,
                                                   BODY_MARGINS, complete_body_margins,
                                                   CONSTANTS, CONTACT, DIAMETER, evaluate_into,
                                                   LENGTH_MARGINS, PAIR_DISTANCES,
                                                   PAIR_INTERFERING, PAIRS, POSE, POSE_FIELDS,
                                                   PoseEvaluator, PoseReport, POSITION, ROTATION,
                                                   SCALE, SIZES, VERDICT_FIELDS, VERDICTS)
from wire_interference.analysis.parameter_file import DEFAULT_NODE_NAME
from wire_interference.analysis.robot import WireRobot
from wire_interference.analysis.states import (contact_state, CROSSED_CODE, ERROR_LEVEL,
                                               length_level, length_state, Level, OK_LEVEL,
                                               State, state_level)
from wire_interference.geometry.jit import entry, floats_table, ints_table, kernel, pack, rows
from wire_interference.geometry.layout import field, Layout
from wire_interference.geometry.rotation import (matrix_to_quaternion, quaternion_matrix_into,
                                                 quaternion_message, QUATERNION_OK,
                                                 quaternion_problem)
from wire_interference.geometry.tolerances import MAX_REACH, QUATERNION_NORM_TOLERANCE
from wire_interference.live.log_throttle import shortened
from wire_interference.live.settings import MonitorSettings
from wire_interference.live.statuses import monitor_statuses
from wire_interference.wires.crossing import pair_crossed

#: The monitor's limits (float64): the anchors' centre, the reach, the quaternion tolerance,
#: the stamp skew, the warning distance.
LIMITS = Layout(centre=3, reach=1, norm_tolerance=1, skew=1, warning_distance=1)
CENTRE, REACH, NORM_TOLERANCE, SKEW, WARNING_DISTANCE = range(len(LIMITS.names))
#: A pose's judgement (int8): the pairs' States (latched crossings included), then the
#: Levels of the statuses: each pair's, each wire's bodies' (``w`` = n when the robot has
#: bodies, else none), the lengths' and the summary's, in the statuses' order.
JUDGEMENT = Layout(pair_states='p', pair_levels='p', body_levels='w', length_level=1,
                   summary_level=1)
PAIR_STATES, PAIR_LEVELS, BODY_LEVELS, LENGTH_LEVEL, SUMMARY_LEVEL = range(len(JUDGEMENT.names))
#: What the monitor keeps from pose to pose (int8): the latched crossings, the Levels of the
#: statuses as last published (STALE_PUBLISHED when they went out stale, NOTHING_PUBLISHED
#: before the first), and the worst Level of each status since the window of the status
#: publication began (``live.publication``).
MEMORY = Layout(latched='p', published='levels', worst='levels')
LATCHED, PUBLISHED, WORST = range(len(MEMORY.names))
STALE_PUBLISHED, NOTHING_PUBLISHED = -1, -2
#: The monitor's two arrays, as the kernel takes them: the floats (its limits, each wire's
#: move since the pose before, two pose buffers) and the bytes (its memory, then two buffers
#: of verdicts and of judgements); buffer k is the newest pose or the one before it, in turn.
FLOATS = Layout(limit_values=LIMITS.size({}), moves='n', poses=(2, 'pose'))
BYTES = Layout(memory_bytes='memory', verdict_buffers=(2, 'verdicts'),
               judgement_buffers=(2, 'judgement'))
LIMIT_VALUES, MOVES, POSES = range(len(FLOATS.names))
MEMORY_BYTES, VERDICT_BUFFERS, JUDGEMENT_BUFFERS = range(len(BYTES.names))
#: The monitor's own tables, after the evaluator's in its pack: its floats (FLOATS), and the
#: field offsets of its layouts.
STATE, FLOAT_FIELDS, BYTE_FIELDS, JUDGEMENT_FIELDS, MEMORY_FIELDS = range(20, 25)
_LIMIT_OFFSETS = LIMITS.offsets({})
#: ``monitor_step``'s flags: the buffer to fill (the other holds the pose before), whether
#: the motion from that pose is checked for crossings, whether a callback error is latched.
SPARE, BRIDGED, ERRORS = 1, 2, 4
#: Which statuses ``Monitor.changes`` publishes: the escalations alone, or the rises with the
#: settled falls, or with every fall.
ESCALATIONS, SETTLED, ALL = range(3)

#: What ``monitor_step`` finds wrong with a pose (QUATERNION_* codes plus QUATERNION_BASE),
#: in the order it checks; an accepted pose's code carries the flags below.
(ACCEPTED, POSITION_NOT_FINITE, POSITION_UNREACHABLE, STAMP_NOT_FINITE, STAMP_ZERO,
 STAMP_SKEWED) = range(6)
QUATERNION_BASE = 10
#: Flags of an accepted pose's code: it interferes (or a crossing is latched), its levels
#: differ from those published, a crossing was latched at it, and an escalation: a status
#: above its published level at ERROR or worse, or the summary above a published OK.
INTERFERENCE, LEVELS_CHANGED, NEWLY_CROSSED, ESCALATION = 1 << 8, 1 << 9, 1 << 10, 1 << 11
REFUSAL = (1 << 8) - 1


class PoseUpdate:
    """
    The outcome of an accepted pose: its report, the pairs' State codes, its verdict.

    ``report`` (``analysis.evaluation.PoseReport``) has every figure of the pose;
    ``pair_states`` (p,) the States with latched crossings; ``pair_levels``, ``body_levels``,
    ``length_level`` and ``summary_level`` the Levels of the statuses; ``newly_crossed`` the
    pairs whose wires passed through each other since the previous pose; ``levels_changed``
    that the levels differ from the statuses last published.

    An update is a view of one of the monitor's two buffers: it holds until the monitor's
    next pose, which may reuse its buffer; ``copy()`` keeps one for longer.
    """

    __slots__ = ('report', 'judgement', 'fields', 'sizes', 'code', 'newly_crossed')

    def __init__(self, report, judgement, sizes):
        self.report, self.judgement, self.sizes = report, judgement, sizes
        self.fields = JUDGEMENT.views(judgement, sizes)
        self.code, self.newly_crossed = 0, ()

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
    def levels(self):
        """Return the Levels of the statuses, in their order (a view)."""
        return self.judgement[len(self.pair_states):]

    def copy(self):
        """Return an update of the same pose with arrays of its own."""
        report = self.report
        update = PoseUpdate(PoseReport(report._evaluator, report.values.copy(),
                                       report.verdicts.copy()),
                            self.judgement.copy(), self.sizes)
        update.code, update.newly_crossed = self.code, self.newly_crossed
        return update


def _sizes(evaluator):
    """Return the sizes of the monitor's layouts for an evaluator's robot."""
    n, p, b = evaluator.sizes['n'], evaluator.sizes['p'], evaluator.sizes['b']
    sizes = dict(evaluator.sizes, w=n if b else 0)
    sizes.update(levels=JUDGEMENT.size(sizes) - p, pose=POSE.size(sizes),
                 verdicts=VERDICTS.size(sizes), judgement=JUDGEMENT.size(sizes))
    sizes['memory'] = MEMORY.size(sizes)
    return sizes


@dataclass(frozen=True)
class StatusSnapshot:
    """
    What the statuses of a moment ``now`` are built from, in arrays of its own.

    Small and picklable (the robot is not in it), so that the statuses can be built in
    another process (the node builds all of them so every ``diagnostic_period``, and the
    changes of a window): ``pose`` is the newest pose's values, verdicts, judgement and code
    (None before one), ``approach`` the newest look-ahead, ``only`` the mask of the statuses
    it names (None: all of them).
    """

    now: float
    prefix: str
    settings: MonitorSettings
    last_time: float
    last_stamp: float
    pose: tuple
    crossed: np.ndarray
    counters: object
    approach: object
    only: np.ndarray = None

    def statuses(self, evaluator):
        """Return the statuses, with ``evaluator`` the robot's (``PoseEvaluator``)."""
        return monitor_statuses(_SnapshotView(self, evaluator), self.now, self.only)


class _Freshness:
    """What the monitor and a snapshot of it say of their age (``last_time``, ``approach``)."""

    def stale(self, now):
        """Return True when no pose was accepted within ``pose_timeout`` of ``now``."""
        return self.last_time is None or now - self.last_time > self.settings.pose_timeout

    def time_to_interference(self, stamp):
        """
        Return the newest look-ahead's time counted from a pose stamped ``stamp`` (s).

        None when there is none, or it started from a pose more than ``pose_timeout`` older
        (or a later one: the stamps went back).
        """
        approach = self.approach
        if approach is None or not 0.0 <= stamp - approach.stamp <= self.settings.pose_timeout:
            return None
        return approach.time_at(stamp)

    def time_left(self):
        """Return ``time_to_interference`` at the newest accepted pose (None before one)."""
        return None if self.last_stamp is None else self.time_to_interference(self.last_stamp)


class _SnapshotView(_Freshness):
    """A snapshot as ``monitor_statuses`` reads a monitor."""

    def __init__(self, snapshot, evaluator):
        self.robot, self.body_rows = evaluator.robot, evaluator.body_rows
        self.prefix, self.settings = snapshot.prefix, snapshot.settings
        self.last_time, self.crossed = snapshot.last_time, snapshot.crossed
        self.last_stamp, self.approach = snapshot.last_stamp, snapshot.approach
        self.counters, self.last = snapshot.counters, None
        if snapshot.pose is not None:
            values, verdicts, judgement, code = snapshot.pose
            self.last = PoseUpdate(PoseReport(evaluator, values, verdicts), judgement,
                                   _sizes(evaluator))
            self.last.code = code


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
    twists_rejected: int = 0
    last_twist_rejection: str = ''


class Monitor(_Freshness):
    """State of one monitored robot (see the module documentation)."""

    def __init__(self, robot: WireRobot, settings: MonitorSettings = None,
                 name: str = DEFAULT_NODE_NAME):
        self.robot = robot
        self.settings = MonitorSettings() if settings is None else settings
        #: The monitor's name (the node's, without its leading ``/``); statuses are named
        #: ``<name>: <task>``, as diagnostic_updater names them.
        self.name = name
        self.prefix = f'{name}: '
        evaluator = PoseEvaluator(robot)
        #: The robot's evaluator (read only: the look-ahead's path check shares it).
        self.evaluator = evaluator
        #: The bodies of the reports' body rows (``PoseReport.body_rows``).
        self.body_rows = evaluator.body_rows
        sizes = _sizes(evaluator)
        self._floats, self._ints = pack(evaluator.tables + [
            np.zeros(FLOATS.size(sizes))] + [offsets.astype(np.int64) for offsets in (
                FLOATS.offsets(sizes), BYTES.offsets(sizes), JUDGEMENT.offsets(sizes),
                MEMORY.offsets(sizes))])
        self._state = self._floats[self._ints[2 * STATE]:self._ints[2 * STATE + 1]]
        self._bytes = np.zeros(BYTES.size(sizes), dtype=np.int8)
        floats, marks = FLOATS.views(self._state, sizes), BYTES.views(self._bytes, sizes)
        limits = LIMITS.views(floats['limit_values'], {})
        limits['centre'][:] = robot.anchors.mean(axis=0)
        self._reach = MAX_REACH * (float(robot.max_lengths.max()) + robot.scale)
        limits['reach'][0] = self._reach
        limits['norm_tolerance'][0] = QUATERNION_NORM_TOLERANCE
        limits['skew'][0] = self.settings.max_stamp_skew
        limits['warning_distance'][0] = self.settings.warning_distance
        self._memory = MEMORY.views(marks['memory_bytes'], sizes)
        self._memory['published'][:] = NOTHING_PUBLISHED
        self._memory['worst'][:] = NOTHING_PUBLISHED
        #: The two pose buffers' updates; ``last`` is one of them, the newest accepted pose.
        self._updates = tuple(
            PoseUpdate(PoseReport(evaluator, floats['poses'][k], marks['verdict_buffers'][k]),
                       marks['judgement_buffers'][k], sizes) for k in range(2))
        self._current = 0
        self.counters = _Counters()
        self.last = None
        self.last_time = None
        #: The newest accepted pose's stamp (s).
        self.last_stamp = None
        #: The newest look-ahead's ``analysis.approach.Approach`` (None: none yet, or off).
        self.approach = None
        # The pose the newest look-ahead started from (stamp, C, quaternion), and the newest
        # twist of the twist topic (the monitor's time it came, v, w).
        self._reference = None
        self._twist = None
        self._newest_refused = False
        self._timeout = self.settings.pose_timeout
        self._frame_id = robot.frame_id

    def warm_up(self):
        """
        Compile, or load from the cache, every kernel of its poses, statuses and look-ahead.

        A scratch monitor of the same robot and settings takes two poses at the anchors'
        centre, renders every status (body margins completed) and is reset; a look-ahead
        from there finds a violation and says where. Nothing of this monitor changes. The
        node calls it before it subscribes, so that its first pose and the first statuses it
        renders are as fast as the thousandth (a kernel compiled in the node's executor
        holds its poses for seconds); its helper processes warm up their own kernels.
        """
        scratch = Monitor(self.robot, self.settings, self.name)
        centre = tuple(float(value) for value in self.robot.anchors.mean(axis=0))
        for stamp in (1.0, 1.0 + 0.5 * self.settings.pose_timeout):
            scratch.pose(self._frame_id, stamp, stamp, centre, (0.0, 0.0, 0.0, 1.0))
        monitor_statuses(scratch, stamp)
        report = scratch.last.report  # its body margins, whether or not left as bounds
        complete_body_margins(report._evaluator.floats, report._evaluator.ints, report.values)
        scratch.reset()
        horizon = self.settings.approach_horizon
        if horizon:  # turning, and out of every length limit within it: a violation found
            away = np.array([2.0 * self._reach / horizon, 0.0, 0.0])
            time_to_interference(self.robot, 1.0, centre, (0.0, 0.0, 0.0, 1.0), away,
                                 np.array([0.0, 0.0, 1.0]), horizon, evaluator=self.evaluator)

    @property
    def crossed(self):
        """Return, per pair, whether a crossing is latched (until ``reset``)."""
        return self._memory['latched'].view(np.bool_)

    def replace(self, robot, settings):
        """
        Return a monitor for new geometry or settings that keeps this one's history.

        Latched crossings carry over when the wires are the same; counters always do.
        """
        successor = Monitor(robot, settings, self.name)
        successor.counters = self.counters
        successor._twist = self._twist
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
        previous accepted pose for crossings and computes the states and levels. The update
        holds until the next pose (``PoseUpdate.copy`` keeps one).
        """
        if frame_id != self._frame_id:
            self.reject(f'frame: pose in {frame_id!r}, expected {self._frame_id!r}')
            return None
        x, y, z = position
        qx, qy, qz, qw = quaternion
        spare = 1 - self._current
        flags = spare
        if self.last is not None and now - self.last_time <= self._timeout:
            flags |= BRIDGED
        if self.counters.errors_since_reset:
            flags |= ERRORS
        code = _step(self._floats, self._ints, self._bytes, flags, x, y, z, qx, qy, qz, qw,
                     stamp, now)
        if code & REFUSAL != ACCEPTED:
            self.reject(self._rejection(code & REFUSAL, (x, y, z), (qx, qy, qz, qw), stamp,
                                        now))
            return None
        update = self._updates[spare]
        update.code = code
        if code & NEWLY_CROSSED:  # only after an accepted pose: the previous buffer
            update.newly_crossed = tuple(int(k) for k in np.flatnonzero(
                (update.pair_states == State.CROSSED) & (self.last.pair_states != State.CROSSED)))
        elif update.newly_crossed:
            update.newly_crossed = ()
        self.counters.accepted += 1
        self._newest_refused = False
        self._current, self.last, self.last_time, self.last_stamp = spare, update, now, stamp
        return update

    def twist(self, frame_id, now, linear, angular):
        """
        Take a twist of the platform (v (3,), w (3,) per second in ``frame_id``); return it.

        Refused (counted, the reason kept; None returned) in another frame than the robot's
        or with a value that is not finite.
        """
        velocity = np.array(linear, dtype=float)
        angular_velocity = np.array(angular, dtype=float)
        if frame_id != self._frame_id:
            reason = f'frame: twist in {frame_id!r}, expected {self._frame_id!r}'
        elif not (np.isfinite(velocity).all() and np.isfinite(angular_velocity).all()):
            reason = f'non-finite value in {velocity.tolist()}, {angular_velocity.tolist()}'
        else:
            self._twist = (now, velocity, angular_velocity)
            return self._twist
        self.counters.twists_rejected += 1
        self.counters.last_twist_rejection = shortened(reason)
        return None

    def approach_job(self, now):
        """
        Return what the next look-ahead starts from, or None when there is nothing new.

        (stamp, C (3,), quaternion (4,), v (3,), w (3,)): the newest accepted pose, if fresh
        and newer than the previous look-ahead's, and the twist (module documentation). The
        first pose of a stream only starts the estimate, and so does a pose more than
        ``pose_timeout`` after that of the previous look-ahead, or stamped before it.
        """
        if self.settings.approach_horizon == 0.0 or self.stale(now):
            return None
        stamp, reference = self.last_stamp, self._reference
        if reference is not None and stamp == reference[0]:
            return None
        pose = (stamp, self.last.position.copy(), matrix_to_quaternion(self.last.rotation))
        self._reference = pose
        twist = self._twist
        if twist is not None and now - twist[0] <= self.settings.pose_timeout:
            return pose + twist[1:]
        if reference is None or not 0.0 < stamp - reference[0] <= self.settings.pose_timeout:
            return None
        return pose + twist_between(reference, pose)

    def look_ahead(self, job):
        """Run the look-ahead of an ``approach_job`` and keep it; return its Approach."""
        settings = self.settings
        self.approach = time_to_interference(self.robot, *job, settings.approach_horizon,
                                             settings.path_resolution, self.evaluator)
        return self.approach

    def _rejection(self, code, position, quaternion, stamp, now):
        """Return the reason for a pose that ``monitor_step`` refused with ``code``."""
        position = [float(v) for v in position]
        centre = self.robot.anchors.mean(axis=0)
        if code == POSITION_NOT_FINITE:
            return f'position: non-finite coordinate in {position}'
        if code == POSITION_UNREACHABLE:
            distance = math.dist(position, centre)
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
            states_into(self._floats, self._ints, self._bytes, self._current, False)
            interfering = INTERFERENCE if last.report.interfering else 0
            last.code = (last.code & ~INTERFERENCE) | interfering | LEVELS_CHANGED
        return count

    def safe(self, now):
        """
        Return what the ~/safe heartbeat says at ``now``.

        True only when the newest pose was accepted and every status of ``levels(now)`` is
        OK or WARN: the pose is fresh (within ``pose_timeout``), every pair, wire and length
        is clear or in warning, no crossing is latched (an ERROR pair) and no callback error
        happened since ``reset`` (an ERROR summary). With ``min_time_to_interference`` set,
        also the look-ahead's time (``time_to_interference`` at the newest pose) is at least
        that: no look-ahead of a fresh pose is not safe.
        """
        if self._newest_refused or max(self.levels(now)) > Level.WARN:
            return False
        least = self.settings.min_time_to_interference
        if least == 0.0 or self.settings.approach_horizon == 0.0:
            return True
        time = self.time_left()
        return time is not None and time >= least

    def levels(self, now):
        """Return the levels of ``statuses(now)``, cheaply (to detect level changes)."""
        if self.stale(now):
            return (Level.STALE,)
        return tuple(self._level_codes(now).tolist())

    def escalated(self, now):
        """
        Return whether, at ``now``, statuses are worse than published for want of a pose.

        The stream went stale while they were published live, or a callback error latched
        the summary at ERROR above its published level (escalations of a pose come with its
        code, ESCALATION).
        """
        published = self._memory['published']
        if self.stale(now):
            return published[-1] != STALE_PUBLISHED
        return bool(self.counters.errors_since_reset) and published[-1] < Level.ERROR

    def changes(self, now, falls=SETTLED):
        """
        Return which statuses to publish at ``now`` for a change: a mask over all of them.

        ``falls=ESCALATIONS``: the summary, and the statuses that rose to ERROR above their
        published level (stale: the summary alone). Else those above their published level,
        and of those below it: those whose worst level over the window was below it too
        (SETTLED: a status flickering at a threshold keeps its worse level out), or all (ALL);
        stale, those not published stale. The summary's entry (the last) is set with any
        other, or for its own level.
        """
        published, stale = self._memory['published'], self.stale(now)
        levels = None if stale else self._level_codes(now)
        if falls == ESCALATIONS:
            mask = (np.zeros(len(published), dtype=bool) if stale else
                    (levels > published) & (levels >= ERROR_LEVEL))
            mask[-1] = True
            return mask
        if stale:
            mask = published != STALE_PUBLISHED
        else:
            mask = levels > published
            if falls == SETTLED:
                mask |= (levels < published) & (self._memory['worst'] < published)
            else:
                mask |= levels < published
        mask[-1] = mask.any()
        return mask

    def new_window(self):
        """Begin a window of worst levels: from now on, each status's worst is its level."""
        worst = self._memory['worst']
        worst[:] = self.last.levels if self.last is not None else NOTHING_PUBLISHED

    def statuses(self, now, only=None):
        """
        Return the diagnostic statuses at ``now`` (``live.statuses``): nothing changes.

        ``only``, a mask over them (``changes``), keeps those it marks.
        """
        return monitor_statuses(self, now, only)

    def published(self, now, only=None):
        """
        Record that the statuses of ``now`` went out (``only``: those the mask marks).

        Whoever publishes the statuses calls it; the next poses compare with what it
        records, stale statuses recording STALE_PUBLISHED.
        """
        published = self._memory['published']
        mask = slice(None) if only is None else only
        published[mask] = self._level_codes(now)[mask]

    def _level_codes(self, now):
        """Return what ``published`` records for the statuses of ``now`` (int8 (levels,))."""
        if self.stale(now):
            return np.full(len(self._memory['published']), STALE_PUBLISHED, dtype=np.int8)
        codes = self.last.levels.copy()
        if self.counters.errors_since_reset:
            codes[-1] = Level.ERROR
        return codes

    def snapshot(self, now, only=None):
        """
        Return what the statuses of ``now`` are built from, in arrays of its own.

        ``only``, a mask over the statuses (``changes``), names those it is for.
        """
        last = self.last
        pose = None if last is None else (last.report.values.copy(),
                                          last.report.verdicts.copy(), last.judgement.copy(),
                                          last.code)
        return StatusSnapshot(now, self.prefix, self.settings, self.last_time,
                              self.last_stamp, pose, self.crossed.copy(),
                              dataclasses.replace(self.counters), self.approach, only)


@kernel(inline=True)
def _half(buffers, k):
    """Return buffer k (0 or 1) of a field that holds two buffers one after the other."""
    size = len(buffers) // 2
    return buffers[k * size:(k + 1) * size]


@kernel(inline=True)
def _pose(floats, ints, k):
    """Return buffer k (0 or 1) of the monitor's pose figures (POSE)."""
    return _half(field(floats_table(floats, ints, STATE), ints_table(ints, FLOAT_FIELDS),
                       POSES), k)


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
    touch = constants[CONTACT]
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
        if latched[k] or distances[k] - moves[i] - moves[j] > touch:
            continue
        if pair_crossed(anchors, before, after, start, end, i, j, touch + constants[DIAMETER],
                        constants[SCALE]):
            latched[k] = True
            newly = True
    return newly


@kernel
def states_into(floats, ints, marks, k, errors):
    """
    Write the judgement of the pose in buffer k: the pairs' States, the statuses' Levels.

    The rules are ``analysis.states``'; a latched crossing (the memory) makes its pair
    CROSSED, ``errors`` the summary ERROR. Return whether a crossing is latched.
    """
    n, p, b = ints_table(ints, SIZES)
    state = floats_table(floats, ints, STATE)
    state_fields = ints_table(ints, FLOAT_FIELDS)
    limits = field(state, state_fields, LIMIT_VALUES)
    warning = limits[_LIMIT_OFFSETS[WARNING_DISTANCE]]
    values = _pose(floats, ints, k)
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
    field(judgement, judged, SUMMARY_LEVEL)[0] = ERROR_LEVEL if errors else max(worst, level)
    return any_latched


#: The types of ``monitor_step``, compiled when the module is imported (after the kernels
#: it calls): the monitor's pack, its bytes, its flags, then the pose's numbers.
STEP_SIGNATURE = ('int64(float64[::1], int64[::1], int8[::1], int64, float64, float64, '
                  'float64, float64, float64, float64, float64, float64, float64)')


@kernel(signature=STEP_SIGNATURE)
def monitor_step(floats, ints, marks, flags, x, y, z, qx, qy, qz, qw, stamp, now):
    """
    Check, evaluate and judge one pose into buffer ``flags & SPARE``; return its code.

    The code is ACCEPTED with the flags INTERFERENCE, LEVELS_CHANGED and NEWLY_CROSSED, or
    why the pose is refused (checked in this order; then nothing else is done). For an
    accepted pose the buffer gets the pose's figures and verdicts (``evaluate_into``) and
    its judgement (``states_into``); the motion from the other buffer's pose, with BRIDGED,
    is checked for crossings, which stay latched in the memory. ``floats`` and ``ints`` are
    the monitor's pack (its state among them), ``marks`` its bytes.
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
    values = _pose(floats, ints, spare)
    fields = ints_table(ints, POSE_FIELDS)
    position = field(values, fields, POSITION)
    position[0], position[1], position[2] = x, y, z
    quaternion_matrix_into(qx, qy, qz, qw, field(values, fields, ROTATION))
    verdicts = _buffer(marks, ints, VERDICT_BUFFERS, spare)
    interfering = evaluate_into(floats, ints, values, verdicts,
                                limits[limit_fields[WARNING_DISTANCE]])
    code = ACCEPTED
    if flags & BRIDGED and _crossings_into(floats, ints, _pose(floats, ints, 1 - spare), values,
                                           field(state, state_fields, MOVES), marks):
        code |= NEWLY_CROSSED
    if states_into(floats, ints, marks, spare, flags & ERRORS != 0) or interfering:
        code |= INTERFERENCE
    judgement = _buffer(marks, ints, JUDGEMENT_BUFFERS, spare)
    levels = judgement[p:]
    memory, memory_fields = _memory(marks, ints), ints_table(ints, MEMORY_FIELDS)
    published, worst = field(memory, memory_fields, PUBLISHED), field(memory, memory_fields,
                                                                      WORST)
    summary = len(levels) - 1
    for k in range(len(levels)):
        worst[k] = max(worst[k], levels[k])
        if levels[k] != published[k]:
            code |= LEVELS_CHANGED
            if levels[k] > published[k] and (levels[k] >= ERROR_LEVEL or (
                    k == summary and published[k] <= OK_LEVEL)):
                code |= ESCALATION
    return code


#: ``monitor_step`` called past numba's dispatcher (``geometry.jit.entry``): its arrays are
#: a monitor's own, made of the signature's types.
_step = entry(monitor_step)
