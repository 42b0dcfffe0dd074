"""
Reliability of the node: random geometry updates, start-up refusals, file access, faults.

The updates run in-process against a real rclpy node (its parameter callbacks are what a
remote ``set_parameters`` reaches); the oracle is the core's own validation of the merged
parameters, and the check is that the node applied exactly what it validates, whole, or
nothing at all.
"""

import builtins
import io
import math
import os
import subprocess
import sys
import time

from conftest import PROCESS_TIMEOUT, ROS_DOMAIN_ID
from hypothesis import settings, strategies as st
from hypothesis.stateful import invariant, rule, RuleBasedStateMachine
import numpy as np
from pose_messages import pose_message
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from robots import PAPER_FILE
from updates import random_update

from wire_interference.analysis.parameters import GEOMETRY_PARAMETERS, robot_from_parameters
from wire_interference.errors import InputError
from wire_interference.geometry.jit import CACHE_DIRECTORY
from wire_interference.live.settings import MONITOR_PARAMETERS, monitor_settings_from_parameters
from wire_interference.ros import parameters as ros_parameters
from wire_interference.ros.node import InterferenceMonitor

pytestmark = pytest.mark.ros

PARAMETER_NAMES = tuple(spec.name for spec in GEOMETRY_PARAMETERS + MONITOR_PARAMETERS)
#: Reasons of the refusals that rclpy's descriptors make before the node's validation.
RCLPY_REFUSALS = ('Trying to set a read-only parameter', 'Parameter ')


def start_node(arguments=()):
    """Return (context, node) for the paper's robot file plus ``arguments`` (-p name:=value)."""
    context = rclpy.Context()
    args = ['--ros-args', '--params-file', str(PAPER_FILE)]
    for argument in arguments:
        args += ['-p', argument]
    rclpy.init(args=args, context=context, domain_id=ROS_DOMAIN_ID)
    try:
        return context, InterferenceMonitor(context=context)
    except BaseException:
        rclpy.try_shutdown(context=context)
        raise


def stop_node(context, node):
    """Destroy the node and shut its context down."""
    node.destroy_node()
    rclpy.try_shutdown(context=context)


def pose_now(frame, position=(0.0, 0.0, 0.0)):
    """Return a PoseStamped at ``position``, identity orientation, stamped with the wall clock."""
    return pose_message(rclpy.clock.Clock().now().to_msg(), frame, position)


def same_body(a, b):
    """Whether two polyhedra (or None) have the same vertices and facets."""
    if a is None or b is None:
        return a is b
    return np.array_equal(a.vertices, b.vertices) and a.facets == b.facets


def same_robot(a, b):
    """Whether two robots describe the same geometry, field by field."""
    return (np.array_equal(a.anchors, b.anchors) and np.array_equal(a.attachments, b.attachments)
            and np.array_equal(a.min_lengths, b.min_lengths)
            and np.array_equal(a.max_lengths, b.max_lengths) and a.wire_names == b.wire_names
            and a.wire_diameter == b.wire_diameter and a.frame_id == b.frame_id
            and same_body(a.platform, b.platform)
            and [o.name for o in a.obstacles] == [o.name for o in b.obstacles]
            and all(same_body(p.body, q.body) for p, q in zip(a.obstacles, b.obstacles)))


def same_values(a, b):
    """Whether two parameter dictionaries are equal, NaN equal to NaN."""
    return a.keys() == b.keys() and all(_same_value(a[k], b[k]) for k in a)


def _same_value(a, b):
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same_value(x, y) for x, y in zip(a, b))
    return type(a) is type(b) and a == b


#: The parameters a remote update may never change.
READ_ONLY = {spec.name for spec in GEOMETRY_PARAMETERS + MONITOR_PARAMETERS if spec.read_only}


def expected_outcome(values, update):
    """Return (robot, settings) the core validates for ``values`` updated, or the error."""
    candidate = dict(values, **dict(update))
    if any(name in READ_ONLY for name, _ in update):
        return 'read-only'
    try:
        return robot_from_parameters(candidate), monitor_settings_from_parameters(candidate)
    except InputError as error:
        return error


class RandomUpdates(RuleBasedStateMachine):
    """Random updates and poses against one node; after each, new valid geometry or old."""

    def __init__(self):
        super().__init__()
        self.context, self.node = start_node()
        self.refused = 0

    def teardown(self):
        stop_node(self.context, self.node)

    @rule(rng=st.randoms(use_true_random=False), atomically=st.booleans())
    def update(self, rng, atomically):
        node, monitor = self.node, self.node.monitor
        before = ros_parameters.values(node)
        update = random_update(rng, before)
        expected = expected_outcome(before, update)
        parameters = [Parameter(name, value=value) for name, value in update]
        if len(parameters) == 1 and not atomically:
            [result] = node.set_parameters(parameters)
        else:
            result = node.set_parameters_atomically(parameters)
        if isinstance(expected, tuple):
            assert result.successful, f'{update} was valid but refused: {result.reason}'
            robot, settings = expected
            assert same_robot(node.monitor.robot, robot)
            assert node.monitor.settings == settings
            after = ros_parameters.values(node)
            assert all(_same_value(after[name], value) for name, value in update)
        else:
            assert not result.successful, f'{update} was invalid ({expected}) but accepted'
            assert node.monitor is monitor, 'a refused update replaced the monitor'
            assert same_values(ros_parameters.values(node), before)
            self.refused += 1
            assert node.monitor.counters.last_update_rejection == result.reason
            if result.reason.startswith(RCLPY_REFUSALS):
                assert any(f' {name}' in result.reason for name, _ in update), result.reason
            else:
                named = result.reason.split(':')[0]
                assert named in PARAMETER_NAMES or named.startswith('obstacles.'), result.reason
                if len(update) == 1:
                    assert result.reason == str(expected)

    @rule(x=st.floats(-0.5, 0.5), y=st.floats(-0.5, 0.5), z=st.floats(-0.5, 0.5))
    def pose(self, x, y, z):
        counters = self.node.monitor.counters
        accepted = counters.accepted
        start = time.monotonic()
        self.node.on_pose(pose_now(self.node.monitor.robot.frame_id, (x, y, z)))
        took = time.monotonic() - start  # the stamp and the node's clock are this close
        skew = self.node.monitor.settings.max_stamp_skew
        if skew == 0.0 or took < skew:
            assert counters.accepted == accepted + 1, counters.last_rejection
        else:  # a call longer than the skew (a short one, a busy machine): maybe too late
            assert counters.accepted == accepted + 1 or counters.last_rejection.startswith(
                'stamp: '), counters.last_rejection

    @invariant()
    def nothing_failed_and_every_refusal_is_counted(self):
        counters = self.node.monitor.counters
        assert counters.errors == 0, counters.last_error
        assert counters.updates_rejected == self.refused


RandomUpdates.TestCase.settings = settings(
    max_examples=int(os.environ.get('WIRE_INTERFERENCE_UPDATE_RUNS', '100')),
    stateful_step_count=50, deadline=None)
TestRandomUpdates = pytest.mark.slow(RandomUpdates.TestCase)


@pytest.mark.parametrize('argument, reason', [
    ('anchors:=[0.0, 0.0, 1.0]', 'anchors: 1 wire given, at least 2 are needed'),
    ('wire_diameter:=1', 'wire_diameter: expected a double, got the integer 1 (write 1.0)'),
    ('min_wire_length:=9.0', "min_wire_length: 9 for wire '1' exceeds max_wire_length 5"),
    ('platform_facets:=[0, 1, 2, -1]', 'platform_facets: 1 facets cannot close a body'),
    ('warning_distance:=-1.0', 'warning_distance: out of the range [0, 1.79769e+308]'),
    ("frame_id:=''", 'frame_id: must be a non-empty string'),
    ('wire_names:=[a, b, c, d, e, f/g]', "wire_names: 'f/g' is not a wire name"),
])
def test_an_invalid_start_up_parameter_is_refused_with_its_reason(argument, reason):
    with pytest.raises(InputError) as raised:
        start_node([argument])
    assert str(raised.value).startswith(reason)


def test_a_start_up_mesh_of_a_million_facets_exits_with_the_reason(tmp_path):
    path = tmp_path / 'huge.yaml'
    facets = ', '.join(['0, 1, 2, -1'] * 250_000)
    path.write_text(PAPER_FILE.read_text().replace(
        'platform_facets: [', f'platform_facets: [{facets}, ', 1))
    result = subprocess.run(
        [sys.executable, '-m', 'wire_interference.ros.process', '--ros-args', '--params-file',
         str(path)], capture_output=True, text=True, timeout=PROCESS_TIMEOUT)
    assert result.returncode == 2
    assert ('platform_facets: 1000044 values in ' in result.stderr
            and 'more than the 12288 any parameter accepts' in result.stderr)
    assert 'Traceback' not in result.stderr


def test_no_parameter_makes_the_node_read_or_write_a_file(monkeypatch, tmp_path):
    opened = []

    def spy(original):
        def opener(path, *args, **kwargs):
            opened.append((str(path), args[0] if args else kwargs.get('mode', kwargs.get(
                'flags', 'r'))))
            return original(path, *args, **kwargs)
        return opener

    target = str(tmp_path / 'written')
    monkeypatch.setattr(builtins, 'open', spy(builtins.open))
    monkeypatch.setattr(io, 'open', spy(io.open))
    monkeypatch.setattr(os, 'open', spy(os.open))
    context, node = start_node([f'hardware_id:={target}', f'frame_id:={target}'])
    try:
        for name, value in (('wire_names', [target] + [f'{target}{k}' for k in range(5)]),
                            ('hardware_id', '/etc/passwd'), ('frame_id', '../../x'),
                            ('obstacle_names', ['etc'])):
            node.set_parameters_atomically([Parameter(name, value=value)])
        node.on_pose(pose_now(node.monitor.robot.frame_id))
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        deadline = time.monotonic() + 1.2  # the marker and diagnostics timers run meanwhile
        while time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        executor.shutdown()
        helpers = {str(helper.pid()) for helper in (node._offload, node._paths, node._printer)}
    finally:
        stop_node(context, node)
    assert not os.path.exists(target)
    # Only rclpy's own package files are read (rosidl's grammar, on first use); an open of
    # a number is of a file descriptor, the pipe to the node's drawing process; the node
    # reads its own autogroup's nice value and sets its helpers' (``ros.offload``); numba
    # loads (or files) the kernels in the package's cache, a folder no parameter names (this
    # test alone is the first in its process to run them).
    autogroups = {(f'/proc/{os.getpid()}/autogroup', False)} | {
        (f'/proc/{pid}/autogroup', True) for pid in helpers}
    cache = None if CACHE_DIRECTORY is None else os.path.join(str(CACHE_DIRECTORY), '')
    unexpected = [(path, mode) for path, mode in opened
                  if not (path.startswith(sys.prefix) and not _writes(mode)) and not
                  path.isdigit() and (path, _writes(mode)) not in autogroups
                  and not (cache is not None and path.startswith(cache))]
    assert not unexpected


def _writes(mode):
    if isinstance(mode, int):
        return bool(mode & (os.O_WRONLY | os.O_RDWR | os.O_CREAT | os.O_APPEND))
    return any(flag in mode for flag in 'wax+')
