"""
``make bench``, the node end to end with the real rclpy on loopback.

Beside the bare floor node, driven by the same client in the same run: rates, latency,
drops, CPU; while sections are redrawn, paths checked, and beside an idle-priority load;
a flipping stream beside a steady one.
"""

import contextlib
import dataclasses
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import threading
import time

from analyses import planned_path
from bench_robots import box_frame_robot, path_robot, ring_robot, sphere_robot, twelve_facet_box
from idle_load import IdleLoad
import numpy as np
from parameter_files import write_parameter_file
from per_pose import FLIPPING, flipping_poses
from robots import cogiro_with_floor_wires
from timing import HERE

from visualization_msgs.msg import MarkerArray
from wire_interference.analysis.parameter_file import load_robot
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion
from wire_interference.live.monitor import Monitor
from wire_interference.live.settings import MonitorSettings
from wire_interference.ros.offload import Offload, OffloadError


#: Start and orientation of the node runs' path (node_client.py).
RUN_START, RUN_ROTATION = np.array([-0.2, 0.1, 0.05]), euler_zxz_to_matrix(10.0, 5.0, 3.0)


def node_robot(robot):
    """
    Return a robot of the node runs: ``robot`` with its wires' length limits fitted to the path.

    Its longest wire is allowed 5 cm more than it needs along the runs' path, so that the
    smallest margin, which ``~/min_margin`` publishes, is that length margin: it changes at
    every pose and so tells which pose an answer belongs to (node_client.py).
    """
    lengths = np.linalg.norm(robot.attachment_points(RUN_START, RUN_ROTATION) - robot.anchors,
                             axis=1)
    return dataclasses.replace(robot, min_lengths=np.full(robot.wire_count, 0.1),
                               max_lengths=np.full(robot.wire_count, lengths.max() + 0.05))


def tension_parameters(robot):
    """Return the parameters of a robot's tension analysis (its Statics), for its file."""
    statics = robot.statics
    return {'platform_mass': float(statics.mass),
            'centre_of_mass': statics.centre_of_mass.tolist(),
            'min_tension': statics.min_tensions.tolist(),
            'max_tension': statics.max_tensions.tolist()}


def run_path(count):
    """Return the node runs' poses: C moves by 1 um per pose from RUN_START at RUN_ROTATION."""
    positions = RUN_START + np.outer(np.arange(count) * 1e-6, [1.0, 0.7, 0.4])
    return positions, [matrix_to_quaternion(RUN_ROTATION)] * count


def turning_path(count, rate):
    """Return poses whose platform turns at 0.5 rad/s about Z: the section is always outdated."""
    positions, _ = run_path(count)
    return positions, [matrix_to_quaternion(euler_zxz_to_matrix(
        math.degrees(0.5 * k / rate), 5.0, 3.0)) for k in range(count)]


def monitor_answers(robot, positions, quaternions):
    """Return {~/min_margin value: pose index} of the monitor (None: a value not unique)."""
    monitor = Monitor(robot, MonitorSettings(max_stamp_skew=0.0))
    answers = {}
    for k, (position, quaternion) in enumerate(zip(positions, quaternions)):
        margin = monitor.pose('world', 1.0, 1.0, position, quaternion).min_margin
        # The first pose is also the warm-up's: its answers cannot be timed.
        answers[margin] = None if margin in answers or k == 0 else k
    return answers


def floor_answers(positions):
    """Return {~/min_margin value: pose index} of the floor node, which publishes C's x."""
    return {float(x): (k if k else None) for k, x in enumerate(positions[:, 0])}


class NodeUnderTest:
    """The monitor or the floor as its own process on a robot, with a client beside it."""

    def __init__(self, kind, robot, folder, domain_id, **parameters):
        self.kind, self.robot = kind, robot
        folder = pathlib.Path(folder) / kind
        folder.mkdir(parents=True)
        self.log = folder / 'node.log'
        params = write_parameter_file(folder / 'robot.yaml', robot, max_stamp_skew=0.0,
                                      pose_timeout=10.0, **parameters)
        # The node runs as in production: without the field checks of the test runs.
        self.env = env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
                              ROS_DOMAIN_ID=str(domain_id), ROS_PYTHON_CHECK_FIELDS='0',
                              ROS_LOG_DIR=str(folder / 'ros_log'))
        module = (['-m', 'wire_interference.ros.process'] if kind == 'monitor'
                  else [str(HERE / 'floor_node.py')])
        # Its output goes to a file: a pipe that nobody reads would stall it once full.
        with open(self.log, 'wb') as log:
            self.process = subprocess.Popen(
                [sys.executable, *module, '--ros-args', '--params-file', str(params)],
                env=env, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT)
        from node_client import NodeClient
        self.client = NodeClient(domain_id, f'bench_client_{kind}_{domain_id}')

    def run(self, positions, quaternions, rate):
        """Return the client's figures of one run of these poses at ``rate``."""
        answers = (monitor_answers(self.robot, positions, quaternions)
                   if self.kind == 'monitor' else floor_answers(positions))
        return dict(self.client.run('world', positions, quaternions, answers, rate,
                                    self.process.pid), rate_hz=rate)

    def cpu_seconds(self):
        """Return the CPU time the node and its helper processes took so far (s)."""
        from node_client import _cpu_seconds
        return _cpu_seconds(self.process.pid)

    def report(self):
        """Return the node's last log lines."""
        return f'the {self.kind}, last lines:\n{self.log.read_text(errors="replace")[-4000:]}'

    def close(self):
        """Stop the client and the node."""
        self.client.close()
        self.process.terminate()
        self.process.wait(timeout=10)


def _domain_id(offset):
    """Return a ROS domain of this run (its own, so that nodes of one run do not meet)."""
    return 1 + (os.getpid() + 50 + offset) % 100


def _median_run(runs):
    """Return the median over runs of each figure."""
    return {key: float(np.median([run[key] for run in runs])) for key in runs[0]}


def _idle_cpu(nodes, seconds):
    """
    Return {key: share of a core} that each of ``nodes``, all up, takes receiving nothing.

    Measured over ``seconds`` after as many of quiet, which the work of the last poses (their
    statuses and markers) takes to end.
    """
    time.sleep(seconds)
    before, start = {key: node.cpu_seconds() for key, node in nodes.items()}, time.monotonic()
    time.sleep(seconds)
    elapsed = time.monotonic() - start
    return {key: (node.cpu_seconds() - before[key]) / elapsed for key, node in nodes.items()}


def bench_node(smoke):
    """
    Run the floor and the monitor side by side, then the load case and the section markers.

    The nodes run at once, each in its own ROS domain with its own client, and take turns:
    each fixed rate ``rounds`` times in alternation (the medians are reported), then a ladder
    of rates, each once per node, until a node drops a pose; last, with all of them up, what
    each takes of a core receiving nothing. Beside the drops, which include the poses that a
    late client sent two at once, the share of the poses that the node had a period to take
    that it dropped (``NodeClient.run``), and the median over the rounds of its excess over the
    floor's in the same round, in points.
    """
    duration, rounds = (1.0, 1) if smoke else (5.0, 5)
    rates = (100.0,) if smoke else (100.0, 1000.0)
    ladder = () if smoke else (200.0, 500.0, 800.0, 1000.0, 1200.0, 1500.0, 2000.0)
    robot = node_robot(box_frame_robot(twelve_facet_box()))
    # CoGiRo (8 wires, no end-effector model) with its tension analysis on, and off; with
    # four more wires (12), whose tensions are deferred.
    cogiro = node_robot(load_robot(HERE.parent / 'config' / 'cogiro.yaml'))
    bare = dataclasses.replace(cogiro, statics=None)
    twelve = node_robot(cogiro_with_floor_wires(4))
    cases = (('floor', 'floor', robot, {}), ('box_frame_8_wires_12_facets', 'monitor', robot, {}),
             ('cogiro_8_wires_tensions_on', 'monitor', bare, tension_parameters(cogiro)),
             ('cogiro_8_wires_tensions_off', 'monitor', bare, {}),
             ('cogiro_12_wires_tensions_deferred', 'monitor',
              dataclasses.replace(twelve, statics=None), tension_parameters(twelve)))
    results = {}
    with tempfile.TemporaryDirectory() as folder:
        nodes = {}
        try:
            for offset, (key, kind, under_test, parameters) in enumerate(cases):
                nodes[key] = NodeUnderTest(kind, under_test, pathlib.Path(folder) / key,
                                           _domain_id(offset), **parameters)
            runs = {key: [] for key in nodes}
            for rate in rates:
                turns = {key: [] for key in nodes}
                for _ in range(rounds):
                    for key, node in nodes.items():
                        turns[key].append(node.run(*run_path(int(rate * duration)), rate))
                for key in nodes:
                    for run, floor in zip(turns[key], turns['floor']):
                        run['beyond_floor_points'] = (run['spaced_dropped_percent']
                                                      - floor['spaced_dropped_percent'])
                    runs[key].append(_median_run(turns[key]))
            sustained, climbing = dict.fromkeys(nodes), set(nodes)
            for rate in ladder:
                for key in sorted(climbing):
                    if nodes[key].run(*run_path(int(2.0 * rate)), rate)['dropped'] > 0:
                        climbing.discard(key)
                    else:
                        sustained[key] = rate
            idle = _idle_cpu(nodes, 1.0 if smoke else 5.0)
            for key, node in nodes.items():
                platform = node.robot.platform
                results[key] = {'kind': node.kind, 'wires': node.robot.wire_count,
                                'facets': 0 if platform is None else len(platform.facets),
                                'rounds': rounds, 'idle_cpu': idle[key], 'runs': runs[key]}
                if ladder:
                    results[key]['highest_rate_without_drops_hz'] = sustained[key]
        except BaseException:
            for node in nodes.values():
                print(node.report(), file=sys.stderr)
            raise
        finally:
            for node in nodes.values():
                node.close()
        if not smoke:
            ring = node_robot(sphere_robot(16))
            node = NodeUnderTest('monitor', ring, pathlib.Path(folder) / 'ring', _domain_id(2))
            try:
                results['ring_16_wires_200_facets'] = {
                    'kind': 'monitor', 'wires': ring.wire_count,
                    'facets': len(ring.platform.facets), 'rounds': rounds,
                    'runs': [_median_run([node.run(*run_path(5000), 1000.0)
                                          for _ in range(rounds)])]}
            finally:
                node.close()
            results['section_markers'] = _section_runs(robot, 1000.0, duration, folder)
            results['path_check'] = _path_runs(1000.0, duration, folder)
        results['flipping'] = _flipping_runs(duration, folder, rounds)
    return results


def _flipping_runs(duration, folder, rounds):
    """
    Run the monitor on a stream flipping at the warning distance, and on a steady stream.

    Per FLIPPING robot and rate: the two ``flipping_poses`` in turn, as sensor noise gives a
    margin at the threshold, and the first of them alone; ``rounds`` times each in turn, the
    median of each figure. The answered fraction is of the poses sent.
    """
    results = {}
    for offset, (n, rate) in enumerate(FLIPPING):
        robot = ring_robot(n, twelve_facet_box())
        positions, quaternions = flipping_poses(robot)
        count = int(rate * duration)
        turns = np.arange(count) % 2
        streams = {'steady': (positions[np.zeros(count, int)], [quaternions[0]] * count),
                   'flipping': (positions[turns], [quaternions[k] for k in turns])}
        node = NodeUnderTest('monitor', robot, pathlib.Path(folder) / f'flipping_{n}',
                             _domain_id(5 + offset))
        runs = {name: [] for name in streams}
        try:
            for _ in range(rounds):
                for name, stream in streams.items():
                    runs[name].append(node.run(*stream, rate))
        finally:
            node.close()
        medians = {name: _median_run(figures) for name, figures in runs.items()}
        results[f'{n}_wires'] = {
            'wires': n, 'facets': len(robot.platform.facets), 'rate_hz': rate,
            'rounds': rounds, **medians,
            'answered_ratio': medians['flipping']['answered'] / medians['steady']['answered']}
    return results


def _section_runs(robot, rate, duration, folder, rounds=3):
    """
    Pose latency while the section markers are redrawn, against runs without redrawing.

    The monitor with ``section_period`` 0.05 s, ``rounds`` times in turn: the platform keeping
    its orientation (no section to draw) and turning (a section every 50 ms, in the node's
    drawing process); the median over the rounds of each figure. The client counts the
    sections it receives without deserialising them: its own work must not move the times.
    """
    count = int(rate * duration)
    runs = {'still': [], 'turning': []}
    node = NodeUnderTest('monitor', robot, pathlib.Path(folder) / 'sections', _domain_id(3),
                         section_period=0.05)
    try:
        drawn = []
        node.client.node.create_subscription(
            MarkerArray, '/wire_interference/section_markers', drawn.append, 100, raw=True)
        for _ in range(rounds):
            for name, path in (('still', run_path(count)), ('turning', turning_path(count, rate))):
                drawn.clear()
                runs[name].append(dict(node.run(*path, rate), sections_drawn=len(drawn)))
    finally:
        node.close()
    return {'wires': robot.wire_count, 'rounds': rounds,
            **{name: _median_run(results) for name, results in runs.items()}}


def _path_runs(rate, duration, folder, rounds=3, poses=10_000):
    """
    Pose latency while the node checks a 10 000-pose path, against runs without.

    A planner process (``path_publisher.py``) sends the path every 0.25 s during the busy
    runs, faster than it is checked, so that the node's path process is never idle; an idle
    run waits until the paths still queued are done. The third kind of run has no path: a
    process placed as the path process is spins beside the node (``_idle_load``), so that
    the checking runs can be told from what any work at that priority costs on this machine.
    The three kinds alternate.
    """
    robot = node_robot(path_robot())
    path_file = pathlib.Path(folder) / 'path.npy'
    positions, quaternions = planned_path(poses)
    np.save(path_file, np.column_stack([positions, quaternions]))
    node = NodeUnderTest('monitor', robot, pathlib.Path(folder) / 'paths', _domain_id(4))
    runs = {'idle': [], 'checking': [], 'idle_load': []}
    try:
        for _ in range(rounds):
            runs['idle'].append(node.run(*run_path(int(rate * duration)), rate))
            checked = int(node.client.summary.get('paths_checked', 0))
            planner = subprocess.Popen(
                [sys.executable, str(HERE / 'path_publisher.py'), str(_domain_id(4)),
                 str(path_file), '0.25'], env=node.env, stdout=subprocess.DEVNULL)
            try:
                time.sleep(2.0)  # the planner is up and the first path is being checked
                busy = node.run(*run_path(int(rate * duration)), rate)
            finally:
                planner.terminate()
                planner.wait(timeout=10)
            busy['paths_checked'] = int(node.client.summary.get('paths_checked', 0)) - checked
            runs['checking'].append(busy)
            _paths_drained(node.client)
            with _idle_load():
                runs['idle_load'].append(node.run(*run_path(int(rate * duration)), rate))
    finally:
        node.close()
    return {'wires': robot.wire_count, 'path_poses': poses, 'rounds': rounds,
            **{name: _median_run(results) for name, results in runs.items()}}


#: How long each call of the idle load spins (s): about one path check of the path bench.
IDLE_LOAD_CALL = 0.15


@contextlib.contextmanager
def _idle_load():
    """
    Keep an ``IdleLoad`` busy, one call after another, while the block runs.

    Raises the OffloadError of a call that failed meanwhile: the run had no load throughout.
    """
    load = Offload(IdleLoad, 'bench idle load')
    load.call('spin', 0.0)  # the child is up
    stop, failures = threading.Event(), []

    def spin():
        try:
            while not stop.is_set():
                load.call('spin', IDLE_LOAD_CALL)
        except OffloadError as error:
            failures.append(error)

    thread = threading.Thread(target=spin, name='idle load', daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()
        load.close()
    if failures:
        raise failures[0]


def _paths_drained(client, quiet=2.0, timeout=60.0):
    """Wait until the node has checked the paths still queued (its counters stay put)."""
    def counted():
        return (client.summary.get('paths_checked'), client.summary.get('paths_refused'))
    last, since, deadline = counted(), time.monotonic(), time.monotonic() + timeout
    while time.monotonic() - since < quiet and time.monotonic() < deadline:
        time.sleep(0.1)
        if counted() != last:
            last, since = counted(), time.monotonic()
