"""
Can the platform get from A to B? The answer of a certified workspace, and its witness.

A workspace (``workspace.WorkspaceAnalysis`` or ``total_workspace.TotalWorkspace``) splits
what it proved free into parts, joined where a straight motion between them is free, and
groups every piece that may hold a free point by where their free points may meet
(``octree.grouped_parts``). So, for two points of C:

- *connected* when both lie in one part: the witness path through its pieces (each step
  joins two points of one convex piece) is checked by the certified path check
  (``path_check``) at an orientation of the analysis, and is the answer only when the check
  proves it valid;
- *separated* when they lie in different groups, or one lies in a leaf proved not free (out
  of the limits or in a body region for some orientation): no free motion joins them. In a
  box smaller than the default one (``analysis.whole`` false) a motion may leave the box, so
  two groups that both reach its border are not proved separate;
- *undecided* otherwise: in one group but not one part, or in what is not proved either
  way, or a witness the path check could not prove.
"""

from dataclasses import dataclass

import numpy as np

from wire_interference.analysis.path_check import check_path
from wire_interference.geometry.rotation import matrix_to_quaternion

#: The answers, and the exit code of ``--connect`` for each (docs/cli.md).
CONNECTED, SEPARATED, UNDECIDED = 'connected', 'separated', 'undecided'
EXIT_CODES = {CONNECTED: 0, SEPARATED: 1, UNDECIDED: 3}


@dataclass(frozen=True, eq=False)
class Connection:
    """
    The answer for two points: ``answer``, why (``reason``) and, when connected, the witness.

    ``positions`` (m, 3) and ``quaternions`` (m, 4): the witness path, at the analysis'
    orientation (None unless connected); ``report`` its path check (a ``PathReport``).
    """

    answer: str
    reason: str
    positions: np.ndarray = None
    quaternions: np.ndarray = None
    report: object = None


def connect(robot, analysis, start, end):
    """Return the Connection of points ``start`` and ``end`` (3,) of ``analysis``."""
    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    for name, point in (('the start', start), ('the end', end)):
        if analysis.proved_not_free(point):
            return Connection(SEPARATED, f'{name} {point.tolist()} is proved not free: '
                                         f'{analysis.place(point)}')
    first, last = analysis.piece_at(start), analysis.piece_at(end)
    if first is None or last is None:
        return Connection(UNDECIDED, 'a point lies where nothing is proved: '
                                     f'{analysis.place(start)}; {analysis.place(end)}')
    groups, parts = analysis.pieces['group'], analysis.pieces['part']
    if groups[first] != groups[last] and not (_reaches_border(analysis, groups[first])
                                              and _reaches_border(analysis, groups[last])):
        return Connection(SEPARATED, f'{analysis.place(start)} and {analysis.place(end)} are '
                                     'proved separate')
    if parts[first] < 0 or parts[first] != parts[last]:
        return Connection(UNDECIDED, f'{analysis.place(start)} and {analysis.place(end)} are '
                                     'not proved separate, nor joined')
    positions = analysis.witness_path(start, end)
    quaternions = np.tile(matrix_to_quaternion(analysis.path_rotation), (len(positions), 1))
    report = check_path(robot, positions, quaternions)
    if not report.valid:
        return Connection(UNDECIDED, f'both in {analysis.place(start)}, but the path check '
                                     'could not prove the witness path valid',
                          positions, quaternions, report)
    return Connection(CONNECTED, f'both in {analysis.place(start)}: a witness path of '
                                 f'{len(positions) - 1} segment(s), certified',
                      positions, quaternions, report)


def _reaches_border(analysis, group):
    """Return whether a leaf of ``group`` touches the border of a box that is not the whole."""
    if analysis.whole:
        return False
    leaf = analysis.pieces['leaf'][analysis.pieces['group'] == group]
    box = np.asarray(analysis.box, dtype=float)
    return bool(np.any((analysis.leaves['lower'][leaf] <= box[:3])
                       | (analysis.leaves['upper'][leaf] >= box[3:])))
