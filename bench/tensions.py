"""
``make bench``, the tension analysis: the capacity margin beside pycapacity, and per pose.

For 6, 8, 10 and 12 wires (the paper's robot, CoGiRo, and CoGiRo with two and four more
wires from the floor) on the same poses: the capacity margin alone (``tensions.capacity``, one
compiled call, a distribution included) beside pycapacity's ``hyper_plane_shift_method`` (the
H-representation of the available wrench set, from which the margin is one product) on the
same structure matrices, with the largest difference of the two margins; and ``Monitor.pose``
with the tension analysis on and off. From 10 wires on the monitor defers the tensions: a
pose is then judged on the newest computed for an earlier pose (here: the first, until they
are older than ``pose_timeout``), which the worker's computation, the margin's time, keeps
fresh.

And the 3-D workspace of the three limits in CoGiRo's box (``workspace``), beside a sampled
estimate of where its wires hold it (the kernel's margin at random positions): the certified
free volume over the estimate, and what a box's proof costs beside a pose's margin.
"""

import dataclasses
import time

from bench_robots import paper_robot, pose_path
import numpy as np
from pycapacity.algorithms import hyper_plane_shift_method
from robots import cogiro_with_floor_wires
from timing import HERE, median_and_p99

from wire_interference.analysis.parameter_file import load_robot
from wire_interference.analysis.workspace import analyse_workspace
from wire_interference.geometry.rotation import quaternion_to_matrix
from wire_interference.live.monitor import Monitor
from wire_interference.live.settings import MonitorSettings
from wire_interference.tensions.capacity import (capacity_of, CapacityEvaluator, MARGIN,
                                                 output_size, tensions_on_box)
from wire_interference.tensions.statics import make_statics

#: The load of the paper's robot (CoGiRo has its own): kg, N.
MASS, LIMITS = 10.0, (10.0, 1000.0)
#: CoGiRo's box of positions (its file's comment), and the workspace's resolutions there.
FRAME = (-7.0, -5.0, 0.0, 7.0, 5.0, 5.0)
RESOLUTIONS = (0.25, 0.12)


def tension_robots():
    """Return the robots of the tension benchmark, by wire count, with a load and limits."""
    robots = {6: dataclasses.replace(paper_robot(), statics=make_statics(6, MASS, LIMITS)),
              8: load_robot(HERE.parent / 'config' / 'cogiro.yaml')}
    robots.update((8 + count, cogiro_with_floor_wires(count)) for count in (2, 4))
    return robots


def bench_tensions(smoke):
    """Median per pose of the margin, pycapacity's, and Monitor.pose with tensions on, off."""
    count = 50 if smoke else 400
    rows = []
    for n, robot in tension_robots().items():
        positions, quaternions = pose_path(count)
        if n >= 8:  # CoGiRo's box: positions up to 7 m across, C from 0 to 5 m high
            positions = positions * np.array([4.0, 3.0, 1.0]) + np.array([0.0, 0.0, 2.0])
        rotations = [quaternion_to_matrix(q) for q in quaternions]
        evaluator = CapacityEvaluator.of_robot(robot)
        statics = robot.statics
        ours, theirs, differences = [], [], []
        out = np.zeros(output_size(n))
        for position, rotation in zip(positions, rotations):
            start = time.perf_counter()
            evaluator.evaluate_into(position, rotation, out)
            ours.append(time.perf_counter() - start)
            capacity = capacity_of(out)
            matrix = evaluator.structure_matrix(position, rotation)
            if matrix is None:
                continue
            weight = statics.mass * statics.gravity
            required = -np.concatenate([weight, np.cross(rotation @ statics.centre_of_mass,
                                                         weight)])
            start = time.perf_counter()
            h, d = hyper_plane_shift_method(matrix, statics.min_tensions, statics.max_tensions)
            margin = float(np.min(np.asarray(d).ravel() - np.asarray(h) @ required))
            theirs.append(time.perf_counter() - start)
            if np.isfinite(capacity.margin):
                differences.append(abs(margin - capacity.margin))
        row = {'wires': n, 'facet_sets': len(evaluator.facet_sets),
               'margin_us': 1e6 * median_and_p99(ours[count // 10:])[0],
               'pycapacity_us': 1e6 * median_and_p99(theirs)[0],
               'largest_difference_n': max(differences, default=0.0)}
        row['speed_up'] = row['pycapacity_us'] / row['margin_us']
        row['deferred'] = Monitor(robot).tensions_deferred
        row.update(_monitor_us(robot, positions, quaternions, 10 * count))
        rows.append(row)
    return rows


def _monitor_us(robot, positions, quaternions, count):
    """Return the median of Monitor.pose with the tension analysis on and off (us)."""
    off = dataclasses.replace(robot, statics=None)
    figures = {}
    for name, monitored in (('monitor_on_us', robot), ('monitor_off_us', off)):
        monitor = Monitor(monitored, MonitorSettings(max_stamp_skew=0.0))
        monitor.warm_up()
        times = []
        for k in range(count):
            now = 1.0 + 1e-3 * k
            at = k % len(positions)
            start = time.perf_counter()
            monitor.pose('world', now, now, positions[at], quaternions[at])
            times.append(time.perf_counter() - start)
        figures[name] = 1e6 * median_and_p99(times[count // 10:])[0]
    return figures


def bench_workspace_tensions(smoke):
    """Time CoGiRo's workspace of the three limits, empty and with 300 kg, beside an estimate."""
    robot = load_robot(HERE.parent / 'config' / 'cogiro.yaml')
    rng = np.random.default_rng(3)
    points = rng.uniform(FRAME[:3], FRAME[3:], size=(500 if smoke else 20000, 3))
    box = float(np.prod(np.subtract(FRAME[3:], FRAME[:3])))
    analyse_workspace(robot, np.eye(3), FRAME, 2.0)  # the kernels loaded, not timed
    rows = []
    for payload in (0.0, 300.0):
        loaded = dataclasses.replace(robot, statics=dataclasses.replace(
            robot.statics, mass=robot.statics.mass + payload))
        evaluator = CapacityEvaluator.of_robot(loaded)
        out = np.zeros(output_size(8))
        half = np.full(3, 0.05)
        tensions_on_box(evaluator.floats, evaluator.ints, 0, points[0], half, np.eye(3), out)
        start = time.perf_counter()
        held = []
        for point in points:
            evaluator.evaluate_into(point, np.eye(3), out)
            held.append(out[MARGIN] >= 0.0)
        margin_us = 1e6 * (time.perf_counter() - start) / len(points)
        start = time.perf_counter()
        for point in points:
            tensions_on_box(evaluator.floats, evaluator.ints, 0, point, half, np.eye(3), out)
        box_us = 1e6 * (time.perf_counter() - start) / len(points)
        share = float(np.mean(held))
        for resolution in RESOLUTIONS[:1] if smoke else RESOLUTIONS:
            analysis = analyse_workspace(loaded, np.eye(3), FRAME, resolution)
            volumes = analysis.volumes
            rows.append({'payload_kg': payload, 'resolution': resolution,
                         'seconds': analysis.seconds, 'boxes': len(analysis.leaves['class']),
                         'free': volumes['free'], 'free_upper': volumes['free_upper'],
                         'not_held': volumes['tensions'], 'estimate': share * box,
                         'ratio': volumes['free'] / (share * box), 'margin_us': margin_us,
                         'box_us': box_us})
    return rows
