"""
The ``~/safe`` heartbeat as a consumer sees it, with the QoS the README gives consumers.

The node runs as its own process (``node_process``), so that it can be killed and frozen:
the consumer must hear ``false`` within one period of an unsafe pose, a stale stream or a
latched crossing, and get its deadline-missed event within three periods of the node dying
(SIGKILL) or hanging (SIGSTOP). On top of those periods, each bound allows the delivery slack
of the machine measured in the same test (``heartbeat_consumer.delivery_slack``: a round trip
of a pose and the lateness of the heartbeats just before). A node that is killed or frozen
runs in a domain of its own (conftest.SPARE_DOMAINS), watched from a process of its own
(heartbeat_consumer).
"""

import json
import os
import pathlib
import signal
import subprocess
import sys
import time

from conftest import PROCESS_TIMEOUT, SPARE_DOMAINS
from heartbeat_consumer import Consumer, delivery_slack, lateness, PERIOD, safe_now
from node_process import Client, NodeProcess
from parameter_files import write_parameter_file
import pytest
from robots import paper_robot
from std_srvs.srv import Trigger

from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion
from wire_interference.ros.node import safe_qos

pytestmark = pytest.mark.ros

FIG1 = matrix_to_quaternion(euler_zxz_to_matrix(70.0, 30.0, 0.0))
#: On the interference line of wires 1-3 at Fig. 1's orientation: the wires meet.
ON_LINE = ((0.8609781226714412, -0.9642649105136578, 0.0), FIG1)
#: Two clear poses on either side of that line, close enough to be bridged: a crossing.
BEFORE, AFTER = ((1.02, -0.53, 0.0), FIG1), ((1.16, -0.64, 0.0), FIG1)
HERE = pathlib.Path(__file__).resolve().parent


def heartbeat_params(tmp_path):
    """Write the paper's robot without its plate, with the heartbeat's period and no skew."""
    return write_parameter_file(tmp_path / 'robot.yaml', paper_robot(bodies=False),
                                safe_period=PERIOD, max_stamp_skew=0.0)


@pytest.fixture
def monitor(tmp_path):
    """Yield (node process, pose client, consumer) on the paper's robot without its plate."""
    node = NodeProcess(heartbeat_params(tmp_path), folder=tmp_path / 'node')
    client, consumer = Client(), Consumer()
    try:
        assert node.ready(), node.report()
        assert consumer.first(False, 0.0, timeout=60.0) is not None, node.report()
        yield node, client, consumer
    finally:
        consumer.close()
        client.close()
        if node.alive():
            node.stop()


def test_false_within_one_period_of_a_pose_where_two_wires_meet(monitor):
    node, client, consumer = monitor
    assert safe_now(client, consumer) is not None, node.report()
    slack = delivery_slack(client, consumer)
    assert safe_now(client, consumer) is not None, node.report()
    sent = time.monotonic()
    client.send('world', *ON_LINE)
    heard = consumer.first(False, sent)
    # The heartbeats' own lateness meanwhile is the machine's, as in delivery_slack.
    slack += lateness(consumer, sent, heard or sent)
    assert heard is not None and heard - sent <= PERIOD + slack, (heard - sent, slack)


def test_false_within_one_period_of_a_stale_stream(monitor):
    node, client, consumer = monitor
    assert safe_now(client, consumer) is not None, node.report()
    slack = delivery_slack(client, consumer)
    stopped = safe_now(client, consumer)  # the last pose: stale after pose_timeout (0.5 s)
    assert stopped is not None, node.report()
    # A false heard after that pose was sent but before it was taken is not the one sought.
    heard = consumer.first(False, consumer.first(True, stopped))
    late = None if heard is None else heard - stopped
    # The heartbeats' own lateness meanwhile is the machine's, as in delivery_slack.
    slack += lateness(consumer, stopped, heard or stopped)
    assert late is not None and late <= 0.5 + PERIOD + slack, (late, slack)
    # The node took the pose after it was sent: stale only after pose_timeout from then.
    assert late > 0.5, 'false before the stream went stale'


def test_false_while_a_crossing_is_latched_until_reset(monitor):
    node, client, consumer = monitor
    assert safe_now(client, consumer, BEFORE) is not None, node.report()
    slack = delivery_slack(client, consumer, BEFORE)
    assert safe_now(client, consumer, BEFORE) is not None, node.report()
    sent = time.monotonic()
    client.send('world', *AFTER)
    heard = consumer.first(False, sent)
    # The heartbeats' own lateness meanwhile is the machine's, as in delivery_slack.
    slack += lateness(consumer, sent, heard or sent)
    assert heard is not None and heard - sent <= PERIOD + slack, (heard - sent, slack)
    # Clear poses do not make it safe again: the crossing is latched.
    for _ in range(20):
        client.send('world', *AFTER)
        time.sleep(0.01)
    assert consumer.first(True, time.monotonic(), timeout=0.3) is None
    assert consumer.reset.wait_for_service(timeout_sec=10.0)
    consumer.reset.call_async(Trigger.Request())
    assert safe_now(client, consumer, AFTER) is not None


@pytest.mark.parametrize('freeze', [signal.SIGKILL, signal.SIGSTOP])
def test_the_deadline_fires_within_three_periods_of_a_dead_or_frozen_node(tmp_path, freeze):
    # The node and its consumer in a domain and a process of their own (heartbeat_consumer).
    domain = SPARE_DOMAINS[f'heartbeat {freeze.name}']
    node = NodeProcess(heartbeat_params(tmp_path), folder=tmp_path / 'node',
                       environment={'ROS_DOMAIN_ID': str(domain)})
    try:
        assert node.ready(), node.report()
        watcher = subprocess.run(
            [sys.executable, str(HERE / 'heartbeat_consumer.py'), str(domain), str(node.pid),
             str(int(freeze))], capture_output=True, text=True, timeout=PROCESS_TIMEOUT)
        assert watcher.returncode == 0, watcher.stderr[-3000:]
        seen = json.loads(watcher.stdout.splitlines()[-1])
        assert seen['safe'], node.report()
        assert seen['quiet'], 'deadline events while the node was running'
        # The last heartbeat came at most a period and the slack before the signal; the
        # deadline event is delivered with the slack after two more periods.
        fired = seen['fired_after']
        assert fired is not None and fired <= 3 * PERIOD + 2 * seen['slack'], seen
    finally:
        if freeze == signal.SIGSTOP:
            os.kill(node.pid, signal.SIGCONT)
        if node.alive():
            node.stop()


def test_the_readme_consumer_asks_for_the_qos_the_node_offers():
    readme = (HERE.parent / 'README.md').read_text()
    block = readme.split('### The heartbeat `~/safe`', 1)[1].split('\n\n    import rclpy', 1)[1]
    code = '\n'.join(line[4:] for line in block.split('\n\n')[1].split('\n')
                     if line.lstrip().startswith(('lease', 'qos', 'liveliness=')))
    names = {}
    exec('from rclpy.duration import Duration\nfrom rclpy.qos import LivelinessPolicy, '
         'QoSProfile, ReliabilityPolicy\n' + code, names)
    assert names['qos'] == safe_qos(PERIOD)
