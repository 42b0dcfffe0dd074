"""
``make bench``: measured speed of the analysis and of the live node.

The same robots, seed and poses every run. Prints a table and writes it as JSON
(``bench/results.json``).

1. Section analysis (``analyse_section``: interference lines of all pairs, workspace section,
   cells) beside a sampling baseline on a grid (``sampling.py``), in the same run.
2. The per-pose work of the monitor's core (``Monitor.pose``: checks, lengths, distances,
   end-effector, crossing check, states) without ROS, against a 12-facet end-effector.
3. The node end to end with the real rclpy on loopback: poses published at fixed rates,
   latency from publish to receipt of ``~/min_margin``, drops, the node's CPU use, and the
   highest rate it sustains without a drop.

``--smoke`` runs a few seconds of each, for CI.
"""

import argparse
import dataclasses
import json
import math
import os
import pathlib
import platform
import subprocess
import sys
import tempfile
import time

from bench_robots import (box_frame_robot, pose_robots, section_robots, sphere_robot,
                          twelve_facet_box)
import numpy as np
from sampling import sampled_crossings

from wire_interference.analysis.evaluation import PoseEvaluator
from wire_interference.analysis.section import analyse_section, clip_piece
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion
from wire_interference.live.monitor import Monitor
from wire_interference.live.settings import MonitorSettings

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
                                     3 if smoke else 21))[0]
        step = 0.05 if smoke else 0.01
        start = time.perf_counter()
        sampled = sampled_crossings(robot, rotation, 0.0, analysis.extent, step)
        baseline = time.perf_counter() - start
        errors = _sampling_errors(analysis, sampled)
        rows.append({
            'wires': n, 'pairs': len(robot.pairs), 'exact_ms': 1e3 * exact,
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


def pose_path(count, seed=1):
    """Return ``count`` poses along a smooth path: C on a wavy loop, the platform turning."""
    rng = np.random.default_rng(seed)
    phase = rng.uniform(0.0, 2.0 * math.pi)
    t = np.linspace(0.0, 2.0 * math.pi, count)
    positions = np.column_stack([0.6 * np.cos(t + phase), 0.4 * np.sin(2 * t),
                                 0.3 * np.sin(3 * t)])
    quaternions = [matrix_to_quaternion(euler_zxz_to_matrix(10 * np.sin(s), 8 * np.cos(s), 0))
                   for s in t]
    return positions, quaternions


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
        times = []
        for k in range(count):
            now = 1.0 + 1e-3 * k
            start = time.perf_counter()
            monitor.pose('world', now, now, positions[k], quaternions[k])
            times.append(time.perf_counter() - start)
        median, p99 = median_and_p99(times[count // 10:])
        evaluator = PoseEvaluator(robot)

        def every_figure():
            return evaluator.evaluate(positions[0], np.eye(3)).pair_margins

        full = median_and_p99(timed(every_figure, 200 if smoke else 2000))[0]
        rows.append({'wires': n, 'pairs': len(robot.pairs),
                     'facets': len(robot.platform.facets), 'median_us': 1e6 * median,
                     'p99_us': 1e6 * p99, 'evaluation_with_translational_margins_us': 1e6 * full,
                     'wirex_per_pose_us': WIREX['per_pose_us'].get(n)})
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


def bench_node(smoke):
    """Run the node end to end: latency at fixed rates, drops, CPU, highest sustained rate."""
    results = {'box_frame_8_wires_12_facets': _node_runs(
        node_robot(box_frame_robot(twelve_facet_box())), (100.0,) if smoke else (100.0, 1000.0),
        () if smoke else (200.0, 500.0, 1000.0, 1500.0, 2000.0, 3000.0), smoke)}
    if not smoke:
        results['ring_16_wires_200_facets'] = _node_runs(
            node_robot(sphere_robot(16)), (1000.0,), (), smoke)
    return results


def _node_runs(robot, rates, ladder, smoke):
    """Start the node on ``robot``, run each rate, then climb ``ladder`` until a drop."""
    with tempfile.TemporaryDirectory() as folder:
        params = pathlib.Path(folder) / 'robot.yaml'
        _write_robot_file(params, robot)
        # The node runs as in production: without the field checks of the test runs.
        env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
                   ROS_DOMAIN_ID=str(1 + (os.getpid() + 50) % 100), ROS_PYTHON_CHECK_FIELDS='0')
        # Its output goes to a file: a pipe that nobody reads would stall it once full.
        log_path = pathlib.Path(folder) / 'node.log'
        with open(log_path, 'wb') as log:
            node = subprocess.Popen(
                [sys.executable, '-m', 'wire_interference.ros.node', '--ros-args', '--params-file',
                 str(params), '-p', 'max_stamp_skew:=0.0', '-p', 'pose_timeout:=10.0', '-p',
                 'diagnostic_period:=0.2'],
                env=dict(env, ROS_LOG_DIR=str(pathlib.Path(folder) / 'ros_log')),
                stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT)
        try:
            from node_client import NodeClient
            client = NodeClient(int(env['ROS_DOMAIN_ID']))
            try:
                runs = [dict(client.run(robot, RUN_START, RUN_ROTATION, rate,
                                        1.0 if smoke else 5.0, node.pid), rate_hz=rate)
                        for rate in rates]
                sustained = None
                for rate in ladder:
                    if client.run(robot, RUN_START, RUN_ROTATION, rate, 2.0,
                                  node.pid)['dropped'] > 0:
                        break
                    sustained = rate
            finally:
                client.close()
        except BaseException:
            print(f'the node, last lines:\n{log_path.read_text(errors="replace")[-4000:]}',
                  file=sys.stderr)
            raise
        finally:
            node.terminate()
            node.wait(timeout=10)
    return {'wires': robot.wire_count, 'facets': len(robot.platform.facets), 'runs': runs,
            'highest_rate_without_drops_hz': sustained}


def _write_robot_file(path, robot):
    platform_facets = [v for f in robot.platform.facets for v in (*f, -1)]
    lines = ['/**:', '  ros__parameters:',
             f'    anchors: {[float(v) for v in robot.anchors.ravel()]}',
             f'    attachments: {[float(v) for v in robot.attachments.ravel()]}',
             f'    min_wire_length: {float(robot.min_lengths[0])}',
             f'    max_wire_length: {float(robot.max_lengths[0])}',
             f'    platform_vertices: {[float(v) for v in robot.platform.vertices.ravel()]}',
             f'    platform_facets: {platform_facets}']
    path.write_text('\n'.join(lines) + '\n')


def machine():
    """Return a description of this machine."""
    model = next((line.split(':', 1)[1].strip() for line in
                  pathlib.Path('/proc/cpuinfo').read_text().splitlines()
                  if line.startswith('model name')), platform.processor())
    return {'cpu': model, 'cores': os.cpu_count(), 'python': platform.python_version(),
            'numpy': np.__version__}


def table(results):
    """Return the results as the README's markdown tables."""
    step = results['sections'][0]['baseline_step_m']
    lines = [f'| wires | pairs | exact (ms) | {100 * step:.0f} cm sampling (ms) | ratio '
             '| sampling max error (m) |',
             '| --- | --- | --- | --- | --- | --- |']
    for row in results['sections']:
        lines.append(f'| {row["wires"]} | {row["pairs"]} | {row["exact_ms"]:.2f} | '
                     f'{row["baseline_ms"]:.0f} | {row["ratio"]:.0f}x | '
                     f'{row["baseline_max_error_m"]:.4f} |')
    lines += ['', '| wires | facets | per pose median (us) | p99 (us) | evaluation with '
              'translational margins (us) | WireX per pose (us, quoted) |',
              '| --- | --- | --- | --- | --- | --- |']
    for row in results['per_pose']:
        wirex = row['wirex_per_pose_us']
        lines.append(f'| {row["wires"]} | {row["facets"]} | {row["median_us"]:.0f} | '
                     f'{row["p99_us"]:.0f} | '
                     f'{row["evaluation_with_translational_margins_us"]:.0f} | '
                     f'{"-" if wirex is None else wirex} |')
    lines += ['', '| robot | rate (Hz) | sent | dropped by the node | latency p50 (ms) '
              '| p99 (ms) | max (ms) | node CPU |', '|' + ' --- |' * 8]
    for node in results['node'].values():
        for run in node['runs']:
            lines.append(f'| {node["wires"]} wires, {node["facets"]} facets | '
                         f'{run["rate_hz"]:.0f} | {run["sent"]} | {run["dropped"]} | '
                         f'{run["latency_p50_ms"]:.2f} | {run["latency_p99_ms"]:.2f} | '
                         f'{run["latency_max_ms"]:.2f} | {100 * run["node_cpu"]:.0f}% |')
    box = results['node']['box_frame_8_wires_12_facets']
    lines.append(f'\nhighest rate without drops ({box["wires"]} wires): '
                 f'{box["highest_rate_without_drops_hz"]} Hz')
    return '\n'.join(lines)


def main():
    """Run the benchmark and write its results."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--smoke', action='store_true', help='a few seconds, for CI')
    parser.add_argument('--output', default=str(HERE / 'results.json'))
    arguments = parser.parse_args()
    results = {'machine': machine(), 'smoke': arguments.smoke,
               'sections': bench_sections(arguments.smoke),
               'per_pose': bench_per_pose(arguments.smoke),
               'node': bench_node(arguments.smoke)}
    pathlib.Path(arguments.output).write_text(json.dumps(results, indent=1) + '\n')
    print(f'machine: {results["machine"]}')
    print(table(results))
    print(f'written to {arguments.output}')


if __name__ == '__main__':
    main()
