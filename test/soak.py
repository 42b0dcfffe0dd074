"""
``make soak``: the node under random poses and parameter updates for a bounded time.

The node runs as its own process, its output in a log file; this one publishes poses at
about 200 Hz (a few of them broken) and, between them, sends a random parameter update every
0.1 s (``updates.py``: valid and invalid). At the end the node must be alive, its memory
within ``RSS_SLACK`` plus a few KiB per update and a few hundred bytes per pose of what it
used after the warm-up, no callback may have failed, and its diagnostics must count every
refused update. A failure shows the node's last log lines and,
when it stopped answering, the stack of each of its threads. ``make soak`` runs several
seeds in turn; ``test_soak.py`` runs the short form in ``make test``.
"""

import argparse
import json
import math
import random
import shutil
import sys
import time

from node_process import Client, NodeProcess, resident_memory
from rclpy.parameter import Parameter
from robots import PAPER_FILE
from updates import random_update

from wire_interference.analysis.parameter_file import load_parameter_file
from wire_interference.analysis.parameters import GEOMETRY_PARAMETERS
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion
from wire_interference.live.settings import MONITOR_PARAMETERS

#: Growth of the node's resident memory after the warm-up that counts as a leak: the
#: allocator's slack, plus this much per parameter update and per pose since the warm-up
#: (a monitor rebuilt per update and never freed is tens of KiB; the node keeps nothing
#: per pose).
RSS_SLACK, RSS_PER_UPDATE, RSS_PER_POSE = 8 * 2 ** 20, 8 * 2 ** 10, 256


def initial_values():
    """Return the node's parameter values at start: the paper's file over the defaults."""
    values = {spec.name: spec.default for spec in GEOMETRY_PARAMETERS + MONITOR_PARAMETERS}
    values.update(load_parameter_file(PAPER_FILE, 'wire_interference'))
    return values


def random_pose(rng, frame):
    """Return (frame, position, quaternion): mostly valid, one in 30 broken."""
    position = [rng.uniform(-0.5, 0.5) for _ in range(3)]
    quaternion = matrix_to_quaternion(euler_zxz_to_matrix(
        *(rng.uniform(-20.0, 20.0) for _ in range(3))))
    fault = rng.randrange(30)
    if fault == 0:
        position[rng.randrange(3)] = math.nan
    elif fault == 1:
        quaternion = [0.0, 0.0, 0.0, 0.0]
    elif fault == 2:
        frame = 'elsewhere'
    return frame, position, quaternion


def soak(seconds, seed=1):
    """Run the soak for ``seconds``; return its report (raises AssertionError on a failure)."""
    node = NodeProcess(PAPER_FILE, [('diagnostic_period', 0.2)])
    try:
        client = Client()
        try:
            report = _soak(node, client, seconds, seed)
        finally:
            client.close()
    except AssertionError as failure:
        # A node that stopped answering shows where it is stuck before it is stopped.
        raise AssertionError(f'seed {seed}: {failure}{node.report(stacks=node.alive())}') \
            from None
    finally:
        node.stop()
    shutil.rmtree(node.folder)
    return report


def _soak(node, client, seconds, seed):
    # The updates have a generator of their own: their sequence does not depend on how many
    # poses the timing let through between two of them.
    pose_rng, update_rng = random.Random(seed), random.Random(seed + 1)
    assert node.ready(), 'the node did not come up'
    assert client.wait_for(client.connected), 'the node did not connect'
    assert client.parameters.wait_for_services(timeout_sec=10.0)
    values, report = initial_values(), {'seed': seed, 'poses': 0, 'updates': 0, 'refused': 0}
    start = time.monotonic()
    warm, next_update, memory_after_warm_up = start + 0.2 * seconds, start, None
    while time.monotonic() - start < seconds:
        frame, position, quaternion = random_pose(pose_rng, values['frame_id'])
        client.send(frame, position, quaternion)
        report['poses'] += 1
        if time.monotonic() >= next_update:
            _update(client, update_rng, values, report)
            next_update = time.monotonic() + 0.1
        if memory_after_warm_up is None and time.monotonic() >= warm:
            memory_after_warm_up = resident_memory(node.pid)
            events_at_warm_up = report['poses'], report['updates']
        time.sleep(0.005)
    assert node.alive(), 'the node died'
    report['rss_growth_mib'] = (resident_memory(node.pid) - memory_after_warm_up) / 2 ** 20
    report['rss_bound_mib'] = (RSS_SLACK + RSS_PER_POSE * (report['poses'] - events_at_warm_up[0])
                               + RSS_PER_UPDATE * (report['updates'] - events_at_warm_up[1])
                               ) / 2 ** 20
    # An accepted update publishes the diagnostics at once: they then count the refusals.
    _set(client, [Parameter('diagnostic_period', value=0.2)], values, report)
    assert client.wait_for(lambda: client.summary().get('updates_rejected') == str(
        report['refused']), 5.0), f"{client.summary()} != {report['refused']} refusals"
    summary = client.summary()
    assert summary['callback_errors'] == '0', summary['last_error']
    report.update(seconds=seconds, poses_accepted=int(summary['poses_accepted']),
                  poses_rejected=int(summary['poses_rejected']))
    assert report['rss_growth_mib'] < report['rss_bound_mib'], report
    return report


def _update(client, rng, values, report):
    update = random_update(rng, values)
    _set(client, [Parameter(name, value=value) for name, value in update], values, report)


def _set(client, parameters, values, report):
    future = client.parameters.set_parameters_atomically(parameters)
    if not client.wait_for(future.done, 10.0):
        age = time.monotonic() - client.last_diagnostics
        raise AssertionError(f'no answer in 10 s to {[p.name for p in parameters]}; last '
                             f'diagnostics from the node {age:.1f} s ago')
    result = future.result().result
    report['updates'] += 1
    if result.successful:
        values.update((p.name, p.value if not isinstance(p.value, (list, tuple)) else
                       list(p.value)) for p in parameters)
    else:
        report['refused'] += 1
        assert result.reason, f'refused without a reason: {parameters}'


def main():
    """Run the soak from the command line, one run per seed, and print the reports."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--minutes', type=float, default=3.0, help='length of each run')
    parser.add_argument('--seeds', type=int, default=3, help='runs, with seeds 1, 2, ...')
    parser.add_argument('--first-seed', type=int, default=1)
    arguments = parser.parse_args()
    for seed in range(arguments.first_seed, arguments.first_seed + arguments.seeds):
        print(json.dumps(soak(60.0 * arguments.minutes, seed)), flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
