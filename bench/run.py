"""
``make bench``: measured speed of the analysis and of the live node, side by side.

The same robots, seed and poses every run. Prints the tables and writes them as JSON
(``bench/results.json``).

1. Section analysis (``analyse_section``: interference lines of all pairs, workspace section,
   cells; and the interference lines alone) beside a sampling baseline on a grid
   (``sampling.py``), in the same run.
2. The per-pose work of the monitor's core (``Monitor.pose``: checks, lengths, distances,
   end-effector, crossing check, states) without ROS, against a 12-facet end-effector; the
   start-up: the kernels compiled on an empty cache, then loaded from it; and how much slower
   one CPU runs while the other is busy.
3. The statuses: what a publication costs the node's executor thread (``StatusPublication``
   on a stream flipping at the warning distance, and the snapshot of the full arrays) beside
   building every status there, as the node did before.
4. The node end to end with the real rclpy on loopback, beside the floor (``floor_node.py``,
   the same topics and QoS and no work) driven by the same client in the same run: poses at
   fixed rates, latency from publish to receipt of ``~/min_margin``, drops, CPU, the
   highest rate without a drop; the latency while the section markers are redrawn, while
   paths are checked, and beside a process spinning at the path process's priority; and a
   stream flipping at the warning distance beside a steady one.
5. The example design sweep on a local Dask cluster of 1 and of 2 workers, the scheduler's
   cost per task, and what a 10 000-case study would take on more workers (projected).

``--smoke`` runs a few seconds of each, for CI.
"""

import argparse
import contextlib
import dataclasses
import itertools
import json
import math
import os
import pathlib
import platform
import subprocess
import sys
import tempfile
import threading
import time

from bench_robots import (box_frame_robot, path_robot, pose_path, pose_robots, ring_robot,
                          section_robots, sphere_robot, twelve_facet_box)
from idle_load import IdleLoad
import numba
import numpy as np
from parameter_files import write_parameter_file
from sampling import sampled_crossings

from visualization_msgs.msg import MarkerArray
from wire_interference.analysis.evaluation import evaluate_into, PoseEvaluator
from wire_interference.analysis.parameter_file import (DEFAULT_NODE_NAME, load_parameter_file,
                                                       load_robot)
from wire_interference.analysis.path_check import check_path
from wire_interference.analysis.section import analyse_section, clip_piece
from wire_interference.analysis.workspace import analyse_workspace
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion
from wire_interference.live.monitor import Monitor
from wire_interference.live.publication import StatusPublication
from wire_interference.live.settings import MonitorSettings
from wire_interference.live.statuses import monitor_statuses
from wire_interference.ros.messages import diagnostic_bytes
from wire_interference.ros.offload import Offload, OffloadError
from wire_interference.sweeps.engine import run_sweep
from wire_interference.sweeps.spec import load_sweep
from wire_interference.wires.interference_lines import pair_sections

ROTATION = euler_zxz_to_matrix(10.0, 20.0, 5.0)
#: The paper's robot is cut at the orientation of its Fig. 1 (at ROTATION no line meets it).
SECTION_ROTATIONS = {6: euler_zxz_to_matrix(70.0, 30.0, 0.0)}
#: Start and orientation of the node runs' path (node_client.py).
RUN_START, RUN_ROTATION = np.array([-0.2, 0.1, 0.05]), euler_zxz_to_matrix(10.0, 5.0, 3.0)
HERE = pathlib.Path(__file__).resolve().parent
#: Reference figures of a C++ peer (WireX) on this machine class, quoted by the benchmark
#: issue: all-pairs wedges at one orientation and the per-pose check, in microseconds.
WIREX = {'wedges_us': {6: 1.2, 8: 1.6, 12: 4.1, 16: 5.8},
         'per_pose_us': {6: 3.7, 8: 6.2, 12: 15.0, 16: 27.0}}


def median_and_p99(samples):
    """Return the median and 99th percentile of samples."""
    return float(np.median(samples)), float(np.percentile(samples, 99))


def timed(function, repeats):
    """Return the run times (s) of ``repeats`` calls."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return times


def bench_sections(smoke):
    """Exact section analysis beside the 1 cm sampling baseline, per robot."""
    rows = []
    robots = section_robots()
    for n, robot in robots.items():
        if smoke and n > 6:
            break
        rotation = SECTION_ROTATIONS.get(n, ROTATION)
        analysis = analyse_section(robot, rotation, 0.0)
        exact = median_and_p99(timed(lambda: analyse_section(robot, rotation, 0.0),
                                     3 if smoke else 51))[0]
        lines = median_and_p99(timed(lambda: pair_sections(robot, rotation, 0.0),
                                     3 if smoke else 201))[0]
        step = 0.05 if smoke else 0.01
        start = time.perf_counter()
        sampled = sampled_crossings(robot, rotation, 0.0, analysis.extent, step)
        baseline = time.perf_counter() - start
        errors = _sampling_errors(analysis, sampled)
        rows.append({
            'wires': n, 'pairs': len(robot.pairs), 'exact_ms': 1e3 * exact,
            'interference_lines_ms': 1e3 * lines,
            'baseline_step_m': step, 'baseline_ms': 1e3 * baseline,
            'ratio': baseline / exact, 'baseline_points': int(sum(map(len, sampled.values()))),
            'baseline_max_error_m': errors[0], 'baseline_median_error_m': errors[1]})
    return rows


def _sampling_errors(analysis, sampled):
    """Return the max and median distance of sampled crossings to the exact lines."""
    distances = []
    for k, points in sampled.items():
        section = analysis.pair_sections[k]
        pieces = [clip_piece(p, analysis.extent) for p in section.pieces]
        pieces = [np.array(p) for p in pieces if p is not None]
        for point in points:
            candidates = [float(np.linalg.norm(point - q)) for q in section.points]
            for start, end in pieces:
                direction = end - start
                length = float(direction @ direction)
                t = 0.0 if length == 0.0 else min(max(
                    float((point - start) @ direction) / length, 0.0), 1.0)
                candidates.append(float(np.linalg.norm(point - start - t * direction)))
            if candidates:
                distances.append(min(candidates))
    if not distances:
        return math.nan, math.nan
    return float(np.max(distances)), float(np.median(distances))


def bench_per_pose(smoke):
    """Median and p99 of Monitor.pose per wire count (12-facet box; then a 200-facet sphere)."""
    count = 500 if smoke else 20000
    positions, quaternions = pose_path(count)
    rows = []
    robots = [(n, robot) for n, robot in pose_robots().items() if not smoke or n == 8]
    if not smoke:
        robots.append((16, sphere_robot(16)))
    for n, robot in robots:
        monitor = Monitor(robot, MonitorSettings(max_stamp_skew=0.0))
        monitor.warm_up()
        times = []
        for k in range(count):
            now = 1.0 + 1e-3 * k
            start = time.perf_counter()
            monitor.pose('world', now, now, positions[k], quaternions[k])
            times.append(time.perf_counter() - start)
        median, p99 = median_and_p99(times[count // 10:])
        evaluator = PoseEvaluator(robot)

        def every_figure():
            return evaluator.evaluate(positions[0], np.eye(3)).translational_margins()

        full = median_and_p99(timed(every_figure, 200 if smoke else 2000))[0]
        rows.append({'wires': n, 'pairs': len(robot.pairs),
                     'facets': len(robot.platform.facets), 'median_us': 1e6 * median,
                     'p99_us': 1e6 * p99, 'evaluation_with_translational_margins_us': 1e6 * full,
                     'wirex_per_pose_us': WIREX['per_pose_us'].get(n)})
    return rows


#: Poses per look-ahead in the look-ahead's stream: 1 kHz poses, the default approach_period.
POSES_PER_LOOKAHEAD = 20


def bench_lookahead(smoke):
    """
    Time the look-ahead at 8 wires: Monitor.pose with it off and on, and one look-ahead.

    The same 1 kHz stream (``pose_path``) through two monitors in alternating rounds: with
    ``approach_horizon`` 0, and with the default, where each pose also reads its time to
    interference (as the node publishes it) and every POSES_PER_LOOKAHEAD poses a look-ahead
    runs (timed apart: the node runs it in a worker thread, never in a pose).
    """
    count, rounds = (500, 1) if smoke else (20000, 3)
    positions, quaternions = pose_path(count)
    robot = pose_robots()[8]
    monitors = {name: Monitor(robot, MonitorSettings(max_stamp_skew=0.0, **settings))
                for name, settings in (('off', {'approach_horizon': 0.0}), ('on', {}))}
    pose_times, lookahead_times, found = {'off': [], 'on': []}, [], 0
    for monitor in monitors.values():
        monitor.warm_up()
    for round_index in range(rounds):
        for name, monitor in monitors.items():
            for k in range(count):
                now = 1.0 + 1e-3 * (k + round_index * count)
                start = time.perf_counter()
                monitor.pose('world', now, now, positions[k], quaternions[k])
                if name == 'on':
                    monitor.time_to_interference(now)
                pose_times[name].append(time.perf_counter() - start)
                if name == 'on' and k % POSES_PER_LOOKAHEAD == 0:
                    job = monitor.approach_job(now)
                    if job is not None:
                        start = time.perf_counter()
                        found += math.isfinite(monitor.look_ahead(job).time)
                        lookahead_times.append(time.perf_counter() - start)
    off = median_and_p99(pose_times['off'])[0]
    on = median_and_p99(pose_times['on'])[0]
    median, p99 = median_and_p99(lookahead_times)
    return {'wires': 8, 'poses': count * rounds, 'pose_off_us': 1e6 * off,
            'pose_on_us': 1e6 * on, 'ratio': on / off, 'lookaheads': len(lookahead_times),
            'lookaheads_finding_interference': found, 'lookahead_median_us': 1e6 * median,
            'lookahead_p99_us': 1e6 * p99, 'lookahead_max_us': 1e6 * max(lookahead_times),
            'lookahead_core_share': median * 1000.0 / POSES_PER_LOOKAHEAD}


#: How far either side of ``warning_distance`` the flipping stream's smallest margins lie (m).
FLIP_OFFSET = 5e-4
#: The flipping streams: wires of the ring robot (12-facet box) and the rate of the poses.
FLIPPING = ((8, 1000.0), (32, 500.0))


def flipping_poses(robot, offset=FLIP_OFFSET):
    """
    Return two poses whose levels differ, at one orientation: (positions, quaternions).

    Where the smallest margin along ``pose_path`` first crosses the default
    ``warning_distance``, C is moved along the margin's gradient (finite differences), the
    orientation kept, until the margin lies ``offset`` below and then above the threshold
    (secant steps): what sensor noise does to a pose whose margin sits at the threshold.
    """
    positions, quaternions = pose_path(20000)
    monitor = Monitor(robot, MonitorSettings(max_stamp_skew=0.0))
    warning = monitor.settings.warning_distance

    def margin(position, quaternion):
        update = monitor.pose('world', 1.0, 1.0, position, quaternion)
        return update.min_margin - warning, update.levels.copy()

    margins = np.array([margin(p, q)[0] for p, q in zip(positions, quaternions)])
    for k in np.nonzero(margins[:-1] * margins[1:] < 0.0)[0]:
        centre, quaternion = positions[k], quaternions[k]
        gradient = np.array([margin(centre + 1e-5 * axis, quaternion)[0] - margins[k]
                             for axis in np.eye(3)]) / 1e-5
        direction = gradient / np.linalg.norm(gradient)
        ends = []
        for target in (-offset, offset):
            t0, t1 = 0.0, target - margins[k]
            f0 = margins[k] - target
            f1 = margin(centre + t1 * direction, quaternion)[0] - target
            for _ in range(30):
                if f1 == f0 or abs(f1) < 1e-3 * offset:
                    break
                t0, t1, f0 = t1, t1 - f1 * (t1 - t0) / (f1 - f0), f1
                f1 = margin(centre + t1 * direction, quaternion)[0] - target
            ends.append(centre + t1 * direction)
        (low, low_levels), (high, high_levels) = (margin(p, quaternion) for p in ends)
        if low < 0.0 < high and not np.array_equal(low_levels, high_levels):
            return np.array(ends), [quaternion] * 2
    raise RuntimeError(f'no flipping poses on the path of {robot.wire_count} wires')


#: The streams of ``bench_statuses``: its start (stale, then a first pose), then two.
STATUS_STREAMS = ('start', 'moving', 'flipping')


def bench_statuses(smoke):
    """
    Time what publishing statuses costs the node's executor thread (ring robots).

    Poses through ``StatusPublication`` as the node makes them: escalations rendered at once
    with the node's own publish (the statuses written as the DiagnosticArray's bytes,
    ``messages.diagnostic_bytes``), the changes of a window handed off as a snapshot, which
    is built here as the status process builds it (not counted in the executor's time) and
    comes back before the next pose. The bench's moving path, whose levels change as it
    goes, then the stream flipping at the warning distance; every period, the snapshot of
    every status. Beside them, every status rendered and serialised, as the node's executor
    did before. The stream's start comes first: the stale statuses, then the first pose,
    which changes every status.
    """
    rows = []
    count = 500 if smoke else 20000
    path = pose_path(count)
    for n, _ in FLIPPING:
        robot = ring_robot(n, twelve_facet_box())
        monitor = Monitor(robot, MonitorSettings(max_stamp_skew=0.0))
        monitor.warm_up()
        flipping = flipping_poses(robot)
        sent, away, built = [], [], []

        def publish(statuses):
            diagnostic_bytes(statuses, 0, 'bench')
            sent.append(('at once', len(statuses)))

        def hand_off(snapshot):
            away.append(snapshot)
            sent.append(('handed off', int(snapshot.only.sum())))

        def deliver():
            """Build what is away, as the status process does; it comes back at once."""
            while away:
                snapshot = away.pop()
                start = time.perf_counter()
                diagnostic_bytes(monitor_statuses(snapshot, monitor.evaluator), 0, 'bench')
                built.append(time.perf_counter() - start)
                publication.arrived(snapshot)

        def timing(stream, publishing, *args):
            """Run ``publishing(*args)``; time what it published as the ``stream``'s."""
            start, published = time.perf_counter(), len(sent)
            publishing(*args)
            if len(sent) > published:
                how, size = sent[-1]
                times[stream, how].append((time.perf_counter() - start, size))

        publication = StatusPublication(monitor, monitor.settings.status_min_interval, publish,
                                        hand_off)
        times = {(stream, how): [] for stream in STATUS_STREAMS
                 for how in ('at once', 'handed off')}
        timing('start', publication.watch, 1.0)
        for k in range(2 * count):
            now = 1.0 + 1e-3 * k
            stream = 'start' if k == 0 else 'moving' if k < count else 'flipping'
            position, quaternion = ((path[0][k], path[1][k]) if k < count else
                                    (flipping[0][k % 2], flipping[1][k % 2]))
            update = monitor.pose('world', now, now, position, quaternion)
            timing(stream, publication.after_pose, update, now)
            deliver()
        row_poses = _pose_and_publication_us(monitor, publication, flipping, count, deliver)
        now = 1.0 + 2e-3 * count
        snapshot = median_and_p99(timed(lambda: monitor.snapshot(now), 20 if smoke else 200))
        every = median_and_p99(timed(lambda: diagnostic_bytes(
            monitor.statuses(now), 0, 'bench'), 5 if smoke else 50))
        row = {'wires': n, 'poses_per_stream': count, 'statuses': len(monitor.statuses(now)),
               **row_poses,
               'snapshot_median_ms': 1e3 * snapshot[0], 'snapshot_p99_ms': 1e3 * snapshot[1],
               'every_status_median_ms': 1e3 * every[0],
               'built_median_ms': 1e3 * float(np.median(built)) if built else math.nan}
        for (stream, how), timings in times.items():
            seconds = [t for t, _ in timings] or [math.nan]
            row.setdefault(stream, {})[how] = {
                'publications': len(timings),
                'statuses_per_publication': float(np.median(
                    [size for _, size in timings])) if timings else math.nan,
                'median_ms': 1e3 * float(np.median(seconds)),
                'max_ms': 1e3 * float(np.max(seconds))}
        rows.append(row)
    return rows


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


def bench_node(smoke):
    """
    Run the floor and the monitor side by side, then the load case and the section markers.

    Both nodes run at once, each in its own ROS domain with its own client, and take turns:
    each fixed rate ``rounds`` times in alternation (the medians are reported), then a
    ladder of rates, each once per node, until a node drops a pose.
    """
    duration, rounds = (1.0, 1) if smoke else (5.0, 3)
    rates = (100.0,) if smoke else (100.0, 1000.0)
    ladder = () if smoke else (200.0, 500.0, 800.0, 1000.0, 1200.0, 1500.0, 2000.0)
    robot = node_robot(box_frame_robot(twelve_facet_box()))
    results = {}
    with tempfile.TemporaryDirectory() as folder:
        nodes = {}
        try:
            for offset, (key, kind) in enumerate((('floor', 'floor'),
                                                  ('box_frame_8_wires_12_facets', 'monitor'))):
                nodes[key] = NodeUnderTest(kind, robot, folder, _domain_id(offset))
            runs = {key: [] for key in nodes}
            for rate in rates:
                turns = {key: [] for key in nodes}
                for _ in range(rounds):
                    for key, node in nodes.items():
                        turns[key].append(node.run(*run_path(int(rate * duration)), rate))
                for key in nodes:
                    runs[key].append(_median_run(turns[key]))
            sustained, climbing = dict.fromkeys(nodes), set(nodes)
            for rate in ladder:
                for key in sorted(climbing):
                    if nodes[key].run(*run_path(int(2.0 * rate)), rate)['dropped'] > 0:
                        climbing.discard(key)
                    else:
                        sustained[key] = rate
            for key, node in nodes.items():
                results[key] = {'kind': node.kind, 'wires': robot.wire_count,
                                'facets': len(robot.platform.facets), 'rounds': rounds,
                                'runs': runs[key]}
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


def _pose_and_publication_us(monitor, publication, flipping, count, deliver):
    """
    Return the median executor work per pose (us) of a steady and of a flipping stream.

    ``Monitor.pose`` and ``StatusPublication.after_pose``, what the node's pose callback does
    apart from rclpy's own handling of the messages (the same for both): the first of the
    two flipping poses again and again, then both in turn, in blocks of 1000 alternating.
    ``deliver()``, not timed, brings back what was handed off.
    """
    times = {'steady': [], 'flipping': []}
    clock = 10.0
    for block in range(max(2, count // 1000)):
        name = ('steady', 'flipping')[block % 2]
        for k in range(1000):
            clock += 1e-3
            turn = k % 2 if name == 'flipping' else 0
            start = time.perf_counter()
            update = monitor.pose('world', clock, clock, flipping[0][turn], flipping[1][turn])
            if update.levels_changed:
                publication.after_pose(update, clock)
            times[name].append(time.perf_counter() - start)
            deliver()
    return {f'{name}_pose_us': 1e6 * float(np.median(values)) for name, values in times.items()}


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


def planned_path(count, degrees=30.0):
    """Return the path bench's poses: C on a gentle S from -0.4 to 0.4 m, turning ``degrees``."""
    s = np.linspace(0.0, 1.0, count)
    positions = np.column_stack([-0.4 + 0.8 * s, 0.2 * np.sin(2.0 * math.pi * s),
                                 0.1 * s])
    quaternions = np.array([matrix_to_quaternion(euler_zxz_to_matrix(degrees * t, 0.0, 0.0))
                            for t in s])
    return positions, quaternions


def bench_path_check(smoke):
    """Time the certified check of a 1000-pose path turning 30° (8 wires, 12 facets, a table)."""
    robot = path_robot()
    positions, quaternions = planned_path(1000)
    report = check_path(robot, positions, quaternions)
    total = median_and_p99(timed(lambda: check_path(robot, positions, quaternions),
                                 2 if smoke else 11))[0]
    return {'poses': len(positions), 'wires': robot.wire_count,
            'facets': len(robot.platform.facets), 'obstacles': len(robot.obstacles),
            'turn_deg': 30.0, 'total_ms': 1e3 * total,
            'per_segment_us': 1e6 * total / (len(positions) - 1), 'pieces': report.pieces,
            'valid': report.valid, 'certified': report.certified,
            'violations': len(report.violations)}


#: The 3-D workspace cases: the paper's robot, wires only at Fig. 1's orientation, and with
#: its plate at the demo's.
WORKSPACE_CASES = {'wires, Fig. 1': (False, (70.0, 30.0, 0.0)),
                   'plate, psi 20, theta 30': (True, (20.0, 30.0, 0.0))}


def bench_workspace(smoke):
    """
    Time the certified 3-D workspace against a grid of the per-pose kernel at its resolution.

    The grid is what a user of the peers would do: one pose per box of the analysis' finest
    size over the same box. It is timed on GRID_SAMPLE poses of it and scaled.
    """
    rows = []
    for name, (bodies, angles) in WORKSPACE_CASES.items():
        robot = load_robot(HERE.parent / 'config' / 'merlet2004_6wire.yaml')
        if not bodies:
            robot = dataclasses.replace(robot, platform=None, obstacles=())
        rotation = euler_zxz_to_matrix(*angles)
        resolution = 0.3 if smoke else None
        analysis = analyse_workspace(robot, rotation, resolution=resolution)
        seconds = median_and_p99(timed(
            lambda: analyse_workspace(robot, rotation, resolution=resolution),
            1 if smoke else 3))[0]
        lower, upper = np.array(analysis.box[:3]), np.array(analysis.box[3:])
        finest = (upper - lower) / 2.0 ** int(analysis.leaves['key'][:, 0].max())
        grid = int(np.prod(np.ceil((upper - lower) / finest)))
        evaluator = PoseEvaluator(robot)
        report = evaluator.evaluate(lower, rotation)
        points = lower + np.random.default_rng(5).random((500 if smoke else 20000, 3)) * (
            upper - lower)

        def sample():
            for point in points:
                report.values[:3] = point
                evaluate_into(evaluator.floats, evaluator.ints, report.values,
                              report.verdicts, math.inf)
        per_pose = median_and_p99(timed(sample, 3))[0] / len(points)
        volumes = analysis.volumes
        rows.append({'case': name, 'resolution': analysis.resolution,
                     'boxes': len(analysis.leaves['class']), 'seconds': seconds,
                     'grid_poses': grid, 'grid_per_pose_us': 1e6 * per_pose,
                     'grid_seconds': grid * per_pose, 'ratio': grid * per_pose / seconds,
                     'undecided_share': volumes['undecided'] / volumes['length_feasible_upper'],
                     'cells': len(analysis.cells)})
    return rows


#: What the sweep's scaling is projected for (cases), and on how many workers.
STUDY_CASES, STUDY_WORKERS = 10_000, (1, 2, 8, 32, 128)


def bench_sweep(smoke):
    """
    Time the example sweep on a local Dask cluster of 1 and of 2 workers, and project it.

    Each run starts its own cluster and journal (nothing resumed), after an untimed case has
    filled the kernel cache that its workers load from. The scheduler's cost per
    task is that of trivial tasks on the 2-worker cluster; a study of STUDY_CASES cases on N
    workers is projected as cases x (median case time / N + cost per task).
    """
    from distributed import Client, LocalCluster

    base = load_parameter_file(HERE.parent / 'config' / 'merlet2004_6wire.yaml',
                               DEFAULT_NODE_NAME)
    sweep = load_sweep(HERE.parent / 'config' / 'merlet2004_sweep.yaml', base)
    if smoke:
        sweep = dataclasses.replace(sweep, cases=sweep.cases[:4])
    runs = {}
    with tempfile.TemporaryDirectory() as folder:
        # Untimed: a first case compiles the kernels into the cache the timed workers load.
        run_sweep(dataclasses.replace(sweep, cases=sweep.cases[:1]),
                  pathlib.Path(folder) / 'warm', workers=1)
        for workers in (1, 2):
            run = run_sweep(sweep, pathlib.Path(folder) / str(workers), workers=workers)
            assert run.failed == 0, 'a case of the example sweep failed'
            runs[workers] = {'seconds': run.seconds,
                             'cases_per_minute': 60.0 * len(sweep.cases) / run.seconds,
                             'case_median_s': float(np.median([r['seconds']
                                                               for r in run.records]))}
    tasks = 50 if smoke else 1000
    with LocalCluster(n_workers=2, threads_per_worker=1, host='127.0.0.1',
                      dashboard_address=None) as cluster, Client(cluster) as client:
        client.gather(client.map(abs, range(10), pure=False))
        started = time.perf_counter()
        client.gather(client.map(abs, range(tasks), pure=False))
        per_task = (time.perf_counter() - started) / tasks
    case = runs[1]['case_median_s']
    return {'cases': len(sweep.cases), 'analysis': sweep.analysis, 'runs': runs,
            'speedup': runs[1]['seconds'] / runs[2]['seconds'],
            'task_overhead_ms': 1e3 * per_task, 'study_cases': STUDY_CASES,
            'study_hours': {n: STUDY_CASES * (case / n + per_task) / 3600.0
                            for n in STUDY_WORKERS}}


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


STARTUP = """
import sys, time
start = time.perf_counter()
sys.path.insert(0, {bench!r})
from bench_robots import sphere_robot
from wire_interference.live.monitor import Monitor
robot = sphere_robot(16)
imported = time.perf_counter()
monitor = Monitor(robot)
built = time.perf_counter()
monitor.warm_up()
print(imported - start, built - imported, time.perf_counter() - built)
"""


def bench_startup():
    """Import, build and warm up a monitor, with an empty kernel cache and then a full one."""
    rows = {}
    with tempfile.TemporaryDirectory() as folder:
        env = dict(os.environ, NUMBA_CACHE_DIR=folder)
        for name in ('cold_cache', 'warm_cache'):
            start = time.perf_counter()
            result = subprocess.run([sys.executable, '-c', STARTUP.format(bench=str(HERE))],
                                    env=env, capture_output=True, text=True, check=True)
            imported, built, warmed = (float(v) for v in result.stdout.split())
            rows[name] = {'process_s': time.perf_counter() - start, 'import_s': imported,
                          'monitor_s': built, 'kernels_s': warmed}
    return rows


#: ``bench_core_sharing``'s timed loop: pinned to a CPU (``{cpu}``), prints its times (s).
TIMED_LOOP = """
import os, time
os.sched_setaffinity(0, {{{cpu}}})
for _ in range(5):
    start = time.perf_counter()
    total = 0
    for k in range(2_000_000):
        total += k * k
    print(time.perf_counter() - start)
"""
#: What spins beside it, pinned to another CPU (``{cpu}``).
SPINNER = 'import os\nos.sched_setaffinity(0, {{{cpu}}})\nwhile True:\n    pass'


def bench_core_sharing(smoke):
    """
    Return how much slower one CPU's work runs while the other CPU is busy (ratio of medians).

    A pure-Python loop pinned to the first CPU this process may use, alone and with a loop
    spinning on the second, in alternation (``rounds`` each). Where the two are hyperthreads
    of one core (on a VM, the host's placement of its vCPUs decides, and may change), work on
    the other CPU slows the node whatever its priority: the path process's, say
    (docs/performance.md). None with fewer than two CPUs, or without affinities.
    """
    cpus = sorted(os.sched_getaffinity(0)) if hasattr(os, 'sched_getaffinity') else []
    if len(cpus) < 2:
        return None
    rounds = 1 if smoke else 3
    times = {'alone': [], 'beside_a_spinner': []}
    for _ in range(rounds):
        for name in times:
            spinner = (None if name == 'alone' else
                       subprocess.Popen([sys.executable, '-c', SPINNER.format(cpu=cpus[1])]))
            try:
                result = subprocess.run([sys.executable, '-c', TIMED_LOOP.format(cpu=cpus[0])],
                                        check=True, capture_output=True, text=True)
            finally:
                if spinner is not None:
                    spinner.kill()
                    spinner.wait()
            times[name] += [float(value) for value in result.stdout.split()]
    medians = {f'{name}_ms': 1e3 * float(np.median(values)) for name, values in times.items()}
    return {'rounds': rounds, **medians,
            'ratio': medians['beside_a_spinner_ms'] / medians['alone_ms']}


def machine():
    """Return a description of this machine."""
    model = next((line.split(':', 1)[1].strip() for line in
                  pathlib.Path('/proc/cpuinfo').read_text().splitlines()
                  if line.startswith('model name')), platform.processor())
    return {'cpu': model, 'cores': os.cpu_count(), 'python': platform.python_version(),
            'numpy': np.__version__, 'numba': numba.__version__}


def table(results):
    """Return the results as the markdown tables of docs/performance.md."""
    step = results['sections'][0]['baseline_step_m']
    lines = [f'| wires | pairs | section (ms) | interference lines alone (ms) '
             f'| {100 * step:.0f} cm sampling (ms) | ratio | sampling max error (m) |',
             '|' + ' --- |' * 7]
    for row in results['sections']:
        lines.append(f'| {row["wires"]} | {row["pairs"]} | {row["exact_ms"]:.2f} | '
                     f'{row["interference_lines_ms"]:.3f} | {row["baseline_ms"]:.0f} | '
                     f'{row["ratio"]:.0f}x | {row["baseline_max_error_m"]:.4f} |')
    lines += ['', '| wires | facets | per pose median (us) | p99 (us) | evaluation with '
              'translational margins (us) | WireX per pose (us, quoted) |',
              '|' + ' --- |' * 6]
    for row in results['per_pose']:
        wirex = row['wirex_per_pose_us']
        lines.append(f'| {row["wires"]} | {row["facets"]} | {row["median_us"]:.1f} | '
                     f'{row["p99_us"]:.1f} | '
                     f'{row["evaluation_with_translational_margins_us"]:.1f} | '
                     f'{"-" if wirex is None else wirex} |')
    ahead = results['lookahead']
    lines += ['', '| look-ahead, 8 wires | poses | Monitor.pose off (us) | on (us) | ratio '
              '| look-aheads | median (us) | p99 (us) | share of a core |', '|' + ' --- |' * 9,
              f'| 1 kHz stream, one every {POSES_PER_LOOKAHEAD} poses | {ahead["poses"]} | '
              f'{ahead["pose_off_us"]:.2f} | {ahead["pose_on_us"]:.2f} | {ahead["ratio"]:.2f} | '
              f'{ahead["lookaheads"]} ({ahead["lookaheads_finding_interference"]} finite) | '
              f'{ahead["lookahead_median_us"]:.0f} | {ahead["lookahead_p99_us"]:.0f} | '
              f'{100 * ahead["lookahead_core_share"]:.1f}% |']
    lines += ['', '| start-up (16 wires, 200 facets) | process (s) | imports (s) '
              '| Monitor (s) | kernels (s) |', '|' + ' --- |' * 5]
    for name, row in results['startup'].items():
        lines.append(f'| {name.replace("_", " ")} | {row["process_s"]:.2f} | '
                     f'{row["import_s"]:.2f} | {row["monitor_s"]:.3f} | '
                     f'{row["kernels_s"]:.2f} |')
    sharing = results['core_sharing']
    if sharing is not None:
        lines += ['', '| a pure-Python loop on one CPU | alone (ms) | beside a loop on the '
                  'other CPU (ms) | ratio |', '|' + ' --- |' * 4,
                  f'| median of {5 * sharing["rounds"]} | {sharing["alone_ms"]:.1f} | '
                  f'{sharing["beside_a_spinner_ms"]:.1f} | {sharing["ratio"]:.2f} |']
    path = results['path_check']
    lines += ['', '| path check | poses | turn | pieces | verdict | total (ms) '
              '| per segment (us) |',
              '|' + ' --- |' * 7,
              f'| {path["wires"]} wires, {path["facets"]} facets, {path["obstacles"]} obstacle | '
              f'{path["poses"]} | {path["turn_deg"]:.0f}° | {path["pieces"]} | '
              f'{"valid" if path["valid"] else "not valid"} | {path["total_ms"]:.2f} | '
              f'{path["per_segment_us"]:.2f} |']
    lines += ['', '| node | rate (Hz) | sent | dropped by the node | latency p50 (ms) '
              '| p99 (ms) | max (ms) | node CPU |', '|' + ' --- |' * 8]
    sections = results['node'].get('section_markers')
    runs = [(_node_name(node), run) for key, node in results['node'].items()
            if 'runs' in node for run in node['runs']]
    if sections is not None:
        runs += [(f'monitor, {sections["wires"]} wires, section markers {name}'
                  f' ({sections[name]["sections_drawn"]:.0f} drawn; median of '
                  f'{sections["rounds"]} runs)', sections[name])
                 for name in ('still', 'turning')]
    checks = results['node'].get('path_check')
    if checks is not None:
        checking = (f'checking {checks["checking"]["paths_checked"]:.0f} paths of '
                    f'{checks["path_poses"]} poses')
        runs += [(f'monitor, {checks["wires"]} wires, {label} (median of {checks["rounds"]} runs)',
                  checks[name]) for name, label in (
                      ('idle', 'idle'), ('checking', checking),
                      ('idle_load', 'no path, beside a process spinning at the priority of '
                                    'the path process'))]
    for name, run in runs:
        lines.append(f'| {name} | {run["rate_hz"]:.0f} | {run["sent"]:.0f} | '
                     f'{run["dropped"]:.0f} | '
                     f'{run["latency_p50_ms"]:.2f} | {run["latency_p99_ms"]:.2f} | '
                     f'{run["latency_max_ms"]:.2f} | {100 * run["node_cpu"]:.0f}% |')
    lines += ['', '| statuses, executor thread | poses | publications | statuses each '
              '| median (ms) | max (ms) |', '|' + ' --- |' * 6]
    for row in results['statuses']:
        for stream, how in itertools.product(STATUS_STREAMS, ('at once', 'handed off')):
            figures = row[stream][how]
            if not figures['publications']:
                continue
            lines.append(f'| {row["wires"]} wires, {stream} stream, {how} | '
                         f'{row["poses_per_stream"]} | {figures["publications"]} | '
                         f'{figures["statuses_per_publication"]:.0f} | '
                         f'{figures["median_ms"]:.3f} | {figures["max_ms"]:.3f} |')
        lines.append(f'| {row["wires"]} wires, changes built in the status process | | | | '
                     f'{row["built_median_ms"]:.3f} | |')
        lines.append(f'| {row["wires"]} wires, snapshot for the status process (every '
                     f'period) | | | {row["statuses"]} | {row["snapshot_median_ms"]:.3f} | '
                     f'{row["snapshot_p99_ms"]:.3f} (p99) |')
        lines.append(f'| {row["wires"]} wires, every status in the executor (before) | | | '
                     f'{row["statuses"]} | {row["every_status_median_ms"]:.2f} | |')
        lines.append(f'| {row["wires"]} wires, pose and publication, steady / flipping (us) '
                     f'| | | | {row["steady_pose_us"]:.1f} / {row["flipping_pose_us"]:.1f} | |')
    lines += ['', '| stream at the warning distance | rate (Hz) | sent | answered | dropped '
              '| /diagnostics per s | node CPU |', '|' + ' --- |' * 7]
    for key, row in results['node']['flipping'].items():
        for name in ('steady', 'flipping'):
            run = row[name]
            lines.append(f'| {row["wires"]} wires, {row["facets"]} facets, {name} '
                         f'(median of {row["rounds"]}) | {row["rate_hz"]:.0f} | '
                         f'{run["sent"]:.0f} | {100 * run["answered"]:.1f}% | '
                         f'{run["dropped"]:.0f} | {run["diagnostics_per_s"]:.1f} | '
                         f'{100 * run["node_cpu"]:.0f}% |')
        lines.append(f'| {row["wires"]} wires: flipping answered / steady answered | | | '
                     f'{row["answered_ratio"]:.3f} | | | |')
    lines += ['', "| 3-D workspace, paper's robot | resolution | boxes | certified (s) "
              '| grid poses | grid per pose (us) | grid (s, scaled) | ratio | undecided share '
              '| cells |',
              '|' + ' --- |' * 10]
    for row in results['workspace']:
        lines.append(f'| {row["case"]} | {row["resolution"]:.3g} | {row["boxes"]} | '
                     f'{row["seconds"]:.2f} | {row["grid_poses"]} | '
                     f'{row["grid_per_pose_us"]:.2f} | {row["grid_seconds"]:.1f} | '
                     f'{row["ratio"]:.0f}x | {100 * row["undecided_share"]:.2f}% | '
                     f'{row["cells"]} |')
    sweep = results['sweep']
    lines += ['', f'| sweep ({sweep["cases"]} cases of {sweep["analysis"]}) | workers | wall (s) '
              '| cases per minute | case median (s) |', '|' + ' --- |' * 5]
    for workers, run in sweep['runs'].items():
        lines.append(f'| local cluster | {workers} | {run["seconds"]:.1f} | '
                     f'{run["cases_per_minute"]:.0f} | {run["case_median_s"]:.3f} |')
    lines.append(f'| 2 workers / 1 worker (speed-up) | | {sweep["speedup"]:.2f} | | |')
    lines += ['', f'| {sweep["study_cases"]} cases on paper (scheduler '
              f'{sweep["task_overhead_ms"]:.2f} ms per task) | '
              + ' | '.join(f'{n} worker{"s" * (int(n) > 1)}' for n in sweep['study_hours'])
              + ' |',
              '|' + ' --- |' * (1 + len(sweep['study_hours'])),
              '| hours | ' + ' | '.join(f'{h:.2f}' for h in sweep['study_hours'].values())
              + ' |']
    lines.append('')
    for key, node in results['node'].items():
        if 'highest_rate_without_drops_hz' in node:
            lines.append(f'highest rate without drops, {_node_name(node)}: '
                         f'{node["highest_rate_without_drops_hz"]} Hz')
    return '\n'.join(lines)


def _node_name(node):
    """Return how the tables name a node run: the floor, or the monitor on its robot."""
    if node['kind'] == 'floor':
        return 'floor (no work)'
    return f'monitor, {node["wires"]} wires, {node["facets"]} facets'


def main():
    """Run the benchmark and write its results."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--smoke', action='store_true', help='a few seconds, for CI')
    parser.add_argument('--output', default=str(HERE / 'results.json'))
    arguments = parser.parse_args()
    results = {'machine': machine(), 'smoke': arguments.smoke,
               'sections': bench_sections(arguments.smoke),
               'per_pose': bench_per_pose(arguments.smoke),
               'lookahead': bench_lookahead(arguments.smoke),
               'startup': bench_startup(),
               'core_sharing': bench_core_sharing(arguments.smoke),
               'path_check': bench_path_check(arguments.smoke),
               'workspace': bench_workspace(arguments.smoke),
               'sweep': bench_sweep(arguments.smoke),
               'statuses': bench_statuses(arguments.smoke),
               'node': bench_node(arguments.smoke)}
    pathlib.Path(arguments.output).write_text(json.dumps(results, indent=1) + '\n')
    print(f'machine: {results["machine"]}')
    print(table(results))
    print(f'written to {arguments.output}')


if __name__ == '__main__':
    main()
