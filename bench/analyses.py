"""
``make bench``, the analyses: sections beside sampling, path checks, workspaces, sweeps.

Sections beside a sampling baseline on a grid, in the same run; the path check of a
planned path; the certified 3-D workspace of the paper's robot; its total workspace over
orientation sets beside the tests' sampled estimate of the truth; the example design sweep
on a local Dask cluster.
"""

import dataclasses
import math
import pathlib
import sys
import tempfile
import time

from bench_robots import path_robot, section_robots
import numpy as np
from sampling import sampled_crossings
from timing import HERE, median_and_p99, timed

from wire_interference.analysis.evaluation import evaluate_into, PoseEvaluator
from wire_interference.analysis.octree import default_box
from wire_interference.analysis.orientation_sets import euler_box, tilt_cone
from wire_interference.analysis.parameter_file import (DEFAULT_NODE_NAME, load_parameter_file,
                                                       load_robot)
from wire_interference.analysis.path_check import check_path
from wire_interference.analysis.section import analyse_section, clip_piece
from wire_interference.analysis.total_workspace import analyse_total_workspace
from wire_interference.analysis.workspace import analyse_workspace
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion
from wire_interference.sweeps.engine import run_sweep
from wire_interference.sweeps.spec import load_sweep
from wire_interference.wires.interference_lines import pair_sections


ROTATION = euler_zxz_to_matrix(10.0, 20.0, 5.0)


#: The paper's robot is cut at the orientation of its Fig. 1 (at ROTATION no line meets it).
SECTION_ROTATIONS = {6: euler_zxz_to_matrix(70.0, 30.0, 0.0)}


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


def workspace_cases():
    """Yield (name, bodies, angles, robot) of each WORKSPACE_CASES case, its robot loaded."""
    for name, (bodies, angles) in WORKSPACE_CASES.items():
        robot = load_robot(HERE.parent / 'config' / 'merlet2004_6wire.yaml')
        yield name, bodies, angles, (robot if bodies else dataclasses.replace(
            robot, platform=None, obstacles=()))


def bench_workspace(smoke):
    """
    Time the certified 3-D workspace against a grid of the per-pose kernel at its resolution.

    The grid is what a user of the peers would do: one pose per box of the analysis' finest
    size over the same box. It is timed on GRID_SAMPLE poses of it and scaled.
    """
    rows = []
    for name, bodies, angles, robot in workspace_cases():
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
                     'cells': len(analysis.cells), 'fragments': len(analysis.fragments)})
    return rows


#: The orientation sets of issue 36 about each WORKSPACE_CASES orientation: (kind, spread
#: or tilt, yaw spread), degrees; and the oracle's grid steps per parameter for each.
SET_CASES = {'+-1 deg': ('euler', 1.0, 0.0, 5), '+-5 deg': ('euler', 5.0, 0.0, 7),
             'tilt 10, yaw +-5 deg': ('cone', 10.0, 5.0, 7)}


def bench_orientation_sets(smoke):
    """
    Time the total workspace of each set and put its bounds beside a sampled estimate.

    The estimate is the tests' oracle (``test/workspace_oracle.py``, no code shared with the
    analysis): the share of 20 000 draws of the default box free on a grid of the set, with
    its 99 % interval. ``ratio`` is the certified volume over the estimate.
    """
    sys.path.insert(0, str(HERE.parent / 'test'))
    import workspace_oracle
    rows = []
    for name, bodies, angles, robot in workspace_cases():
        centre = euler_zxz_to_matrix(*angles)
        for label, (kind, spread, yaw, steps) in SET_CASES.items():
            if kind == 'euler':
                orientations = euler_box(angles, (spread,) * 3)
                grid = workspace_oracle.euler_grid(angles, (spread,) * 3, 3 if smoke else steps)
            else:
                orientations = tilt_cone(centre, spread, yaw)
                grid = workspace_oracle.cone_grid(centre, spread, yaw, 3 if smoke else steps)
            started = time.perf_counter()
            analysis = analyse_total_workspace(robot, orientations,
                                               resolution=0.5 if smoke else None)
            seconds = time.perf_counter() - started
            lower, upper = default_box(robot, centre)
            started = time.perf_counter()
            estimate, low, high = workspace_oracle.estimate(
                robot, *grid, (*lower, *upper), 1000 if smoke else 20_000, bodies=bodies)
            volumes = analysis.volumes
            rows.append({'case': f'{name}, {label}', 'seconds': seconds,
                         'free': volumes['free'], 'free_upper': volumes['free_upper'],
                         'undecided': volumes['undecided'], 'estimate': estimate,
                         'estimate_low': low, 'estimate_high': high,
                         'estimate_seconds': time.perf_counter() - started,
                         'ratio': volumes['free'] / estimate if estimate > 0.0 else math.nan})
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
