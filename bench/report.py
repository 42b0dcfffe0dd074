"""``make bench``'s tables: the figures of one run, side by side."""

import itertools
import os
import pathlib
import platform

import numba
import numpy as np
from per_pose import POSES_PER_LOOKAHEAD, STATUS_STREAMS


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
    lines += ['', '| tensions: wires | facet sets | capacity margin (us) | pycapacity (us) | '
              'ratio | largest difference (N) | Monitor.pose, tensions on (us) | off (us) |',
              '|' + ' --- |' * 8]
    for row in results['tensions']:
        deferred = ' (deferred)' if row['deferred'] else ''
        lines.append(f'| {row["wires"]} | {row["facet_sets"]} | {row["margin_us"]:.1f} | '
                     f'{row["pycapacity_us"]:.0f} | {row["speed_up"]:.0f}x | '
                     f'{row["largest_difference_n"]:.1e} | {row["monitor_on_us"]:.1f}'
                     f'{deferred} | {row["monitor_off_us"]:.1f} |')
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
    lines += ['', '| node | rate (Hz) | sent | sent late | dropped by the node '
              '| of those it had a period for (%) | beyond the floor (points) '
              '| latency p50 (ms) | p99 (ms) | max (ms) | node CPU | idle CPU |',
              '|' + ' --- |' * 12]
    sections = results['node'].get('section_markers')
    runs = [(_node_name(key, node), dict(run, idle_cpu=node.get('idle_cpu')))
            for key, node in results['node'].items() if 'runs' in node for run in node['runs']]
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
        beyond, idle = run.get('beyond_floor_points'), run.get('idle_cpu')
        lines.append(f'| {name} | {run["rate_hz"]:.0f} | {run["sent"]:.0f} | '
                     f'{run["sent_late"]:.0f} | {run["dropped"]:.0f} | '
                     f'{run["spaced_dropped_percent"]:.1f} | '
                     f'{"" if beyond is None else f"{beyond:+.1f}"} | '
                     f'{run["latency_p50_ms"]:.2f} | {run["latency_p99_ms"]:.2f} | '
                     f'{run["latency_max_ms"]:.2f} | {100 * run["node_cpu"]:.0f}% | '
                     f'{"" if idle is None else f"{100 * idle:.1f}%"} |')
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
              '| cells / fragments |',
              '|' + ' --- |' * 10]
    for row in results['workspace']:
        lines.append(f'| {row["case"]} | {row["resolution"]:.3g} | {row["boxes"]} | '
                     f'{row["seconds"]:.2f} | {row["grid_poses"]} | '
                     f'{row["grid_per_pose_us"]:.2f} | {row["grid_seconds"]:.1f} | '
                     f'{row["ratio"]:.0f}x | {100 * row["undecided_share"]:.2f}% | '
                     f'{row["cells"]} / {row["fragments"]} |')
    lines += ['', '| total workspace of a set | certified (s) | proved free | upper bound '
              '| undecided | sampled estimate (99 % interval) | sampling (s) '
              '| proved / estimate |', '|' + ' --- |' * 8]
    for row in results['orientation_sets']:
        lines.append(f'| {row["case"]} | {row["seconds"]:.1f} | {row["free"]:.2f} | '
                     f'{row["free_upper"]:.2f} | {row["undecided"]:.2f} | '
                     f'{row["estimate"]:.2f} ({row["estimate_low"]:.2f} to '
                     f'{row["estimate_high"]:.2f}) | {row["estimate_seconds"]:.1f} | '
                     f'{100 * row["ratio"]:.0f}% |')
    lines += ['', "| CoGiRo's box, three limits | resolution | certified (s) | boxes "
              '| proved free | upper bound | proved not held | sampled estimate of held '
              '| proved / estimate | box proof / pose margin (us) |', '|' + ' --- |' * 10]
    for row in results['workspace_tensions']:
        lines.append(f'| {row["payload_kg"]:.0f} kg payload | {row["resolution"]:g} | '
                     f'{row["seconds"]:.1f} | {row["boxes"]} | {row["free"]:.1f} | '
                     f'{row["free_upper"]:.1f} | {row["not_held"]:.1f} | '
                     f'{row["estimate"]:.1f} | {100 * row["ratio"]:.0f}% | '
                     f'{row["box_us"]:.1f} / {row["margin_us"]:.1f} |')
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
            lines.append(f'highest rate without drops, {_node_name(key, node)}: '
                         f'{node["highest_rate_without_drops_hz"]} Hz')
    return '\n'.join(lines)


def _node_name(key, node):
    """Return how the tables name a node run: the floor, or the monitor on its robot."""
    if node['kind'] == 'floor':
        return 'floor (no work)'
    if key.startswith('cogiro'):
        return (f'monitor, CoGiRo, {node["wires"]} wires, tensions '
                f'{key.rsplit("_", 1)[1]}')
    return f'monitor, {node["wires"]} wires, {node["facets"]} facets'
