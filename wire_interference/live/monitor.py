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
  (``wires.crossing.crossed_pairs``), which stay latched until ``reset``.
- Without an accepted pose for ``pose_timeout`` every status is STALE.
- An exception caught by the node in a callback is counted and keeps the summary at ERROR
  until ``reset``, like a crossing.
"""

from dataclasses import dataclass
import math

import numpy as np

from wire_interference.analysis.evaluation import PoseEvaluator, PoseReport
from wire_interference.analysis.robot import WireRobot
from wire_interference.analysis.states import (interference_states, LENGTH_LEVELS, length_states,
                                               LengthState, Level, State, STATE_LEVELS)
from wire_interference.errors import InputError
from wire_interference.geometry.rotation import quaternion_to_matrix
from wire_interference.geometry.tolerances import QUATERNION_NORM_TOLERANCE, RELATIVE_TOLERANCE
from wire_interference.geometry.vectors import dot
from wire_interference.live.log_throttle import shortened
from wire_interference.live.settings import MonitorSettings
from wire_interference.wires.crossing import crossed_pairs
from wire_interference.wires.pair import PAIR_KINDS

#: A pose whose C lies further than this many longest wires (plus the robot's size) from the
#: anchors' centre is rejected: no wire could reach it.
MAX_REACH = 100.0
#: Prefix of every diagnostic status name.
PREFIX = 'wire_interference: '


@dataclass(frozen=True)
class Status:
    """One diagnostic status, as plain data: level, name, message and key-value pairs."""

    level: Level
    name: str
    message: str
    values: tuple = ()


@dataclass(frozen=True, eq=False)
class PoseUpdate:
    """The outcome of an accepted pose: C (3,), R (3, 3), its report, State codes per pair."""

    position: np.ndarray
    rotation: np.ndarray
    report: PoseReport
    pair_states: np.ndarray
    interference: bool
    min_margin: float
    newly_crossed: tuple = ()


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


class Monitor:
    """State of one monitored robot (see the module documentation)."""

    def __init__(self, robot: WireRobot, settings: MonitorSettings = None):
        self.robot = robot
        self.settings = MonitorSettings() if settings is None else settings
        self._evaluator = PoseEvaluator(robot)
        pairs = np.array(robot.pairs, dtype=int).reshape(-1, 2)
        self._first, self._second = pairs[:, 0], pairs[:, 1]
        self._touch = RELATIVE_TOLERANCE * robot.scale
        self._centre = robot.anchors.mean(axis=0).tolist()
        self._reach = MAX_REACH * (float(robot.max_lengths.max()) + robot.scale)
        self._contact = self._touch + robot.wire_diameter
        self.crossed = np.zeros(len(pairs), dtype=bool)
        self.counters = _Counters()
        self.last = None
        self._last_time = None

    def replace(self, robot, settings):
        """
        Return a monitor for new geometry or settings that keeps this one's history.

        Latched crossings and the previous pose carry over when the wires are the same;
        counters always do.
        """
        successor = Monitor(robot, settings)
        successor.counters = self.counters
        if robot.pairs == self.robot.pairs:
            successor.crossed = self.crossed.copy()
        return successor

    def reject(self, reason):
        """Count a pose that could not be used, keeping the reason (shortened)."""
        self.counters.rejected += 1
        self.counters.last_rejection = shortened(reason)

    def record_update(self, rejection=None):
        """Count a parameter update: accepted, or refused for the reason ``rejection``."""
        if rejection is None:
            self.counters.updates_accepted += 1
        else:
            self.counters.updates_rejected += 1
            self.counters.last_update_rejection = shortened(rejection)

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
        ``position`` is C (3 numbers) and ``quaternion`` (x, y, z, w) the orientation.
        """
        try:
            position, rotation = self._checked_pose(frame_id, stamp, now, position, quaternion)
        except InputError as error:
            self.reject(str(error))
            return None
        report = self._evaluator.evaluate(position, rotation)
        newly = self._crossings(now, position, rotation, report)
        pair_states = np.where(self.crossed, State.CROSSED, self._pair_states(report))
        interference = bool(report.interfering or self.crossed.any())
        self.counters.accepted += 1
        self.last = PoseUpdate(position, rotation, report, pair_states, interference,
                               report.min_margin, newly)
        self._last_time = now
        return self.last

    def reset(self):
        """Clear latched crossings and the error latch; return how many crossings there were."""
        count = int(self.crossed.sum())
        self.crossed[:] = False
        self.counters.errors_since_reset = 0
        if self.last is not None:
            report = self.last.report
            self.last = PoseUpdate(self.last.position, self.last.rotation, report,
                                   self._pair_states(report), report.interfering,
                                   self.last.min_margin)
        return count

    def _pair_states(self, report):
        """
        Return the states of the pairs from their wire distances.

        The translational margin is never below the wire distance, so the smaller of the two,
        which the warning is about, is the distance.
        """
        return interference_states(report.pair_interfering, report.pair_distances,
                                   self.settings.warning_distance)

    def stale(self, now):
        """Return True when no pose was accepted within ``pose_timeout`` of ``now``."""
        return self._last_time is None or now - self._last_time > self.settings.pose_timeout

    def levels(self, now):
        """Return the levels of ``statuses(now)``, cheaply (to detect level changes)."""
        if self.stale(now):
            return (Level.STALE,)
        pairs, bodies, lengths = self._levels()
        summary = max(pairs.max(initial=Level.OK), bodies.max(initial=Level.OK), lengths)
        if self.counters.errors_since_reset:
            summary = max(summary, Level.ERROR)
        return (*pairs.tolist(), *bodies.tolist(), lengths, summary)

    def statuses(self, now):
        """Return the diagnostic statuses: see the README for names, levels and values."""
        pairs, bodies, lengths = self._levels()
        statuses = (self._pair_statuses(pairs) + self._body_statuses(bodies)
                    + [self._length_status(lengths)])
        if self.stale(now):
            age = ('no pose accepted yet' if self._last_time is None
                   else f'no pose accepted for {now - self._last_time:.3g} s')
            statuses = [Status(Level.STALE, s.name, f'stale: {age}', s.values)
                        for s in statuses]
        statuses.append(self._summary_status(statuses))
        return statuses

    def _levels(self):
        """Return the levels of the pair statuses, the body statuses and the length status."""
        last = self.last
        has_bodies = bool(self._evaluator.body_rows)
        if last is None:
            return (np.zeros(len(self.robot.pairs), dtype=int),
                    np.zeros(self.robot.wire_count if has_bodies else 0, dtype=int), Level.OK)
        pairs = STATE_LEVELS[last.pair_states]
        bodies = (STATE_LEVELS[self._body_states(last.report).max(axis=0)]
                  if has_bodies else np.zeros(0, dtype=int))
        lengths = Level(LENGTH_LEVELS[length_states(
            last.report.length_margins, self.settings.warning_distance).max()])
        return pairs, bodies, lengths

    def _body_states(self, report):
        """Return the State codes (bodies, n) of every wire against every body."""
        return interference_states(report.body_interfering, report.body_margins,
                                   self.settings.warning_distance)

    def _checked_pose(self, frame_id, stamp, now, position, quaternion):
        if frame_id != self.robot.frame_id:
            raise InputError('frame', f'pose in {frame_id!r}, expected {self.robot.frame_id!r}')
        position = [float(v) for v in position]
        if not all(math.isfinite(v) for v in position):
            raise InputError('position', f'non-finite coordinate in {position}')
        distance = math.dist(position, self._centre)
        if distance > self._reach:
            raise InputError('position', f"{position} is {distance:.3g} from the anchors' "
                                         f'centre: no wire reaches beyond {self._reach:.4g}')
        position = np.array(position)
        rotation = quaternion_to_matrix(quaternion, 'orientation', QUATERNION_NORM_TOLERANCE)
        if not math.isfinite(stamp):
            raise InputError('stamp', f'{stamp} is not finite')
        if stamp == 0.0:
            raise InputError('stamp', 'zero stamp')
        skew = self.settings.max_stamp_skew
        if skew > 0.0 and abs(now - stamp) > skew:
            raise InputError('stamp', f'{now - stamp:+.3g} s from the clock (more than '
                                      f'max_stamp_skew {skew:g} s)')
        return position, rotation

    def _crossings(self, now, position, rotation, report):
        previous = self.last
        if previous is None or self._last_time is None or \
                now - self._last_time > self.settings.pose_timeout:
            return ()
        # Each wire point moves by at most its attachment point's displacement, so a pair
        # whose distance exceeds the two displacements and the contact cannot meet on the way.
        moves = report.attachment_points - previous.report.attachment_points
        moved = np.sqrt(dot(moves, moves))
        candidates = np.flatnonzero(previous.report.pair_distances - moved[self._first]
                                    - moved[self._second] <= self._touch)
        if not len(candidates):
            return ()
        rotated = report.attachment_points - position
        motion = ((previous.position, previous.report.attachment_points),
                  (position, report.attachment_points))
        crossed = np.zeros(len(self._first), dtype=bool)
        crossed[candidates] = crossed_pairs(
            self.robot.anchors, self._first[candidates], self._second[candidates], motion,
            rotated, self._contact, self.robot.scale)
        newly = tuple(int(k) for k in np.flatnonzero(crossed & ~self.crossed))
        self.crossed |= crossed
        return newly

    def _pair_statuses(self, levels):
        statuses = []
        for k, (i, j) in enumerate(self.robot.pairs):
            name = f'{PREFIX}wires {self.robot.pair_name(i, j)}'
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
                ('state', state.label), ('distance', _number(distance)),
                ('translational_margin', _number(margin)),
                ('kind', PAIR_KINDS[report.pair_kinds[k]].value),
                ('crossed', str(bool(self.crossed[k])).lower()))))
        return statuses

    def _body_statuses(self, levels):
        if not len(levels):
            return []
        labels = [row.label for row in self._evaluator.body_rows]
        statuses = []
        for k, wire in enumerate(self.robot.wire_names):
            name = f'{PREFIX}wire {wire} bodies'
            if self.last is None:
                statuses.append(Status(Level.OK, name, 'no pose yet'))
                continue
            report = self.last.report
            states = [State(code) for code in self._body_states(report)[:, k]]
            values = []
            for label, state, margin in zip(labels, states, report.body_margins[:, k]):
                values += [(f'{label}.state', state.label),
                           (f'{label}.margin', _number(margin))]
            touching = [label.replace('.', ' ') for label, state in zip(labels, states)
                        if state == State.INTERFERING]
            message = ('touching ' + ', '.join(touching) if touching else
                       'warning: near a body' if State.WARNING in states else 'clear')
            statuses.append(Status(Level(levels[k]), name, message, tuple(values)))
        return statuses

    def _length_status(self, level):
        name = f'{PREFIX}wire lengths'
        if self.last is None:
            return Status(Level.OK, name, 'no pose yet')
        margins = self.last.report.length_margins
        states = [LengthState(code)
                  for code in length_states(margins, self.settings.warning_distance)]
        values = []
        for k, wire in enumerate(self.robot.wire_names):
            values += [(f'{wire}.length', _number(self.last.report.lengths[k])),
                       (f'{wire}.margin', _number(margins[k])),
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
            ('min_margin', _number(last.min_margin if last else math.nan)),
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
        )
        if level == Level.STALE:
            message = 'stale: no valid pose'
        elif last and last.interference:
            message = 'INTERFERENCE'
        elif counters.errors_since_reset:
            message = f'internal error: {counters.last_error}'
        else:
            message = {Level.WARN: 'warning', Level.OK: 'ok'}.get(level, 'error')
        return Status(level, f'{PREFIX}summary', message, values)


def _number(value):
    return f'{float(value):.9g}'
