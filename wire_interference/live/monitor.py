"""
The live monitor without ROS: one robot's poses, judged, remembered and reported.

The node (``wire_interference.ros.node``) converts messages to calls of ``Monitor`` and its
results to messages; everything that decides something is here and in the modules it
orchestrates, and is tested without rclpy:

- each pose is checked, evaluated, checked for crossings from the one before and judged by
  one compiled kernel (``live.step``); a refused pose is counted with its reason and never
  used for a state (the frame, which Python checks, and the kernel's checks);
- without an accepted pose for ``pose_timeout`` every status is STALE
  (``live.snapshot.is_stale``);
- a crossing stays latched, and an exception caught by the node in a callback keeps the
  summary at ERROR (``analysis.states.summary_level``), until ``reset``;
- the statuses are built from a snapshot (``live.snapshot``, ``live.statuses``), and what
  was published is remembered (``live.published``) for the rule of ``live.publication``;
- the look-ahead (``live.lookahead``) runs at most every ``approach_period`` when
  ``approach_horizon`` is not 0;
- with the tension analysis on, a pose's tensions are computed with it, unless the robot has
  more than ``PER_POSE_FACET_SETS`` facet sets (from 10 wires on, for a platform with 6
  degrees of freedom): then they are deferred (``live.step.DEFERRED``) and computed for the
  newest pose at most every ``tension_period`` (``tension_job``, ``compute_tensions``, in
  the node's worker thread); each pose is judged on the newest and on their bound over the
  motion since (``tensions.capacity.carried_into``), their age in its statuses;
- a new geometry or new settings (``replace``) judge the newest pose again at once.
"""

import dataclasses
import math
import threading

import numpy as np

from wire_interference.analysis.approach import time_to_interference
from wire_interference.analysis.evaluation import complete_body_margins, PoseEvaluator
from wire_interference.analysis.parameter_file import DEFAULT_NODE_NAME
from wire_interference.analysis.robot import WireRobot
from wire_interference.analysis.states import Level, State
from wire_interference.geometry.rotation import quaternion_message
from wire_interference.geometry.tolerances import QUATERNION_NORM_TOLERANCE
from wire_interference.live import snapshot as snapshots
from wire_interference.live.counters import Counters
from wire_interference.live.lookahead import LookAhead
from wire_interference.live.published import PublishedLevels, SETTLED
from wire_interference.live.settings import MonitorSettings
from wire_interference.live.statuses import monitor_statuses
from wire_interference.live.step import (ACCEPTED, BRIDGED, DEFERRED, ERRORS, INTERFERENCE,
                                         LEVELS_CHANGED, NEWLY_CROSSED, PoseUpdate,
                                         POSITION_NOT_FINITE, POSITION_UNREACHABLE,
                                         QUATERNION_BASE, REFUSAL, STAMP_NOT_FINITE, STAMP_ZERO,
                                         StepArrays, TENSION_POSE)
from wire_interference.tensions.capacity import capacity_of, output_size, PER_POSE_FACET_SETS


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
        #: The robot's evaluator (read only: the look-ahead's path check shares it).
        self.evaluator = PoseEvaluator(robot)
        #: The bodies of the reports' body rows (``PoseReport.body_rows``).
        self.body_rows = self.evaluator.body_rows
        self._arrays = StepArrays(self.evaluator, self.settings)
        # The lock that keeps the tension worker's installs apart from the poses' kernel.
        self._tension_lock = threading.Lock()
        #: Whether the tensions are deferred (the module documentation).
        tensions = self.evaluator.tensions
        self.tensions_deferred = (tensions is not None
                                  and len(tensions.facet_sets) > PER_POSE_FACET_SETS)
        self._tension_job = None  # the stamp of the newest tension job
        self._published = PublishedLevels(self._arrays.memory)
        self.counters = Counters()
        self._lookahead = LookAhead(self.settings, robot.frame_id, self.counters)
        self._current = 0
        #: The newest accepted pose's PoseUpdate (None before one), when it came (the
        #: monitor's clock) and its stamp (s).
        self.last = self.last_time = self.last_stamp = None
        self._newest_refused = False
        self._timeout = self.settings.pose_timeout
        self._frame_id = robot.frame_id

    def warm_up(self):
        """
        Compile, or load from the cache, every kernel of its poses, statuses and look-ahead.

        A scratch monitor of the same robot and settings takes two poses at the anchors'
        centre, renders every status (body margins completed), has an error and is reset; a
        look-ahead from there finds a violation and says where. Nothing of this monitor
        changes. The node calls it before it subscribes, so that its first pose and the first
        statuses it renders are as fast as the thousandth (a kernel compiled in the node's
        executor holds its poses for seconds); its helper processes warm up their own kernels.
        """
        scratch = Monitor(self.robot, self.settings, self.name)
        centre = tuple(float(value) for value in self.robot.anchors.mean(axis=0))
        for stamp in (1.0, 1.0 + 0.5 * self.settings.pose_timeout):
            scratch.pose(self._frame_id, stamp, stamp, centre, (0.0, 0.0, 0.0, 1.0))
        scratch.statuses(stamp)
        report = scratch.last.report  # its body margins, whether or not left as bounds
        complete_body_margins(report.evaluator.floats, report.evaluator.ints,
                              report.values.copy())
        scratch.escalated(stamp)
        if scratch.tensions_deferred:
            scratch.compute_tensions(scratch.tension_job(stamp))
        scratch.record_error('warm up', RuntimeError('warm up'))
        scratch.reset()
        scratch.replace(self.robot, self.settings)
        horizon = self.settings.approach_horizon
        if horizon:  # turning, and out of every length limit within it: a violation found
            away = np.array([2.0 * self._arrays.reach / horizon, 0.0, 0.0])
            time_to_interference(self.robot, 1.0, centre, (0.0, 0.0, 0.0, 1.0), away,
                                 np.array([0.0, 0.0, 1.0]), horizon, evaluator=self.evaluator)

    @property
    def crossed(self):
        """Return, per pair, whether a crossing is latched (until ``reset``)."""
        return self._arrays.memory['latched']

    @property
    def approach(self):
        """Return the newest look-ahead's ``analysis.approach.Approach`` (None: none, or off)."""
        return self._lookahead.approach

    def replace(self, robot, settings):
        """
        Return a monitor for new geometry or settings that keeps this one's history and sight.

        Counters and the twist always carry over; latched crossings when the pairs are the
        same, and what was published when the statuses are; the look-ahead's answer when it
        would be the same (same robot, horizon and resolution), else its newest job is run
        again. The newest accepted pose is judged again at once, under the new parameters
        (refused by them, the new monitor has none: stale).
        """
        successor = Monitor(robot, settings, self.name)
        successor.counters = self.counters
        successor._lookahead.counters = self.counters
        if robot.pairs == self.robot.pairs:
            successor.crossed[:] = self.crossed
        if successor.same_statuses(self):
            successor._published.carry(self._published)
        same = robot is self.robot and all(
            getattr(settings, name) == getattr(self.settings, name)
            for name in ('approach_horizon', 'path_resolution'))
        successor._lookahead.carry(self._lookahead, same)
        if self.last is not None:
            position, quaternion, stamp, arrival = self._arrays.inputs(self._current)
            successor._judge(self._frame_id, stamp, arrival, position, quaternion, False, False)
        successor._newest_refused = self._newest_refused
        return successor

    def reject(self, reason):
        """Count a pose that could not be used, keeping the reason (shortened)."""
        self._newest_refused = True
        self.counters.reject(reason)

    def record_update(self, rejection=None):
        """Count a parameter update: accepted, or refused for the reason ``rejection``."""
        self.counters.update(rejection)

    def record_path(self, refusal=None):
        """Count a path sent to ``~/check_path``: checked, or refused for ``refusal``."""
        self.counters.path(refusal)

    def record_error(self, where, error):
        """
        Count an unexpected exception caught by the node in callback ``where``.

        The newest pose is judged again: its summary is ERROR until ``reset``.
        """
        self.counters.error(where, error)
        self._judge_again()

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
        bridged = self.last is not None and now - self.last_time <= self._timeout
        return self._judge(frame_id, stamp, now, position, quaternion, bridged, True)

    def _judge(self, frame_id, stamp, now, position, quaternion, bridged, counted):
        """
        Judge a pose (``pose``): ``bridged``, check the motion from the newest for crossings.

        ``counted``: a pose that came (accepted or refused), not one judged again.
        """
        if frame_id != self._frame_id:
            if counted:
                self.reject(f'frame: pose in {frame_id!r}, expected {self._frame_id!r}')
            return None
        x, y, z = position
        qx, qy, qz, qw = quaternion
        spare = 1 - self._current
        flags = spare | (BRIDGED if bridged else 0) | (
            ERRORS if self.counters.errors_since_reset else 0) | (
            DEFERRED if self.tensions_deferred else 0)
        with self._tension_lock:
            code = self._arrays.step(flags, x, y, z, qx, qy, qz, qw, stamp, now)
        if code & REFUSAL != ACCEPTED:
            if counted:
                self.reject(self._rejection(code & REFUSAL, (x, y, z), (qx, qy, qz, qw),
                                            stamp, now))
            return None
        update = self._arrays.updates[spare]
        update.report.renew()
        update.code = code
        if code & NEWLY_CROSSED:  # only after an accepted pose: the previous buffer
            update.newly_crossed = tuple(int(k) for k in np.flatnonzero(
                (update.pair_states == State.CROSSED) & (self.last.pair_states != State.CROSSED)))
        elif update.newly_crossed:
            update.newly_crossed = ()
        if counted:
            self.counters.accepted += 1
            self._newest_refused = False
        self._current, self.last, self.last_time, self.last_stamp = spare, update, now, stamp
        return update

    def twist(self, frame_id, now, linear, angular):
        """Take a twist of the platform for the look-ahead (``live.lookahead``); return it."""
        return self._lookahead.twist(frame_id, now, linear, angular)

    def approach_job(self, now):
        """Return what the next look-ahead starts from, or None (``live.lookahead``)."""
        if self.settings.approach_horizon == 0.0 or self.stale(now):
            return None
        return self._lookahead.job(now, self.last_stamp, self.last)

    def look_ahead(self, job):
        """Run the look-ahead of an ``approach_job`` and keep it; return its Approach."""
        return self._lookahead.run(self.robot, self.evaluator, job)

    def tension_job(self, now):
        """
        Return the newest pose for its tensions to be computed: its TENSION_POSE and R (3, 3).

        None unless the tensions are deferred, the newest pose is fresh, carries earlier
        tensions than its own and was not handed out already.
        """
        last = self.last
        if (not self.tensions_deferred or self.stale(now) or last.tension_stamp == self.last_stamp
                or self._tension_job == self.last_stamp):
            return None
        self._tension_job = self.last_stamp
        pose = np.empty(TENSION_POSE.size({'n': self.robot.wire_count}))
        fields = TENSION_POSE.views(pose, {'n': self.robot.wire_count})
        quaternion = np.array(self._arrays.inputs(self._current)[1])
        fields['tension_stamp'][0] = self.last_stamp
        fields['tension_position'][:] = last.position
        fields['tension_quaternion'][:] = quaternion / np.linalg.norm(quaternion)
        fields['tension_lengths'][:] = last.report.lengths
        return pose, last.rotation.copy()

    def compute_tensions(self, job):
        """
        Compute a ``tension_job``'s tensions and make them the newest that poses carry.

        One thread at a time (the node's tension worker): it works in the evaluator's tension
        arrays, which nothing else of the monitor uses (the kernel and the path check have
        their own). Return the pose's stamp, its Capacity and its wires' lengths (n,), or None
        when tensions of a later pose came first.
        """
        pose, rotation = job
        n = self.robot.wire_count
        fields = TENSION_POSE.views(pose, {'n': n})
        out = np.concatenate([np.empty(output_size(n)), pose])
        self.evaluator.tensions.evaluate_into(fields['tension_position'], rotation,
                                              out[:output_size(n)])
        with self._tension_lock:
            if not self._arrays.install_tensions(out):
                return None
        return (float(fields['tension_stamp'][0]), capacity_of(out[:output_size(n)]),
                fields['tension_lengths'].copy())

    def stale(self, now):
        """Return True when no pose was accepted within ``pose_timeout`` of ``now``."""
        return snapshots.is_stale(self.last_time, now, self.settings)

    def time_to_interference(self, stamp):
        """Return the newest look-ahead's time counted from a pose stamped ``stamp`` (s)."""
        return snapshots.time_to_interference(self.approach, stamp, self.settings)

    def time_left(self):
        """Return the newest look-ahead's time at the newest accepted pose (None: unknown)."""
        return None if self.last_stamp is None else self.time_to_interference(self.last_stamp)

    def _rejection(self, code, position, quaternion, stamp, now):
        """Return the reason for a pose that ``monitor_step`` refused with ``code``."""
        position = [float(v) for v in position]
        centre = self.robot.anchors.mean(axis=0)
        if code == POSITION_NOT_FINITE:
            return f'position: non-finite coordinate in {position}'
        if code == POSITION_UNREACHABLE:
            distance = math.dist(position, centre)
            return (f"position: {position} is {distance:.3g} from the anchors' centre: no wire "
                    f'reaches beyond {self._arrays.reach:.4g}')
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
        self._judge_again()
        return count

    def _judge_again(self):
        """Judge the newest pose again, its crossings and error latch as they are now."""
        last = self.last
        if last is None:
            return
        latched = self._arrays.judge(self._current, bool(self.counters.errors_since_reset))
        interfering = INTERFERENCE if latched or last.report.interfering else 0
        last.code = (last.code & ~INTERFERENCE) | interfering | LEVELS_CHANGED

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
        return tuple(self.last.levels.tolist())

    def _levels_now(self, now):
        """Return the statuses' levels at ``now`` for the publication memory (None: stale)."""
        return None if self.stale(now) else self.last.levels

    def escalated(self, now):
        """
        Return whether, at ``now``, statuses are worse than published for want of a pose.

        The stream went stale while they were published live, or a callback error latched
        the summary at ERROR above its published level (escalations of a pose come with its
        code, ESCALATION).
        """
        return self._published.escalated(self._levels_now(now))

    def same_statuses(self, other):
        """Return whether another monitor publishes the same statuses, in the same order."""
        return ((self.robot.wire_names, len(self.body_rows), self.robot.statics is None)
                == (other.robot.wire_names, len(other.body_rows), other.robot.statics is None))

    def changes(self, now, falls=SETTLED):
        """Return which statuses to publish at ``now`` for a change (``live.published``)."""
        return self._published.changes(self._levels_now(now), falls)

    def new_window(self):
        """Begin a window of worst levels: from now on, each status's worst is its level."""
        self._published.new_window(None if self.last is None else self.last.levels)

    def published(self, now, only=None):
        """
        Record that the statuses of ``now`` went out (``only``: those the mask marks).

        Whoever publishes the statuses calls it; the next poses compare with what it
        records, stale statuses recording STALE_PUBLISHED.
        """
        self._published.record(self._levels_now(now), only)

    def statuses(self, now, only=None):
        """
        Return the diagnostic statuses at ``now`` (``live.statuses``): nothing is written.

        ``only``, a mask over them (``changes``), keeps those it marks.
        """
        return monitor_statuses(self.snapshot(now, only), self.evaluator)

    def snapshot(self, now, only=None):
        """
        Return what the statuses of ``now`` are built from, in arrays of its own.

        ``only``, a mask over the statuses (``changes``), names those it is for.
        """
        last = self.last
        pose = None if last is None else (last.report.values.copy(),
                                          last.report.verdicts.copy(), last.judgement.copy(),
                                          last.code, last.tension_buffer.copy())
        return snapshots.StatusSnapshot(now, self.prefix, self.settings, self.last_time,
                                        self.last_stamp, pose, self.crossed.copy(),
                                        dataclasses.replace(self.counters), self.approach,
                                        only)
