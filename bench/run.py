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
5. The certified 3-D workspace of the paper's robot beside a grid of the per-pose kernel; its
   total workspace over three orientation sets beside a sampled estimate of the truth (the
   tests' oracle), in the same run.
6. The tension analysis at 6, 8 and 12 wires: the capacity margin beside pycapacity's
   ``hyper_plane_shift_method`` on the same matrices, and ``Monitor.pose`` with it on and off;
   CoGiRo's workspace of the three limits beside a sampled estimate of where it is held.
7. The example design sweep on a local Dask cluster of 1 and of 2 workers, the scheduler's
   cost per task, and what a 10 000-case study would take on more workers (projected).

``--smoke`` runs a few seconds of each, for CI.
"""

import argparse
import json
import pathlib

from analyses import (bench_orientation_sets, bench_path_check, bench_sections, bench_sweep,
                      bench_workspace)
from node_runs import bench_node
from per_pose import (bench_core_sharing, bench_lookahead, bench_per_pose, bench_startup,
                      bench_statuses)
from report import machine, table
from tensions import bench_tensions, bench_workspace_tensions
from timing import HERE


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
               'orientation_sets': bench_orientation_sets(arguments.smoke),
               'tensions': bench_tensions(arguments.smoke),
               'workspace_tensions': bench_workspace_tensions(arguments.smoke),
               'sweep': bench_sweep(arguments.smoke),
               'statuses': bench_statuses(arguments.smoke),
               'node': bench_node(arguments.smoke)}
    pathlib.Path(arguments.output).write_text(json.dumps(results, indent=1) + '\n')
    print(f'machine: {results["machine"]}')
    print(table(results))
    print(f'written to {arguments.output}')


if __name__ == '__main__':
    main()
