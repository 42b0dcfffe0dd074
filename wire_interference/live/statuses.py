"""
The monitor's diagnostic statuses as plain data: their names, levels, messages and values.

``monitor_statuses(snapshot, evaluator)`` is a pure function of a ``live.snapshot.StatusSnapshot``
(the monitor's state at a moment, in arrays of the snapshot's own) and the robot's evaluator:
building the statuses writes nothing but the snapshot's own derived figures; whoever
publishes them tells the monitor so (``Monitor.published``). The levels are the judgement's
(``live.step``, by ``analysis.states``' rules): nothing here decides one. Names, levels and
key-values are the contract of docs/node.md.
"""

from dataclasses import dataclass
import math

import numpy as np

from wire_interference.analysis.evaluation import PoseReport
from wire_interference.analysis.orientation_sets import orientation_margin
from wire_interference.analysis.states import (interference_states, length_states, LengthState,
                                               Level, State, TensionState)
from wire_interference.live.step import PoseUpdate, step_sizes
from wire_interference.tensions.capacity import capacity_of
from wire_interference.wires.pair import PAIR_KINDS


@dataclass(frozen=True)
class Status:
    """One diagnostic status, as plain data: level, name, message and key-value pairs."""

    level: Level
    name: str
    message: str
    values: tuple = ()


#: A pair status's message in the states that have a fixed one (WARNING gives its distance).
PAIR_MESSAGES = {State.CROSSED: 'crossed (latched until ~/reset)',
                 State.INTERFERING: 'interfering'}


def status_number(value):
    """Return a number as the statuses write it (9 significant digits)."""
    return f'{float(value):.9g}'


class _Moment:
    """What the statuses of a snapshot read: the snapshot, the robot, the newest pose."""

    def __init__(self, snapshot, evaluator):
        self.snapshot, self.settings = snapshot, snapshot.settings
        self.robot, self.body_rows, self.prefix = evaluator.robot, evaluator.body_rows, \
            snapshot.prefix
        self.crossed, self.counters = snapshot.crossed, snapshot.counters
        self.last = None
        if snapshot.pose is not None:
            values, verdicts, judgement, code, tension_buffer = snapshot.pose
            self.last = PoseUpdate(PoseReport(evaluator, values, verdicts), judgement,
                                   step_sizes(evaluator), tension_buffer)
            self.last.code = code


def monitor_statuses(snapshot, evaluator):
    """
    Return the statuses of a snapshot: pairs, wires against bodies, lengths, tensions, summary.

    Without an accepted pose within ``pose_timeout`` every status is STALE. The snapshot's
    ``only``, a mask over the statuses, keeps those it marks (the summary always, last), and
    builds no other.
    """
    moment = _Moment(snapshot, evaluator)
    last, robot, now = moment.last, moment.robot, snapshot.now
    n, p = robot.wire_count, len(robot.pairs)
    w = n if moment.body_rows else 0
    t = 0 if robot.statics is None else 1
    # Indices as Python ints: a change renders a few statuses, and numpy calls on the whole
    # mask would cost more than they do.
    only = snapshot.only
    keep = range(p + w + t + 2) if only is None else np.flatnonzero(only).tolist()
    statuses = (_pair_statuses(moment, last, [k for k in keep if k < p])
                + _body_statuses(moment, last, [k - p for k in keep if p <= k < p + w])
                + ([_length_status(moment, last)] if p + w in keep else [])
                + ([_tension_status(moment, last)] if t and p + w + 1 in keep else []))
    if snapshot.stale():
        age = ('no pose accepted yet' if snapshot.last_time is None
               else f'no pose accepted for {now - snapshot.last_time:.3g} s')
        statuses = [Status(Level.STALE, s.name, f'stale: {age}', s.values) for s in statuses]
    statuses.append(_summary_status(moment, statuses))
    return statuses


def _pair_statuses(moment, last, wanted):
    """Return the statuses of the pairs ``wanted`` (indices)."""
    robot = moment.robot
    names = [f'{moment.prefix}wires {robot.pair_name(*robot.pairs[k])}' for k in wanted]
    if last is None or not wanted:
        return [Status(Level.OK, name, 'no pose yet') for name in names]
    report, crossed = last.report, moment.crossed
    margins, kinds = report.translational_margins(np.array(wanted, dtype=np.int64))
    pair_states, pair_levels = last.pair_states, last.pair_levels
    distances = report.pair_distances
    statuses = []
    for k, name in zip(wanted, names):
        state, distance, margin = State(pair_states[k]), distances[k], margins[k]
        if state == State.WARNING:
            message = f'warning: {min(distance, margin):.4g} from interference'
        else:
            message = PAIR_MESSAGES.get(state, 'clear')
        statuses.append(Status(Level(pair_levels[k]), name, message, (
            ('state', state.label), ('distance', status_number(distance)),
            ('translational_margin', status_number(margin)),
            ('kind', PAIR_KINDS[kinds[k]].value),
            ('crossed', str(bool(crossed[k])).lower()))))
    return statuses


def _body_statuses(moment, last, wanted):
    """Return the statuses of the wires ``wanted`` (indices) against the bodies."""
    robot, rows = moment.robot, moment.body_rows
    names = [f'{moment.prefix}wire {robot.wire_names[k]} bodies' for k in wanted]
    if last is None or not wanted:
        return [Status(Level.OK, name, 'no pose yet') for name in names]
    labels = [row.label for row in rows]
    report = last.report
    margins = report.body_margins[:, wanted]
    codes = interference_states(report.body_interfering[:, wanted], margins,
                                moment.settings.warning_distance)
    statuses = []
    for column, (k, name) in enumerate(zip(wanted, names)):
        states = [State(code) for code in codes[:, column]]
        values = []
        for label, state, margin in zip(labels, states, margins[:, column]):
            values += [(f'{label}.state', state.label),
                       (f'{label}.margin', status_number(margin))]
        touching = [label.replace('.', ' ') for label, state in zip(labels, states)
                    if state == State.INTERFERING]
        message = ('touching ' + ', '.join(touching) if touching else
                   'warning: near a body' if State.WARNING in states else 'clear')
        statuses.append(Status(Level(last.body_levels[k]), name, message, tuple(values)))
    return statuses


def _length_status(moment, last):
    robot = moment.robot
    name = f'{moment.prefix}wire lengths'
    if last is None:
        return Status(Level.OK, name, 'no pose yet')
    margins = last.report.length_margins
    states = [LengthState(code)
              for code in length_states(margins, moment.settings.warning_distance)]
    values = []
    for k, wire in enumerate(robot.wire_names):
        values += [(f'{wire}.length', status_number(last.report.lengths[k])),
                   (f'{wire}.margin', status_number(margins[k])),
                   (f'{wire}.state', states[k].label)]
    outside = [w for w, s in zip(robot.wire_names, states) if s == LengthState.OUTSIDE]
    level = Level(last.length_level)
    message = (f'outside limits: {", ".join(outside)}' if outside else
               'near a limit' if level == Level.WARN else 'within limits')
    return Status(level, name, message, tuple(values))


def _tension_status(moment, last):
    """Return the status of the tensions: whether the wires can hold the platform (node.md)."""
    robot = moment.robot
    name = f'{moment.prefix}tensions'
    if last is None:
        return Status(Level.OK, name, 'no pose yet')
    capacity = capacity_of(last.capacity)
    state, level = TensionState(capacity.state), Level(last.tension_level)
    at_max = [robot.wire_names[k] for k in capacity.at_max]
    at_min = [robot.wire_names[k] for k in capacity.at_min]
    limiting = ', '.join([f'{wire} at max' for wire in at_max]
                         + [f'{wire} at min' for wire in at_min])
    # The age of the tensions: 0 when computed with the pose, else how much earlier the pose
    # they were computed for is stamped (deferred tensions, live.monitor).
    age = moment.snapshot.last_stamp - last.tension_stamp
    values = [('state', state.label), ('age', status_number(age)),
              ('capacity_margin', status_number(capacity.margin)),
              ('static_margin', status_number(capacity.static_margin)),
              ('at_max_tension', ', '.join(at_max)), ('at_min_tension', ', '.join(at_min))]
    for k, wire in enumerate(robot.wire_names):
        values.append((f'{wire}.tension', 'none' if capacity.tensions is None
                       else status_number(capacity.tensions[k])))
    # Tensions of an earlier pose bound this one's margin (tensions.capacity.carried_into).
    bound = '' if age == 0.0 else 'at least '
    if state == TensionState.SINGULAR:
        message = 'singular: the wires cannot balance every wrench'
    elif state == TensionState.NOT_HELD and age:
        message = f'cannot be held, proved {age:.3g} s after a pose not held ({limiting})'
    elif state == TensionState.NOT_HELD:
        message = f'cannot be held: capacity margin {capacity.margin:.4g} N ({limiting})'
    elif state == TensionState.UNPROVED:
        message = f'not proved held, {age:.3g} s after the pose whose tensions were computed'
        if math.isfinite(capacity.margin):
            message += f' (capacity margin at least {capacity.margin:.4g} N)'
    else:
        message = (f'{"warning: " if level == Level.WARN else ""}held, capacity margin '
                   f'{bound}{capacity.margin:.4g} N')
    return Status(level, name, message, tuple(values))


def _summary_status(moment, statuses):
    robot, counters, last = moment.robot, moment.counters, moment.last
    if moment.snapshot.stale():
        level = Level.STALE
    else:
        level = Level(last.summary_level)  # a callback error's ERROR included
    values = (
        ('interference', str(bool(last and last.interference)).lower()),
        ('min_margin', status_number(last.min_margin if last else math.nan)),
        ('orientation_margin', status_number(orientation_margin(last.report) if last
                                             else math.nan)),
        ('crossed_pairs', ', '.join(robot.pair_name(*robot.pairs[k])
                                    for k in np.flatnonzero(moment.crossed))),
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
    ) + _approach_values(moment) + (
        ('twists_rejected', str(counters.twists_rejected)),
        ('last_twist_rejection', counters.last_twist_rejection),
    )
    if level == Level.STALE:
        message = 'stale: no valid pose'
    elif last.interference:
        message = 'INTERFERENCE'
    elif last.tension_level == Level.ERROR:
        message = ('TENSIONS: not proved held' if last.tension_state == TensionState.UNPROVED
                   else 'TENSIONS: the platform cannot be held')
    elif counters.errors_since_reset:
        message = f'internal error: {counters.last_error}'
    else:
        message = {Level.WARN: 'warning', Level.OK: 'ok'}.get(level, 'error')
    return Status(level, f'{moment.prefix}summary', message, values)


def _approach_values(moment):
    """Return the look-ahead's key-values: its time at the newest pose and what comes first."""
    if moment.settings.approach_horizon == 0.0:
        return (('time_to_interference', 'off'), ('first_interference', ''))
    time = moment.snapshot.time_left()
    if time is None:
        return (('time_to_interference', 'unknown'), ('first_interference', ''))
    return (('time_to_interference', status_number(time)),
            ('first_interference', moment.snapshot.approach.what))
