"""Two monitors in one graph: each names its statuses after itself, and they never mix."""

import time

from node_process import Client, NodeProcess
import pytest
from robots import CLEAR_POSE, PAPER_FILE
from ros_harness import LEVELS

pytestmark = pytest.mark.ros

#: The node name each start gives, and the prefix its statuses must carry.
MONITORS = {('-r', '__node:=left_monitor'): 'left_monitor: ',
            ('-r', '__ns:=/right'): 'right/wire_interference: '}


def prefix(name):
    return name.split(': ', 1)[0] + ': '


def test_two_monitors_publish_distinct_statuses_that_never_mix(tmp_path):
    # One parameter file for both: its section applies to any node name.
    params = tmp_path / 'robot.yaml'
    params.write_text(PAPER_FILE.read_text().replace('wire_interference:', '/**:', 1))
    nodes = [NodeProcess(params, folder=tmp_path / str(k), arguments=arguments)
             for k, arguments in enumerate(MONITORS)]
    client = Client()
    try:
        assert all(node.ready() for node in nodes), [node.report() for node in nodes]

        def seen():
            return {prefix(s.name) for array in client.diagnostics for s in array.status}

        while not client.wait_for(lambda: seen() == set(MONITORS.values()), 1.0):
            assert all(node.alive() for node in nodes), [node.report() for node in nodes]
            client.send('world', *CLEAR_POSE)  # only left_monitor listens on /pose
            if len(client.diagnostics) > 400:
                raise AssertionError(f'statuses seen from {seen()}')

        def left_live():
            return any(prefix(s.name) == 'left_monitor: ' and LEVELS[s.level] != 'STALE'
                       for array in client.diagnostics for s in array.status)

        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline:  # poses until left_monitor's statuses are live
            client.send('world', *CLEAR_POSE)
            if client.wait_for(left_live, 0.1):
                break
        assert left_live(), nodes[0].report()

        def arrays_by_monitor():
            arrays = {}
            for array in list(client.diagnostics):
                prefixes = {prefix(s.name) for s in array.status}
                assert len(prefixes) == 1, f'one array mixes {prefixes}'
                assert prefixes <= set(MONITORS.values()), prefixes
                arrays.setdefault(prefixes.pop(), []).append(array)
            return arrays

        def tasks():
            return [{s.name.split(': ', 1)[1] for a in arrays for s in a.status}
                    for arrays in arrays_by_monitor().values()]

        def same_tasks():
            found = tasks()  # one look at the arrays received so far
            return len(found) == 2 and found[0] == found[1]

        # A monitor's statuses other than the summary go out a window after it goes stale.
        assert client.wait_for(same_tasks, 60.0), tasks()
        assert 'summary' in tasks()[0]
        by_monitor = arrays_by_monitor()
        # The right monitor never had a pose: all its statuses are STALE.
        assert {LEVELS[s.level] for a in by_monitor['right/wire_interference: ']
                for s in a.status} == {'STALE'}
        assert any(LEVELS[s.level] != 'STALE' for a in by_monitor['left_monitor: ']
                   for s in a.status)
    finally:
        client.close()
        for node in nodes:
            node.stop()
