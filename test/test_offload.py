"""
The node's drawing process (``ros.offload``): answers, errors, death, and no orphans.

Unit tests drive an ``Offload`` of a small object here; the process tests start the node
(``node_process``) and look at its children in /proc after it ends however it ends.
"""

import os
import pathlib
import signal
import threading
import time

from conftest import PROCESS_TIMEOUT, ROS_DOMAIN_ID, SPARE_DOMAINS
from node_process import Client, STOP_ALLOWANCE, wait_until
import pytest
from robots import CLEAR_POSE, PAPER_FILE

from wire_interference.ros.offload import autogroup_nice, OFFLOAD_AUTOGROUP_NICE
from wire_interference.ros.offload import Offload, OffloadError

pytestmark = pytest.mark.ros


class Probe:
    """What the tests' child runs."""

    def where(self):
        """Return the child's pid, scheduling policy and session."""
        return os.getpid(), os.sched_getscheduler(0), os.getsid(0)

    def fail(self):
        """Raise in the child."""
        raise ValueError('no such thing')

    def sleep(self, seconds):
        """Take a while."""
        time.sleep(seconds)
        return seconds

    def wait_for(self, path):
        """Return once ``path`` exists."""
        while not os.path.exists(path):
            time.sleep(0.01)


@pytest.fixture
def offload():
    offload = Offload(Probe, 'probe')
    yield offload
    offload.close()


def children(pid):
    """Return the pids of the processes whose parent is ``pid``."""
    found = []
    for stat in pathlib.Path('/proc').glob('[0-9]*/stat'):
        try:
            fields = stat.read_text().rsplit(')', 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            found.append(int(stat.parent.name))
    return found


def alive(pid):
    """Return whether process ``pid`` exists and is not a zombie."""
    try:
        return pathlib.Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()[0] != 'Z'
    except OSError:
        return False


def test_the_child_answers_at_a_lower_priority_in_a_session_of_its_own(offload):
    pid, policy, session = offload.call('where')
    assert pid != os.getpid() and pid == offload.pid()
    assert policy == os.SCHED_IDLE
    assert session == pid != os.getsid(0)


#: The test process's autogroup nice value, None where there are no autogroups.
PEER = autogroup_nice(os.getpid())
needs_autogroups = pytest.mark.skipif(PEER in (None, OFFLOAD_AUTOGROUP_NICE),
                                      reason='no autogroups, or ours is already as low')


@needs_autogroups
@pytest.mark.parametrize('niceness', [None, 5], ids=['idle', 'nice 5'])
def test_an_idle_childs_autogroup_is_lowered_below_the_nodes_and_a_nice_ones_is_a_peer(
        niceness):
    offload = Offload(Probe, 'probe', niceness)
    try:
        pid = offload.call('where')[0]
        offload.call('sleep', 0.3)  # a tick or more: a change the kernel put off is retried
        assert autogroup_nice(pid) == (OFFLOAD_AUTOGROUP_NICE if niceness is None else PEER)
    finally:
        offload.close()


@needs_autogroups
def test_a_call_that_outwaits_its_patience_raises_the_childs_autogroup_until_answered(
        tmp_path):
    patience, go = 0.5, tmp_path / 'go'
    offload = Offload(Probe, 'probe', patience=patience)
    try:
        pid = offload.call('where')[0]
        start = time.monotonic()
        thread = threading.Thread(target=offload.call, args=('wait_for', str(go)))
        thread.start()
        assert wait_until(lambda: autogroup_nice(pid) == PEER, PROCESS_TIMEOUT)
        assert time.monotonic() - start >= patience
        go.touch()
        thread.join(PROCESS_TIMEOUT)
        assert not thread.is_alive()
        offload.call('sleep', 0.3)
        assert autogroup_nice(pid) == OFFLOAD_AUTOGROUP_NICE
    finally:
        offload.close()


def test_an_exception_in_the_child_is_raised_with_its_message_and_the_child_goes_on(offload):
    pid = offload.call('where')[0]
    with pytest.raises(OffloadError, match='ValueError: no such thing'):
        offload.call('fail')
    assert offload.call('where')[0] == pid


def test_a_child_that_dies_fails_its_call_and_is_started_again_at_the_next(offload):
    pid = offload.call('where')[0]
    os.kill(pid, signal.SIGKILL)
    with pytest.raises(OffloadError, match='the process ended'):
        offload.call('sleep', 0.0)
    assert not alive(pid)
    assert offload.call('where')[0] not in (pid, None)


def test_close_ends_a_call_that_waits_and_refuses_the_next(offload):
    pid = offload.call('where')[0]
    errors = []

    def waiting():
        try:
            offload.call('sleep', 30.0)
        except OffloadError as error:
            errors.append(error)
    thread = threading.Thread(target=waiting)
    thread.start()
    assert wait_until(offload._lock.locked, 10.0), 'the call is under way'
    start = time.monotonic()
    offload.close()
    thread.join(30.0)
    # Well before the 30 s the call would take: close kills the child at once.
    assert time.monotonic() - start < 10.0 and errors and not alive(pid)
    with pytest.raises(OffloadError, match='closed'):
        offload.call('where')


@pytest.mark.parametrize('how', ['SIGTERM', 'SIGINT to the group', 'SIGKILL',
                                 'SIGINT to the group at start-up'])
def test_the_drawing_process_ends_with_the_node_however_it_ends(node_process, how):
    # A node to be killed gets a domain of its own (conftest.SPARE_DOMAINS).
    domain = SPARE_DOMAINS['drawing SIGKILL'] if how == 'SIGKILL' else ROS_DOMAIN_ID
    node = node_process(PAPER_FILE, ready=False, start_new_session=True,
                        environment={'ROS_DOMAIN_ID': str(domain)})
    # The node spawns the drawing process before it subscribes; at start-up, the signal
    # comes while the child still imports (a Ctrl-C right after launch).
    assert wait_until(lambda: children(node.pid), PROCESS_TIMEOUT), node.report()
    drawing = children(node.pid)
    if not how.endswith('start-up'):
        client = Client(domain)
        try:
            assert client.answering('world', *CLEAR_POSE), node.report()
        finally:
            client.close()  # before the signal: no participant of ours sees the node end
    if how == 'SIGKILL':
        os.kill(node.pid, signal.SIGKILL)
        node.process.wait(PROCESS_TIMEOUT)
    elif how == 'SIGTERM':
        assert node.stop() <= STOP_ALLOWANCE, node.report()
        assert node.process.returncode == 0, node.report()
    else:  # a terminal's Ctrl-C reaches the node and its children
        os.killpg(node.pid, signal.SIGINT)
        node.process.wait(STOP_ALLOWANCE)
        assert node.process.returncode == 0, node.report()
    assert wait_until(lambda: not any(map(alive, drawing)), 10.0), (drawing, node.report())
    assert 'Traceback' not in node.tail(200), node.report()
