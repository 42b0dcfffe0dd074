"""
``make bench``, the per-pose work of the monitor without ROS, and its start-up.

``Monitor.pose``, the look-ahead, what the statuses cost the executor's thread, the kernels'
start-up (compiled on an empty cache, then loaded), one CPU beside a busy one.
"""

import math
import os
import subprocess
import sys
import tempfile
import time

from bench_robots import pose_path, pose_robots, ring_robot, sphere_robot, twelve_facet_box
import numpy as np
from timing import HERE, median_and_p99, timed

from wire_interference.analysis.evaluation import PoseEvaluator
from wire_interference.live.monitor import Monitor
from wire_interference.live.publication import StatusPublication
from wire_interference.live.settings import MonitorSettings
from wire_interference.live.statuses import monitor_statuses
from wire_interference.ros.messages import diagnostic_bytes


#: Reference figures of a C++ peer (WireX) on this machine class, quoted by the benchmark
#: issue: all-pairs wedges at one orientation and the per-pose check, in microseconds.
WIREX = {'wedges_us': {6: 1.2, 8: 1.6, 12: 4.1, 16: 5.8},
         'per_pose_us': {6: 3.7, 8: 6.2, 12: 15.0, 16: 27.0}}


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
