"""
The node cannot be stalled by its own output, flooded into its log, or kept from stopping.

The node runs as its own process here (``node_process``), as ``ros2 run`` starts it; where
the test needs it, its stderr is a pipe that is never read, as a supervisor that does not
drain it would leave it.
"""

import re
import select
import signal
import statistics
import subprocess
import sys
import time

from node_process import Client, STOP_ALLOWANCE, wait_until
from parameter_files import write_parameter_file
import pytest
import rclpy
from rclpy.parameter import Parameter
from robots import CLEAR_POSE, PAPER_FILE, sphere_robot

from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion
from wire_interference.live.log_throttle import LOG_PERIOD, MAX_MESSAGE_LENGTH

pytestmark = pytest.mark.ros

#: What a log line adds to its message (at most MAX_MESSAGE_LENGTH characters): rcutils'
#: severity, stamp and node name, the throttle's count of the lines it left out.
LINE_OVERHEAD = 200
#: Lines the node logs besides the throttled causes: start-up and shutdown.
OTHER_LINES = 10
#: A node that is not stalled answers as it did at rest, within this factor of the median
#: answer measured before the flood in the same test, plus this allowance for a loaded
#: machine's scheduling; a stalled one (a blocking write) does not answer at all.
STALL_FACTOR, STALL_ALLOWANCE = 5.0, 0.05


def refuse(client, count):
    """Send ``count`` updates that the node refuses (min_wire_length 1 > 0.5), one by one."""
    bad = [Parameter('max_wire_length', value=0.5)]
    for _ in range(count):
        result = client.call(client.parameters.set_parameters_atomically(bad)).result
        assert not result.successful


@pytest.fixture
def client():
    client = Client()
    yield client
    client.close()


def answer_and_call_times(client, first_update):
    """Return the seconds of 9 pose answers and of 5 accepted parameter calls."""
    answers = [client.answer_time('world', *CLEAR_POSE) for _ in range(9)]
    calls = [client.call_time(lambda: client.parameters.set_parameters_atomically(
        [Parameter('warning_distance', value=0.05 + 0.01 * (first_update + k))]))[0]
        for k in range(5)]
    return answers, calls


def assert_throttled(text, causes, seconds):
    """
    Check a log in the throttle's own terms: per cause at most one line per LOG_PERIOD.

    Each cause of ``causes`` was logged, at most once at its first event and once per
    period after it over the ``seconds`` the node ran; every line is at most a message's
    length plus its prefix; and only a few other lines (start-up, shutdown) were written.
    """
    lines = text.splitlines()
    windows = 1 + seconds / LOG_PERIOD
    for cause in causes:
        count = sum(cause in line for line in lines)
        assert 1 <= count <= windows, (cause, count, windows)
    assert max(map(len, lines)) <= MAX_MESSAGE_LENGTH + LINE_OVERHEAD
    others = [line for line in lines if not any(cause in line for cause in causes)]
    assert len(others) <= OTHER_LINES, others


@pytest.mark.slow
def test_an_unread_stderr_and_floods_of_refusals_neither_stall_the_node_nor_fill_its_log(
        node_process, client):
    started = time.monotonic()
    node = node_process(PAPER_FILE, stderr=subprocess.PIPE)  # never read until it exits
    assert client.answering('world', *CLEAR_POSE), node.report()
    assert client.parameters.wait_for_services(timeout_sec=10.0)
    floor_answers, floor_calls = answer_and_call_times(client, 0)
    for _ in range(5000):
        refuse(client, 1)
        client.send('elsewhere', *CLEAR_POSE)
        client.send('world', [float('nan'), 0.0, 0.0], CLEAR_POSE[1])
    assert node.alive(), node.report()

    answers, calls = answer_and_call_times(client, 5)
    assert client.wait_for(lambda: client.summary().get('updates_accepted') == '10', 10.0)
    summary = client.summary()
    for times, floor in ((answers, floor_answers), (calls, floor_calls)):
        assert statistics.median(times) <= (STALL_FACTOR * statistics.median(floor)
                                            + STALL_ALLOWANCE), (times, floor)
    assert node.stop() <= STOP_ALLOWANCE
    seconds = time.monotonic() - started
    stderr = node.process.stderr.read()
    assert int(summary['updates_rejected']) == 5000
    assert int(summary['poses_rejected']) >= 1000, 'the bad poses reached the node'
    causes = ('parameter update refused: min_wire_length', 'pose refused: frame',
              'pose refused: position', 'parameters accepted')
    assert_throttled(stderr.decode(errors='replace'), causes, seconds)
    logs = [path for path in node.ros_log.rglob('*') if path.is_file()]
    assert logs, 'the node wrote its ROS log file'
    for path in logs:
        assert_throttled(path.read_text(errors='replace'), causes, seconds)


def test_sigterm_while_an_update_is_logged_into_a_full_pipe_ends_the_node(node_process,
                                                                          client):
    """The sequence that hung the soak: the pipe filled, then accepted updates, SIGTERM."""
    node = node_process(PAPER_FILE, stderr=subprocess.PIPE)
    assert client.wait_for(client.connected), node.report()
    assert client.parameters.wait_for_services(timeout_sec=10.0)
    refuse(client, 440)
    for k in range(40):
        client.call(client.parameters.set_parameters_atomically(
            [Parameter('warning_distance', value=0.05 + 0.001 * k)]))
    client.parameters.set_parameters_atomically([Parameter('warning_distance', value=0.2)])
    assert node.stop() <= STOP_ALLOWANCE
    stderr = node.process.stderr.read()  # its end says why, should the exit code be wrong
    assert node.process.returncode == 0, stderr[-4000:].decode(errors='replace')
    assert b'callback failed' not in stderr


@pytest.mark.parametrize('callback', ['parameters', 'pose'])
def test_a_shutdown_that_arrives_during_a_callback_is_not_a_callback_error(ros, monkeypatch,
                                                                           callback):
    """The context is shut down (as by SIGTERM) while the callback waits in a log call."""
    logged = []

    class ShutdownWhileLogging:
        def info(self, message):
            rclpy.shutdown(context=ros.context)  # the signal arrives during the write
            logged.append(message)

        warning = error = info

    monkeypatch.setattr(ros.monitor, 'get_logger', lambda: ShutdownWhileLogging())
    if callback == 'parameters':
        # Logged in the post-set callback, which then publishes markers and diagnostics.
        ros.monitor.set_parameters([Parameter('warning_distance', value=0.1)])
        assert len(logged) == 1
    else:
        evaluate = ros.monitor.monitor.pose

        def shut_down_meanwhile(*args):
            update = evaluate(*args)
            rclpy.shutdown(context=ros.context)
            return update

        monkeypatch.setattr(ros.monitor.monitor, 'pose', shut_down_meanwhile)
        ros.send(*CLEAR_POSE)
        assert ros.spin_until(lambda: not ros.context.ok())
    assert not ros.context.ok()
    assert ros.monitor.monitor.counters.errors == 0, ros.monitor.monitor.counters.last_error
    assert not logged[1:], 'nothing was logged as an error'


@pytest.mark.parametrize('signal_number', [signal.SIGTERM, signal.SIGINT])
def test_a_signal_stops_the_node_at_once_during_a_long_section_recomputation(
        node_process, client, tmp_path, signal_number):
    """64 wires and a 1024-facet end-effector: each section takes about half a second."""
    params = write_parameter_file(tmp_path / 'big.yaml', sphere_robot(64, 32, 32),
                                  section_period=0.001, marker_period=0.05)
    node = node_process(params)
    assert client.answering('world', [0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]), node.report()
    start = time.monotonic()
    while time.monotonic() - start < 2.0:  # a new orientation for every section
        angle = 20.0 * (time.monotonic() - start)
        client.send('world', [0.0, 0.0, 0.0], matrix_to_quaternion(
            euler_zxz_to_matrix(angle, 0.0, 0.0)))
        time.sleep(0.05)
    assert node.stop(signal_number=signal_number) <= STOP_ALLOWANCE, node.report()
    assert node.process.returncode == 0, node.report()
    assert 'callback failed' not in node.tail(200)


@pytest.mark.parametrize('signal_number', [signal.SIGTERM, signal.SIGINT])
def test_a_signal_during_the_kernels_compilation_ends_the_start_up_at_once(
        node_process, tmp_path, signal_number):
    """An empty kernel cache: start-up compiles for ten seconds or more; the signal ends it."""
    node = node_process(PAPER_FILE, ready=False,
                        environment={'NUMBA_CACHE_DIR': str(tmp_path / 'empty')})
    assert wait_until(lambda: 'compiling the kernels' in node.tail(), 120.0), node.report()
    assert node.alive(), node.report()
    assert node.stop(signal_number=signal_number) <= STOP_ALLOWANCE, node.report()
    assert node.process.returncode == 0, node.report()
    log = node.tail(200)
    assert 'monitoring' not in log, 'the signal ended the start-up before it was done'
    assert 'Traceback' not in log and 'Exception ignored' not in log


def test_sigusr1_dumps_every_thread_and_the_node_goes_on(node_process, client):
    node = node_process(PAPER_FILE)
    assert client.answering('world', *CLEAR_POSE), node.report()
    assert node.dump_stacks(), node.report()
    log = node.tail(200)
    assert 'Thread 0x' in log and 'File "' in log and 'wire_interference' in log, log
    client.answer_time('world', *CLEAR_POSE)  # fails without an answer
    assert node.stop() <= STOP_ALLOWANCE


RELAYED = """
import os, sys
from wire_interference.ros.console import ConsoleRelay
relay = ConsoleRelay()
for _ in range(4000):
    os.write(2, b'x' * 499 + b'\\n')  # 2 MB into a pipe that nobody reads yet
print(relay.dropped, flush=True)
sys.stdin.readline()  # the reader starts
os.write(2, b'the end\\n')
relay.close(timeout=60.0)
"""


def test_the_console_relay_drops_what_a_stalled_stream_cannot_take_and_says_so():
    child = subprocess.Popen([sys.executable, '-c', RELAYED], stdin=subprocess.PIPE,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    # Nothing reads its stderr until it has written all of it: a write that waited for the
    # reader would never get to the line on stdout.
    written, _, _ = select.select([child.stdout], [], [], 120.0)
    assert written, 'writing waited for the reader'
    child.stdout.readline()
    child.stdin.write(b'\n')
    child.stdin.close()
    stderr = child.stderr.read()
    assert child.wait(timeout=60) == 0
    assert len(stderr) < 4000 * 500, 'what the stream could not take was dropped'
    assert re.search(rb'\[console relay: \d+ bytes of output dropped', stderr)
    assert stderr.endswith(b'the end\n')
