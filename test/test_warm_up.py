"""
``Monitor.warm_up`` leaves nothing to compile for the node's own thread.

The node calls it before it subscribes; a kernel first called later, on a pose or a status,
would be compiled (or loaded) in its executor, and hold its poses meanwhile: seconds on a
first start, past ``pose_timeout``, so that the monitor goes STALE and misses a crossing. In
a fresh interpreter, every kernel of the package is counted before and after what the
node's thread does with poses: a drive across an interference line (the demo's), the
publication of its statuses, every status, a few of them (an escalation's), a refused pose, a
callback error, a reset, a parameter update and the look-ahead.
"""

import json
import subprocess
import sys

from conftest import PROCESS_TIMEOUT
import pytest
from robots import PAPER_FILE

from wire_interference.geometry.jit import COMPILED

pytestmark = pytest.mark.skipif(not COMPILED, reason='numba is not installed')

PROGRAM = """
import json, sys
import numba
import numpy as np
from wire_interference.analysis.crossing_path import crossing_path
from wire_interference.analysis.parameter_file import load_robot
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion
from wire_interference.live.monitor import Monitor
from wire_interference.live.publication import StatusPublication


def signatures():
    found = {}
    for name, module in list(sys.modules.items()):
        if name.startswith('wire_interference'):
            for attribute, value in list(vars(module).items()):
                if isinstance(value, numba.core.dispatcher.Dispatcher):
                    found[f'{value.py_func.__module__}.{value.__name__}'] = len(
                        value.signatures)
    return found


robot = load_robot(sys.argv[1])
rotation = euler_zxz_to_matrix(0.0, 45.0, 0.0)
quaternion = tuple(matrix_to_quaternion(rotation))
name, start, end = crossing_path(robot, rotation, 1.0)
monitor = Monitor(robot)
if sys.argv[2] == 'warm':
    monitor.warm_up()
# As the node's executor uses it: statuses sent at once, snapshots handed off (the status
# process builds them, not this thread).
publication = StatusPublication(monitor, 0.1, lambda statuses: None, lambda snapshot: None)
before = signatures()
crossed = False
for k, s in enumerate([0.0, 0.15, 0.3, 0.45, 0.55, 1.0]):
    t = 1.0 + 0.01 * k
    update = monitor.pose('world', t, t, tuple(start + s * (end - start)), quaternion)
    crossed = crossed or bool(update.newly_crossed)
    if update.levels_changed:
        publication.after_pose(update, t)
    publication.watch(t)
    publication.every(t)
    monitor.statuses(t)
    only = np.zeros(len(robot.pairs) + robot.wire_count + 2, dtype=bool)
    only[[0, -2]] = True
    monitor.statuses(t, only)
    job = monitor.approach_job(t)
    if job is not None:
        monitor.look_ahead(job)
monitor.pose('elsewhere', t, t, tuple(end), quaternion)
monitor.record_error('test', RuntimeError('test'))
publication.watch(t)
monitor.reset()
monitor = monitor.replace(robot, monitor.settings)
monitor.statuses(t + 10.0)
after = signatures()
print(json.dumps({'crossed': crossed, 'kernels': len(after),
                  'late': sorted(k for k in after if after[k] > before.get(k, 0))}))
"""


def _late_kernels(mode):
    """Return the JSON answer of PROGRAM, run with or without the warm-up (``mode``)."""
    result = subprocess.run([sys.executable, '-c', PROGRAM, str(PAPER_FILE), mode],
                            capture_output=True, text=True, timeout=PROCESS_TIMEOUT)
    assert result.returncode == 0, result.stderr[-3000:]
    return json.loads(result.stdout)


def test_after_the_warm_up_no_pose_status_or_look_ahead_compiles_a_kernel():
    answer = _late_kernels('warm')
    assert answer['crossed'], 'the drive did not cross the line: it proves nothing'
    assert answer['late'] == []


def test_without_it_the_first_pose_and_statuses_compile_their_kernels():
    # The count above can fail: without the warm-up it finds the kernels of a pose.
    answer = _late_kernels('cold')
    assert 'wire_interference.live.step.states_into' in answer['late']
    assert 'wire_interference.analysis.orientation_sets.margin_levers_into' in answer['late']
