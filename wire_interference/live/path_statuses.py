"""
The report of a path check as diagnostic statuses (the node publishes them on ~/path_report).

One summary status, ``<prefix>path``: OK when the path is certified valid, ERROR when it is
not or was refused, with key-values ``valid``, ``certified``, ``violations``,
``first_violation``, ``min_margin``, ``min_margin_segment``, ``min_margin_fraction``,
``segments_checked``, ``pieces`` (``refused`` instead when the path was refused whole).
Then one status per violation, ``<prefix>path violation <k>`` (k from 0, at most
MAX_VIOLATION_STATUSES; the summary counts them all): ERROR, or WARN for an unresolved
interval, with ``kind``, ``subject``, ``segment``, ``fraction`` (``fraction_end``,
``clear_until``),
``wires`` or ``wire`` (``obstacle``), ``value``, ``position`` and ``quaternion``.
"""

from wire_interference.analysis.path_check import describe, ViolationKind
from wire_interference.analysis.states import Level
from wire_interference.live.statuses import Status, status_number

#: The most violations a path report lists as statuses of their own.
MAX_VIOLATION_STATUSES = 100


def path_statuses(robot, report, prefix):
    """Return the statuses of a PathReport."""
    first = describe(robot, report.violations[0]) if report.violations else ''
    total = len(report.violations) + report.violations_left_out
    if report.valid:
        message = 'valid (certified)'
    else:
        message = ('NOT VALID' if report.certified else 'NOT VALID (not certified)') + (
            f': {first}' if first else '')
    summary = Status(Level.OK if report.valid else Level.ERROR, f'{prefix}path', message, (
        ('valid', _flag(report.valid)), ('certified', _flag(report.certified)),
        ('violations', str(total)), ('first_violation', first),
        ('min_margin', status_number(report.min_margin)),
        ('min_margin_segment', str(report.min_margin_at[0])),
        ('min_margin_fraction', status_number(report.min_margin_at[1])),
        ('segments_checked', str(report.segments_checked)), ('pieces', str(report.pieces))))
    statuses = [summary]
    for k, violation in enumerate(report.violations[:MAX_VIOLATION_STATUSES]):
        values = [('kind', violation.kind.label), ('subject', violation.subject),
                  ('segment', str(violation.segment)),
                  ('fraction', status_number(violation.fraction))]
        if violation.fraction_end is not None:
            values.append(('fraction_end', status_number(violation.fraction_end)))
        if violation.clear_until is not None:
            values.append(('clear_until', status_number(violation.clear_until)))
        if violation.wires is not None:
            values.append(('wires', robot.pair_name(*violation.wires)))
        elif violation.wire is not None:
            values.append(('wire', robot.wire_names[violation.wire]))
        if violation.obstacle is not None:
            values.append(('obstacle', violation.obstacle))
        values += [('value', status_number(violation.value)),
                   ('position', ' '.join(status_number(v) for v in violation.position)),
                   ('quaternion', ' '.join(status_number(v) for v in violation.quaternion))]
        level = Level.WARN if violation.kind == ViolationKind.UNRESOLVED else Level.ERROR
        statuses.append(Status(level, f'{prefix}path violation {k}',
                               describe(robot, violation), tuple(values)))
    return statuses


def refused_statuses(reason, prefix):
    """Return the statuses of a path refused whole (``reason`` names the pose and why)."""
    return [Status(Level.ERROR, f'{prefix}path', f'refused: {reason}', (
        ('valid', 'false'), ('certified', 'false'), ('refused', reason)))]


def _flag(value):
    return str(bool(value)).lower()
