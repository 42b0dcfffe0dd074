"""Start-up of the node: failures exit 2 with one line naming what and why; a Ctrl-C, quietly."""

import pathlib
import signal
import subprocess
import sys
import time

from conftest import PROCESS_TIMEOUT
from node_process import STOP_ALLOWANCE, wait_until
import pytest
from robots import PAPER_FILE
from wire_interference.ros import process

pytestmark = pytest.mark.ros

RCL_REFUSES = "wire_interference:\n  ros__parameters:\n    anchors: [1.0, 'a']\n"
NOT_YAML = 'wire_interference:\n  ros__parameters:\n    anchors: [1.0, 2.0\n  bad: : :\n'


def start(tmp_path, *arguments, text=None):
    """Run the node with these ROS arguments; return (exit code, stderr lines)."""
    params = tmp_path / 'robot.yaml'
    params.write_text(PAPER_FILE.read_text() if text is None else text)
    arguments = [str(params) if a == 'PARAMS' else a for a in arguments]
    result = subprocess.run([sys.executable, '-m', 'wire_interference.ros.process', '--ros-args',
                             *arguments], capture_output=True, text=True, timeout=PROCESS_TIMEOUT)
    return result.returncode, [line for line in result.stderr.splitlines() if line.strip()]


@pytest.mark.parametrize('arguments, text, expected', [
    (['--params-file', 'MISSING.yaml'], None,
     '--params-file: cannot read MISSING.yaml: No such file or directory'),
    (['--params-file', 'PARAMS'], NOT_YAML, 'is not valid YAML: '),
    (['--params-file', 'PARAMS'], RCL_REFUSES, 'rcl cannot parse this file: '),
    (['--params-file', 'PARAMS', '--no-such-option'], None,
     '--ros-args: unknown argument --no-such-option'),
    (['--params-file', 'PARAMS', '-p', 'warning_distance'], None,
     '-p warning_distance: rcl cannot parse this rule'),
    (['--params-file', 'PARAMS', '-p', 'warning_distance:=near'], None,
     "warning_distance: expected a double, got the string 'near'"),
])
def test_a_bad_start_exits_2_with_one_line(tmp_path, arguments, text, expected):
    code, lines = start(tmp_path, *arguments, text=text)
    assert code == 2, lines
    assert len(lines) == 1, lines
    assert lines[0].startswith('interference_monitor: error: ') and expected in lines[0], lines


#: A sitecustomize that ends the node's status process (a child run with ``-c``, its last
#: argument its niceness) before it imports anything: the node's own process runs with ``-m``.
ENDS_THE_STATUS_PROCESS = """
import os, sys
if sys.argv[:1] == ['-c'] and sys.argv[-1] == '{niceness}':
    os._exit(3)
"""


def test_a_status_process_that_cannot_start_exits_2_with_one_line(tmp_path, monkeypatch):
    """The node waits for its status process before it subscribes: one that ends, ends it."""
    from wire_interference.ros.node import STATUS_NICENESS
    hook = tmp_path / 'hook'
    hook.mkdir()
    (hook / 'sitecustomize.py').write_text(ENDS_THE_STATUS_PROCESS.format(
        niceness=STATUS_NICENESS))
    monkeypatch.setenv('PYTHONPATH', str(hook))
    code, lines = start(tmp_path, '--params-file', 'PARAMS')
    assert code == 2, lines
    assert lines[-1] == ('interference_monitor: error: wire_interference statuses: the '
                         'process ended (exit code 3)'), lines
    assert len(lines) == 2 and lines[0].startswith('[INFO]'), lines  # the kernels' note


def importing_rclpy(pid):
    """
    Whether the node's ``main`` has begun importing rclpy: its C extension is mapped.

    ``main`` sets its signal handlers before it imports rclpy, whatever the machine's speed.
    """
    try:
        return b'_rclpy_pybind11' in pathlib.Path(f'/proc/{pid}/maps').read_bytes()
    except OSError:
        return False


def test_the_process_module_imports_nothing_heavy_before_its_signal_handlers():
    """The console script imports ros.process: neither rclpy nor numba comes with it."""
    code = ('import sys, wire_interference.ros.process; '
            'print(sorted(m for m in ("rclpy", "numba", "numpy") if m in sys.modules))')
    result = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                            timeout=PROCESS_TIMEOUT)
    assert result.stdout.strip() == '[]', result.stdout + result.stderr


@pytest.mark.parametrize('delay', [0.0, 0.1, 0.3, 0.6])
def test_a_sigint_soon_after_launch_ends_the_start_up_without_a_traceback(tmp_path, delay):
    """
    A Ctrl-C right after ``interference_monitor`` starts, while it imports its package.

    The imports of rclpy and numba and the kernels' load take the better part of a second,
    and a signal then used to end in a KeyboardInterrupt traceback. The delay counts from
    the moment ``main`` begins importing rclpy (``importing_rclpy``), its handlers set: a
    signal before ``main`` runs, in the interpreter's own start-up (the ROS wheels' .pth
    file re-executes it, then it imports its site), is Python's own doing, whose window
    grows with the machine's load (a fixed delay after the re-execution landed there once).
    """
    log = tmp_path / 'node.log'
    executable = pathlib.Path(sys.executable).parent / 'interference_monitor'
    with open(log, 'wb') as output:
        node = subprocess.Popen([str(executable), '--ros-args', '--params-file',
                                 str(PAPER_FILE)], stdout=output, stderr=output)
    try:
        assert wait_until(lambda: importing_rclpy(node.pid) or node.poll() is not None,
                          PROCESS_TIMEOUT)
        time.sleep(delay)  # when the signal comes: the stimulus, not a wait for a result
        node.send_signal(signal.SIGINT)
        assert node.wait(STOP_ALLOWANCE) == 0, log.read_text()
    finally:
        node.kill()
        node.wait()
    text = log.read_text()
    assert 'Traceback' not in text and 'KeyboardInterrupt' not in text, text


class RunningNode:
    """What spin_until_shutdown asks of a node: its context, still valid."""

    class context:  # noqa: N801 (the attribute rclpy's Node has)
        @staticmethod
        def ok():
            return True


def spin_raising(monkeypatch, raise_error):
    """Run spin_until_shutdown with an rclpy.spin that calls ``raise_error``."""
    import rclpy
    monkeypatch.setattr(rclpy, 'spin', lambda node: raise_error())
    process.spin_until_shutdown(RunningNode())


@pytest.mark.parametrize('stop', [KeyboardInterrupt, process.Terminated])
def test_a_stop_that_rclpy_wraps_in_a_system_error_ends_the_spin_as_itself(monkeypatch, stop):
    """A stop raised while rclpy's C code imports a message class comes back wrapped."""
    def wrapped():
        try:
            raise stop()
        except BaseException as cause:
            raise SystemError('returned a result with an exception set') from cause

    with pytest.raises(stop):
        spin_raising(monkeypatch, wrapped)


def test_an_error_of_a_running_node_is_not_taken_for_a_stop(monkeypatch):
    def defect():
        raise SystemError('a real defect')

    with pytest.raises(SystemError, match='a real defect'):
        spin_raising(monkeypatch, defect)


#: After start-up, a stop signal to a spinning node; the raise it causes is caught and the node
#: spins on, as it would if a finaliser had dropped that raise. rclpy shuts the context down
#: from a thread of its own, which wakes a wait only for SIGINT: like the node (its heartbeat),
#: this one has a timer, whose next call sees the context down.
LOST_STOP = """
import os, signal, threading
from wire_interference.ros import process
class Relay:
    def close(self, timeout):
        pass
stops = process._StopSignals(Relay())
import rclpy
from rclpy.node import Node
rclpy.init()
node = Node('lost_stop')
node.create_timer(0.05, lambda: None)
stops.started()
threading.Timer(0.5, os.kill, (os.getpid(), signal.SIG{name})).start()
try:
    process.spin_until_shutdown(node)
except (KeyboardInterrupt, process.Terminated):
    pass
process.spin_until_shutdown(node)
print('ended, context ok:', node.context.ok())
"""


@pytest.mark.parametrize('name', ['INT', 'TERM'])
def test_a_stop_whose_raise_is_lost_still_ends_the_spin(name):
    """
    The signal handler of rclpy stays in front of the node's (``process._StopSignals``).

    A stop is raised in the main thread at its next Python instruction, and Python drops an
    exception raised in a finaliser (rclpy's ``Future.__del__``): that once left a node
    spinning after a Ctrl-C. rclpy's handler shuts the context down and wakes the executor,
    so the spin ends even when the raise is lost.
    """
    result = subprocess.run([sys.executable, '-c', LOST_STOP.format(name=name)],
                            capture_output=True, text=True, timeout=PROCESS_TIMEOUT)
    assert result.stdout.strip() == 'ended, context ok: False', result.stdout + result.stderr
