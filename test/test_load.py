"""
Load: a pose flood against the node running as its own process, all of it on one core.

One core is the machine on which a flood from the node's first pose once held its status
process back, still loading its kernels, and the diagnostics with it for the flood's length.
"""

import os
import time

from node_process import Client, resident_memory
import numpy as np
import pytest
from robots import CLEAR_POSE, PAPER_FILE, paper_robot

from wire_interference.live.monitor import Monitor

pytestmark = [pytest.mark.ros, pytest.mark.slow]

QUATERNION = CLEAR_POSE[1]
DIAGNOSTIC_PERIOD = 0.25
#: Growth of the node's resident memory over a flood that counts as a leak.
RSS_BOUND = 20 * 2 ** 20
#: The longest gap between two diagnostics that the flood may leave, in periods. The poses
#: and the diagnostics' timer share the executor, and the depth-1 subscription keeps one pose
#: at a time, so a flood skips no period; a loaded machine may still delay the executor by
#: a period or two.
GAP_PERIODS = 4


@pytest.fixture
def one_core():
    """Run this thread, and the threads and processes it starts, on one core meanwhile."""
    cores = os.sched_getaffinity(0)
    os.sched_setaffinity(0, {min(cores)})
    try:
        yield
    finally:
        os.sched_setaffinity(0, cores)


@pytest.fixture
def node_and_client(one_core, node_process):
    node = node_process(PAPER_FILE, [('diagnostic_period', DIAGNOSTIC_PERIOD)])
    client = Client()
    try:
        assert client.wait_for(client.connected), node.report()
        yield node, client
    finally:
        client.close()


def flood(client, rate, duration):
    """Publish poses along a small circle at ``rate`` for ``duration``; return the count sent."""
    count, start = 0, time.perf_counter()
    while time.perf_counter() - start < duration:
        if count > rate * (time.perf_counter() - start):
            time.sleep(1e-4)
            continue
        angle = 1e-3 * count
        client.send('world', (0.1 * np.cos(angle), 0.1 * np.sin(angle), 0.0), QUATERNION)
        count += 1
    return count


def now(client):
    """Return the time of the node's clock (the system clock, as the node's stamps), in s."""
    return client.node.get_clock().now().nanoseconds * 1e-9


def diagnostics_after(client, count=2, timeout=30.0):
    """Wait for ``count`` more diagnostics: the node's executor has served what came before."""
    target = len(client.diagnostics) + count
    assert client.wait_for(lambda: len(client.diagnostics) >= target, timeout)


def test_a_10_khz_flood_keeps_the_newest_pose_on_time_and_in_bounded_memory(node_and_client):
    node, client = node_and_client
    flood(client, 10_000, 1.0)  # warm-up: allocations of the first poses
    assert client.wait_for(lambda: client.summary().get('poses_accepted', '0') != '0')
    diagnostics_after(client)
    memory_before = resident_memory(node.pid)
    accepted_before = int(client.summary()['poses_accepted'])
    flood_start = len(client.diagnostics)
    began = now(client)
    sent = flood(client, 10_000, 3.0)
    ended = now(client)
    memory_after = resident_memory(node.pid)

    # Back to normal: the next pose is answered, and nothing older comes after it.
    last = (0.2, -0.1, 0.05)
    expected = Monitor(paper_robot()).pose(
        'world', 1.0, 1.0, last, QUATERNION).min_margin
    answered = time.perf_counter()
    deadline = answered + 30.0
    while time.perf_counter() < deadline:
        client.send('world', last, QUATERNION)
        if client.wait_for(lambda: client.margins and client.margins[-1] == expected, 0.2):
            break
    answered = time.perf_counter() - answered
    diagnostics_after(client)  # an older pose still queued would have been answered by now
    assert client.margins[-1] == pytest.approx(expected, abs=1e-12), 'the newest pose is used'

    stamps = [a.header.stamp.sec + 1e-9 * a.header.stamp.nanosec
              for a in client.diagnostics[flood_start:]]
    gaps = np.diff(stamps)
    accepted = int(client.summary()['poses_accepted']) - accepted_before
    print(f'flood: sent {sent} in 3 s, node accepted {accepted}; diagnostics every '
          f'{np.median(gaps):.3f} s (max gap {gaps.max():.3f} s); RSS '
          f'{memory_before / 2 ** 20:.1f} -> {memory_after / 2 ** 20:.1f} MiB; '
          f'answer after the flood in {1e3 * answered:.0f} ms')
    assert node.alive(), 'the node survived'
    longest = GAP_PERIODS * DIAGNOSTIC_PERIOD
    assert stamps[0] - began <= longest and stamps[-1] >= ended, 'diagnostics kept coming'
    assert gaps.max() <= longest, 'the flood held up no diagnostics'
    assert memory_after - memory_before < RSS_BOUND
    assert client.summary()['callback_errors'] == '0'
