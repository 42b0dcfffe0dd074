"""
The node cannot be stalled by its own output, flooded into its log, or kept from stopping.

The node runs as its own process here (``node_process``), as ``ros2 run`` starts it; where
the test needs it, its stderr is a pipe that is never read, as a supervisor that does not
drain it would leave it.
"""

import re
import signal
import statistics
import subprocess
import sys
import time

from node_process import Client
from parameter_files import write_parameter_file
import pytest
import rclpy
from rclpy.parameter import Parameter
from robots import CLEAR_POSE, PAPER_FILE, sphere_robot

from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion

#: Bytes the node may write to its log and its stderr per refused update, amortised.
LOG_BYTES_PER_REFUSAL = 1.0


def refuse(client, count):
    """Send ``count`` updates that the node refuses (min_wire_length 1 > 0.5), one by one."""
    bad = [Parameter('max_wire_length', value=0.5)]
    for _ in range(count):
        result = client.call(client.parameters.set_parameters_atomically(bad)).result
        assert not result.successful


def log_bytes(node):
    """Return the bytes in the node's ROS log files."""
    return sum(path.stat().st_size for path in node.ros_log.rglob('*') if path.is_file())


@pytest.fixture
def client():
    client = Client()
    yield client
    client.close()


def test_an_unread_stderr_and_floods_of_refusals_neither_stall_the_node_nor_fill_its_log(
        node_process, client):
    node = node_process(PAPER_FILE, stderr=subprocess.PIPE)  # never read until it exits
    assert client.answering('world', *CLEAR_POSE), node.report()
    assert client.parameters.wait_for_services(timeout_sec=10.0)
    for _ in range(5000):
        refuse(client, 1)
        client.send('elsewhere', *CLEAR_POSE)
        client.send('world', [float('nan'), 0.0, 0.0], CLEAR_POSE[1])
    assert node.alive(), node.report()

    answers = [client.answer_time('world', *CLEAR_POSE) for _ in range(5)]
    calls = [client.call_time(lambda: client.parameters.set_parameters_atomically(
        [Parameter('warning_distance', value=0.05 + 0.01 * k)]))[0] for k in range(3)]
    assert client.wait_for(lambda: client.summary().get('updates_accepted') == '3', 5.0)
    summary = client.summary()
    assert statistics.median(answers) <= 0.010, answers
    assert statistics.median(calls) <= 0.100, calls
    assert node.stop() <= 2.0
    stderr = node.process.stderr.read()
    assert int(summary['updates_rejected']) == 5000
    assert int(summary['poses_rejected']) >= 1000, 'the bad poses reached the node'
    assert b'parameter update refused: min_wire_length' in stderr
    assert b'pose refused: frame' in stderr and b'pose refused: position' in stderr
    written = log_bytes(node) + len(stderr)
    assert written <= LOG_BYTES_PER_REFUSAL * 5000, stderr.decode(errors='replace')[-2000:]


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
    assert node.stop() <= 2.0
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
def test_a_signal_stops_the_node_within_2_s_during_a_long_section_recomputation(
        node_process, client, tmp_path, signal_number):
    """64 wires and a 1024-facet end-effector: each section takes about half a second."""
    params = write_parameter_file(tmp_path / 'big.yaml', sphere_robot(64, 32, 32),
                                  section_period=0.001, marker_period=0.05)
    node = node_process(params)
    assert client.wait_for(client.connected, 60.0), node.report()
    start = time.monotonic()
    while time.monotonic() - start < 2.0:  # a new orientation for every section
        angle = 20.0 * (time.monotonic() - start)
        client.send('world', [0.0, 0.0, 0.0], matrix_to_quaternion(
            euler_zxz_to_matrix(angle, 0.0, 0.0)))
        time.sleep(0.05)
    assert client.margins, node.report()
    assert node.stop(signal_number=signal_number) <= 2.0, node.report()
    assert node.process.returncode == 0, node.report()
    assert 'callback failed' not in node.tail(200)


@pytest.mark.parametrize('signal_number', [signal.SIGTERM, signal.SIGINT])
def test_a_signal_during_the_kernels_compilation_ends_the_start_up_at_once(
        node_process, tmp_path, signal_number):
    """An empty kernel cache: start-up compiles for about ten seconds; the signal ends it."""
    node = node_process(PAPER_FILE, environment={'NUMBA_CACHE_DIR': str(tmp_path / 'empty')})
    time.sleep(3.0)
    assert node.alive(), node.report()
    assert node.stop(signal_number=signal_number) <= 1.0, node.report()
    assert node.process.returncode == 0, node.report()
    assert 'Traceback' not in node.tail(200) and 'Exception ignored' not in node.tail(200)


def test_sigusr1_dumps_every_thread_and_the_node_goes_on(node_process, client):
    node = node_process(PAPER_FILE)
    assert client.answering('world', *CLEAR_POSE), node.report()
    node.dump_stacks()
    log = node.tail(200)
    assert 'Thread 0x' in log and 'File "' in log and 'wire_interference' in log, log
    assert client.answer_time('world', *CLEAR_POSE) < 1.0
    assert node.stop() <= 2.0


RELAYED = """
import os, sys, time
from wire_interference.ros.console import ConsoleRelay
relay = ConsoleRelay()
start = time.monotonic()
for _ in range(4000):
    os.write(2, b'x' * 499 + b'\\n')  # 2 MB into a pipe that nobody reads yet
print(f'{time.monotonic() - start:.3f} {relay.dropped}', flush=True)
time.sleep(1.0)  # meanwhile the reader starts
os.write(2, b'the end\\n')
relay.close(timeout=5.0)
"""


def test_the_console_relay_drops_what_a_stalled_stream_cannot_take_and_says_so():
    child = subprocess.Popen([sys.executable, '-c', RELAYED], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE)
    seconds, _ = (float(v) for v in child.stdout.readline().split())
    stderr = child.stderr.read()
    assert child.wait(timeout=10) == 0
    assert seconds < 1.0, 'writing never waited for the reader'
    assert len(stderr) < 4000 * 500, 'what the stream could not take was dropped'
    assert re.search(rb'\[console relay: \d+ bytes of output dropped', stderr)
    assert stderr.endswith(b'the end\n')
