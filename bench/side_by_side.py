"""
``make bench-against REV=<revision>``: this copy beside another revision, side by side.

The revision's package is exported (``git archive``) to a temporary folder; each round runs
one process per copy, in turn, so that both meet the same state of a noisy machine. A process
builds the per-pose benchmark's robots (``bench_robots``, built by its copy's package), warms
its monitors up, and times each of 10 000 poses of ``bench_robots.pose_path``; its figure
for a robot is the smallest median of a block of 1000 poses, the rest being the machine's
interruptions. Then the analyses on the paper's robot, each once to compile its kernels (that
first run's time is given apart for the workspaces) and then timed, the best of three: a path
check, the two workspace runs of ``make demo`` (their undecided share of the length-feasible
volume beside them) and the total workspace.
The table gives the median over the rounds of each copy's figures and their ratio.
"""

import argparse
import json
import pathlib
import subprocess
import sys
import tempfile
import time

HERE = pathlib.Path(__file__).resolve().parent
#: The revision of the figures that issue 20 asked to halve.
BASELINE = '71bb45f'


def robots():
    """Return (label, robot) of the per-pose benchmark, and the 200-facet sphere's."""
    from bench_robots import pose_robots, sphere_robot
    return ([(f'{n} wires, 12 facets', robot) for n, robot in pose_robots().items()]
            + [('16 wires, 200 facets', sphere_robot(16))])


def measure(poses):
    """Time ``Monitor.pose`` of the copy first on the path; return {label: us}."""
    import numpy as np
    from bench_robots import pose_path
    from wire_interference.live.monitor import Monitor
    from wire_interference.live.settings import MonitorSettings
    positions, quaternions = pose_path(poses)
    positions = [tuple(float(v) for v in p) for p in positions]
    quaternions = [tuple(float(v) for v in q) for q in quaternions]
    figures = {}
    for label, robot in robots():
        monitor = Monitor(robot, MonitorSettings(max_stamp_skew=0.0))
        monitor.warm_up()
        times = np.empty(poses)
        for k in range(poses):
            now = 1.0 + 1e-3 * k
            start = time.perf_counter()
            monitor.pose('world', now, now, positions[k], quaternions[k])
            times[k] = time.perf_counter() - start
        blocks = times[:poses - poses % 1000].reshape(-1, 1000)
        figures[label] = 1e6 * float(np.median(blocks, axis=1).min())
    figures.update(analyses())
    return figures


def analyses():
    """Time the analyses of the copy first on the path; return {label: ms}."""
    import dataclasses
    import numpy as np
    from wire_interference.analysis.orientation_sets import euler_box
    from wire_interference.analysis.parameter_file import load_robot
    from wire_interference.analysis.path_check import check_path
    from wire_interference.analysis.total_workspace import analyse_total_workspace
    from wire_interference.analysis.workspace import analyse_workspace
    from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion
    robot = load_robot(HERE.parent / 'config' / 'merlet2004_6wire.yaml')
    wires = dataclasses.replace(robot, platform=None)
    rotation = euler_zxz_to_matrix(70.0, 30.0, 0.0)
    path = np.array([[-1.0, 0.5, 0.0], [1.0, -0.5, 0.5], [0.5, 1.0, -0.5]])
    quaternions = np.tile(matrix_to_quaternion(rotation), (3, 1))
    runs = {
        'path check, 2 segments, wires (ms)': lambda: check_path(wires, path, quaternions),
        'workspace, wires, Fig. 1 (ms)': lambda: analyse_workspace(wires, rotation),
        'workspace, plate, psi 20 (ms)': lambda: analyse_workspace(
            robot, euler_zxz_to_matrix(20.0, 30.0, 0.0)),
        'total workspace, wires, +-1 deg (ms)': lambda: analyse_total_workspace(
            wires, euler_box((70.0, 30.0, 0.0), (1.0, 1.0, 1.0))),
    }
    figures = {}
    for label, run in runs.items():
        times = []
        for _ in range(4):
            start = time.perf_counter()
            result = run()
            times.append(time.perf_counter() - start)
        figures[label] = 1e3 * min(times[1:])
        if label.startswith('workspace'):
            name = label.removesuffix(' (ms)')
            figures[f'{name}, first run (ms)'] = 1e3 * times[0]
            volumes = result.volumes
            figures[f'{name}, undecided (% of length-feasible)'] = (
                100.0 * volumes['undecided'] / volumes['length_feasible_upper'])
    return figures


def run_copy(root, poses):
    """Return ``measure``'s figures for the package in ``root``, in a process of its own."""
    code = (f'import sys; sys.path[:0] = [{str(root)!r}, {str(HERE)!r}]; import json, '
            f'side_by_side; print(json.dumps(side_by_side.measure({poses})))')
    result = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                            check=True, cwd=HERE)
    return json.loads(result.stdout.splitlines()[-1])


def main():
    """Export the revision, alternate the two copies, print the table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('revision', nargs='?', default=BASELINE)
    parser.add_argument('--rounds', type=int, default=2)
    parser.add_argument('--poses', type=int, default=10_000)
    options = parser.parse_args()
    import numpy as np
    with tempfile.TemporaryDirectory(prefix='side-by-side-') as folder:
        archive = subprocess.run(['git', 'archive', options.revision, 'wire_interference'],
                                 capture_output=True, check=True, cwd=HERE.parent).stdout
        subprocess.run(['tar', '-x', '-C', folder], input=archive, check=True)
        figures = {options.revision: [], 'this copy': []}
        for round_ in range(options.rounds):
            for name, root in ((options.revision, folder), ('this copy', HERE.parent)):
                figures[name].append(run_copy(root, options.poses))
                print(f'round {round_ + 1} of {options.rounds}: {name} measured',
                      file=sys.stderr)
    print(f'| Monitor.pose (us) and analyses (ms), median of {options.rounds} rounds '
          f'| {options.revision} | this copy | ratio |')
    print('| --- | --- | --- | --- |')
    for label in figures['this copy'][0]:
        before, now = (float(np.median([run[label] for run in figures[name]]))
                       for name in (options.revision, 'this copy'))
        print(f'| {label} | {before:.4g} | {now:.4g} | {now / before:.2f} |')


if __name__ == '__main__':
    main()
