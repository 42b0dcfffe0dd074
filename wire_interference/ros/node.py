"""
``interference_monitor``: the live rclpy node beside a wire robot's controller.

Thin by design: it turns ROS parameters into a ``WireRobot`` and ``MonitorSettings``, pose
messages into ``Monitor.pose`` calls, and the results into messages. Interface (README):
subscribes ``pose``, ``twist`` and ``~/check_path``; publishes ``/diagnostics``,
``~/interference``, ``~/min_margin``, ``~/time_to_interference``, ``~/safe``, ``~/markers``,
``~/section_markers``, ``~/path_report`` and ``~/path_markers``, and with the tension
analysis on ``~/capacity_margin`` and ``~/tensions``; serves ``~/reset``.
Its process (start-up, signals): ``ros.process``.
"""

import collections
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, TwistStamped
from nav_msgs.msg import Path
from rcl_interfaces.msg import SetParametersResult
from rclpy.duration import Duration
from rclpy.event_handler import PublisherEventCallbacks
from rclpy.node import Node
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile,
                       ReliabilityPolicy)
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Float64
from std_srvs.srv import Trigger
from visualization_msgs.msg import MarkerArray

from wire_interference.analysis.parameter_file import DEFAULT_NODE_NAME
from wire_interference.analysis.parameters import robot_from_parameters
from wire_interference.errors import InputError
from wire_interference.geometry.jit import kernels_note
from wire_interference.live.log_throttle import LogThrottle
from wire_interference.live.monitor import Monitor
from wire_interference.live.publication import StatusPublication
from wire_interference.live.scene import (pose_scene, section_due, section_outdated,
                                          SectionKey)
from wire_interference.live.settings import monitor_settings_from_parameters, SAFE_DEADLINE
from wire_interference.live.step import ESCALATION
from wire_interference.live.updates import checked_update
from wire_interference.ros import messages as ros_messages, parameters as ros_parameters
from wire_interference.ros.demand_timer import DemandTimer
from wire_interference.ros.drawing import Drawing
from wire_interference.ros.offload import Offload
from wire_interference.ros.path_report import PathChecker
from wire_interference.ros.status_printer import StatusPrinter
from wire_interference.ros.worker import Worker

#: Period (s) of the watchdog that turns statuses STALE and publishes level changes.
WATCHDOG_PERIOD = 0.05
#: Publishers' QoS events: none (``InterferenceMonitor._output``).
NO_QOS_EVENTS = PublisherEventCallbacks(use_default_callbacks=False)
#: The most paths that wait for their check (each is answered, in order); beyond, refused.
MAX_WAITING_PATHS = 10
#: How much lower than the node's the status process's priority is (``nice`` steps): below
#: the node, yet not idle, so that the full statuses go out when every core is busy.
STATUS_NICENESS = 5


def safe_qos(period):
    """
    Return the QoS of ``~/safe`` for a heartbeat every ``period`` seconds.

    RELIABLE, depth 1; deadline and liveliness lease (AUTOMATIC) SAFE_DEADLINE periods. A
    consumer subscribes with the same profile to get the deadline-missed event.
    """
    lease = Duration(seconds=SAFE_DEADLINE * period)
    return QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                      reliability=ReliabilityPolicy.RELIABLE, deadline=lease,
                      liveliness=LivelinessPolicy.AUTOMATIC, liveliness_lease_duration=lease)


class InterferenceMonitor(Node):
    """The monitor node; construction raises InputError for an invalid robot description."""

    def __init__(self, **node_options):
        super().__init__(DEFAULT_NODE_NAME, allow_undeclared_parameters=True, **node_options)
        self._log_throttle = LogThrottle()
        ros_parameters.declare(self)
        values = ros_parameters.values(self)
        settings = monitor_settings_from_parameters(values)
        # Statuses are named for this node, namespace included: two monitors never mix.
        self.monitor = Monitor(robot_from_parameters(values), settings,
                               self.get_fully_qualified_name().lstrip('/'))
        # The full status arrays come from a process a few steps below the node but not idle,
        # started first: its imports overlap the node's warm-up.
        self._printer = Offload(StatusPrinter, 'wire_interference statuses', STATUS_NICENESS)
        self._printer.start()
        try:
            # Compile, or load from the cache, every kernel before the first pose can arrive.
            self.get_logger().info(kernels_note())
            self.monitor.warm_up()
            # The status process loads its kernels from the cache just filled, before the
            # first pose too: a pose stream that takes every core from its start would hold
            # them back, and the diagnostics with them.
            self._printer.call_for(self.monitor.robot, 'warm_up')
        except BaseException:  # a failed start-up (or a stop signal) leaves no process behind
            self._printer.close()
            raise
        self._pending = None
        self._section_key = None
        self._pose_dirty = False
        self._offload = Offload(Drawing, 'wire_interference markers')
        self._offload.start()
        self._worker = Worker('markers', lambda: not self.context.ok())
        # Path checks take their own process and thread: a long one delays no marker.
        self._paths = Offload(PathChecker, 'wire_interference paths')
        self._path_worker = Worker('paths', lambda: not self.context.ok())
        self._status_worker = Worker('statuses', lambda: not self.context.ok())
        # The look-ahead's path checks, in a thread of their own (their kernels release the
        # interpreter lock): no pose waits for one.
        self._lookahead_worker = Worker('lookahead', lambda: not self.context.ok())
        # Deferred tensions (a robot with many wires) likewise.
        self._tension_worker = Worker('tensions', lambda: not self.context.ok())
        self._printed = collections.deque()  # (snapshot, bytes or None) built
        self._publication = StatusPublication(self.monitor, settings.status_min_interval,
                                              self._send_statuses, self._hand_off)
        # Each helper process compiles, or loads, its own kernels before its first job.
        robot = self.monitor.robot
        self._worker.submit('warm up', lambda: self._offload.call_for(robot, 'warm_up'))
        self._path_worker.submit('warm up', lambda: self._paths.call('warm_up', robot))
        self._paths_received = 0
        self._path_lock = threading.Lock()
        self._create_interfaces(settings)
        self.add_on_set_parameters_callback(self._guarded_check_parameters)
        self.add_post_set_parameters_callback(self._guarded('parameters', self._apply_parameters))
        self.get_logger().info(
            f'monitoring {self.monitor.robot.wire_count} wires in '
            f'{self.monitor.robot.frame_id!r}, poses on {self._pose.topic_name}')

    def _create_interfaces(self, settings):
        reliability = (ReliabilityPolicy.RELIABLE if settings.reliable_pose
                       else ReliabilityPolicy.BEST_EFFORT)
        self._pose = self.create_subscription(
            PoseStamped, 'pose', self._guarded('pose', self.on_pose),
            QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST, reliability=reliability))
        self._diagnostics = self._output(DiagnosticArray, '/diagnostics', 10)
        self._interference = self._output(Bool, '~/interference', 10)
        self._min_margin = self._output(Float64, '~/min_margin', 10)
        self._time_to_interference = self._output(Float64, '~/time_to_interference', 10)
        self._capacity_margin = self._output(Float64, '~/capacity_margin', 10)
        self._tensions = self._output(JointState, '~/tensions', 10)
        self.create_subscription(
            TwistStamped, 'twist', self._guarded('twist', self._on_twist),
            QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST, reliability=reliability))
        self._markers = self._output(MarkerArray, '~/markers', 1)
        latched = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             reliability=ReliabilityPolicy.RELIABLE)
        self._section_markers = self._output(MarkerArray, '~/section_markers', latched)
        # A path is taken as it arrived, serialised: the path process reads it.
        self.create_subscription(Path, '~/check_path', self._guarded('check_path', self._on_path),
                                 QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE),
                                 raw=True)
        self._path_report = self._output(DiagnosticArray, '~/path_report', latched)
        self._path_markers = self._output(MarkerArray, '~/path_markers', latched)
        self.create_service(Trigger, '~/reset', self._guarded('reset', self._on_reset))
        self.create_timer(WATCHDOG_PERIOD, self._guarded('watchdog', self._on_watchdog))
        # The heartbeat runs in the executor's thread, as the poses do: a hung or starved
        # executor stops it, and its consumers' deadline fires.
        self._safe = self.create_publisher(Bool, '~/safe', safe_qos(settings.safe_period))
        self.create_timer(settings.safe_period, self._guarded('safe', self._publish_safe))
        self._diagnostics_timer, self.demand = None, {}
        self._start_timers(settings)

    def _output(self, msg_type, topic, qos):
        """
        Return a publisher without the default handlers of QoS events (incompatible QoS, type).

        Each handler is an entity of every wait of the executor, which costs it at every pose
        (``ros/demand_timer.py``); a subscriber whose QoS cannot match is told on its own side.
        The inputs keep theirs, and so does ``~/safe``, whose consumers stop the robot.
        """
        return self.create_publisher(msg_type, topic, qos, event_callbacks=NO_QOS_EVENTS)

    def _start_timers(self, settings):
        if self._diagnostics_timer is not None:
            self.destroy_timer(self._diagnostics_timer)
        for timer in self.demand.values():
            timer.destroy()
        self._diagnostics_timer = self.create_timer(
            settings.diagnostic_period, self._guarded('diagnostics', self._print_statuses))
        #: The timers whose work comes with poses and updates (ros/demand_timer.py).
        self.demand = {
            'markers': DemandTimer(self, settings.marker_period,
                                   self._guarded('markers', self._publish_markers)),
            'lookahead': DemandTimer(self, settings.approach_period,
                                     self._guarded('lookahead', self._look_ahead)),
            'tensions': DemandTimer(self, settings.tension_period,
                                    self._guarded('tensions', self._defer_tensions)),
        }

    def _publish_safe(self):
        self._safe.publish(ros_messages.bool_bytes(self.monitor.safe(self._now())))

    def _redraw(self):
        """Draw everything anew with the next marker period (the geometry or settings changed)."""
        self._section_key = None
        self._pose_dirty = True

    def _now(self):
        return self.get_clock().now().nanoseconds * 1e-9

    def _log(self, severity, cause, message):
        """Log a message of a repeatable event, at most once per period for its cause."""
        line = self._log_throttle.line(cause, message, time.monotonic())
        if line is None:
            return
        # One call site per severity: rclpy refuses two severities from one line of code.
        logger = self.get_logger()
        if severity == 'error':
            logger.error(line)
        elif severity == 'warning':
            logger.warning(line)
        else:
            logger.info(line)

    def _guarded(self, where, callback):
        """
        Wrap a callback: an exception is counted, logged (throttled), never raised.

        An exception raised because the context was shut down meanwhile (a signal arrived
        during the callback, and rclpy refuses to publish on the invalid context) is no
        error: the callback ends quietly and the executor then returns.
        """

        def guarded(*args):
            try:
                return callback(*args)
            except Exception as error:  # noqa: B902 (a monitor must not die in a callback)
                if not self.context.ok():
                    return None
                self._record_error(where, error)
                return None

        return guarded

    def _record_error(self, where, error):
        self.monitor.record_error(where, error)
        try:
            self._log('error', (where, type(error).__name__),
                      f'{where} callback failed: {type(error).__name__}: {error}')
            self._publication.watch(self._now())  # the summary's escalation, at once
        except Exception:  # noqa: B902 (counted already; the next period publishes)
            pass

    def on_pose(self, message):
        """Take one PoseStamped: the subscription's callback (public to feed poses directly)."""
        header, pose = message.header, message.pose
        position, orientation = pose.position, pose.orientation
        update = self.monitor.pose(
            header.frame_id, header.stamp.sec + header.stamp.nanosec * 1e-9, self._now(),
            (position.x, position.y, position.z),
            (orientation.x, orientation.y, orientation.z, orientation.w))
        if update is None:
            reason = self.monitor.counters.last_rejection
            self._log('warning', ('pose', reason.split(':')[0]), f'pose refused: {reason}')
            return
        self._interference.publish(ros_messages.bool_bytes(update.interference))
        self._min_margin.publish(ros_messages.float64_bytes(update.min_margin))
        if update.tension_stamp is not None and update.tension_stamp == self.monitor.last_stamp:
            self._publish_tensions(self.monitor.robot, update.capacity_margin,
                                   update.report.lengths, update.tensions, header.stamp.sec,
                                   header.stamp.nanosec)
        time_left = self.monitor.time_left()
        if time_left is not None:
            self._time_to_interference.publish(ros_messages.float64_bytes(time_left))
        self._pose_dirty = True
        demand = self.demand
        demand['markers'].wake()
        demand['lookahead'].wake()
        if self.monitor.tensions_deferred:
            demand['tensions'].wake()
        if update.levels_changed:
            self._publication.after_pose(update, self._now())
            if update.code & ESCALATION:  # the heartbeat tells it now, not at its next beat
                self._publish_safe()

    def _on_twist(self, message):
        """Take one TwistStamped of the platform for the look-ahead."""
        linear, angular = message.twist.linear, message.twist.angular
        if self.monitor.twist(message.header.frame_id, self._now(),
                              (linear.x, linear.y, linear.z),
                              (angular.x, angular.y, angular.z)) is None:
            reason = self.monitor.counters.last_twist_rejection
            self._log('warning', ('twist', reason.split(':')[0]), f'twist refused: {reason}')

    def _look_ahead(self):
        """Hand the newest pose's look-ahead, if there is a new one, to its worker; say if so."""
        monitor = self.monitor
        job = monitor.approach_job(self._now())
        if job is None:
            return False
        self._lookahead_worker.submit('lookahead', lambda: monitor.look_ahead(job))
        return True

    def _publish_tensions(self, robot, margin, lengths, tensions, sec, nanosec):
        """Publish the tensions of one pose of ``robot`` (stamped ``sec``, ``nanosec``)."""
        self._capacity_margin.publish(ros_messages.float64_bytes(margin))
        self._tensions.publish(ros_messages.tension_bytes(robot, lengths, tensions, sec,
                                                          nanosec))

    def _defer_tensions(self):
        """Hand the newest pose's deferred tensions, when due, to their worker; say if so."""
        monitor = self.monitor
        job = monitor.tension_job(self._now())
        if job is None:
            return False
        self._tension_worker.submit('tensions', lambda: self._tensions_computed(
            monitor, monitor.compute_tensions(job)))
        return True

    def _tensions_computed(self, monitor, computed):
        """Publish deferred tensions (in their worker) unless later ones or a new geometry came."""
        if computed is None or monitor is not self.monitor:
            return
        stamp, capacity, lengths = computed
        self._publish_tensions(monitor.robot, capacity.margin, lengths, capacity.tensions,
                               *divmod(round(stamp * 1e9), 10**9))

    def _on_reset(self, request, response):
        cleared = self.monitor.reset()
        response.success = True
        response.message = f'cleared {cleared} latched crossing(s) and the error latch'
        self._log('info', ('reset',), response.message)
        self._publication.now(self._now())
        return response

    def _on_watchdog(self):
        for key, error in (self._worker.errors() + self._path_worker.errors()
                           + self._status_worker.errors() + self._lookahead_worker.errors()
                           + self._tension_worker.errors()):
            self._record_error(key, error)
        now = self._now()
        while self._printed:
            snapshot, raw = self._printed.popleft()
            if raw is None:
                self._publication.lost(snapshot)
            elif self._publication.arrived(snapshot):
                self._diagnostics.publish(raw)
        self._publication.watch(now)

    def _send_statuses(self, statuses):
        """Publish statuses now, from the executor's thread (an escalation: a few of them)."""
        self._diagnostics.publish(ros_messages.diagnostic_bytes(
            statuses, self.get_clock().now().nanoseconds, self.monitor.settings.hardware_id))

    def _print_statuses(self):
        """Have every status built in the status process (the diagnostics' period)."""
        self._publication.every(self._now())

    def _hand_off(self, snapshot):
        """Have a snapshot's statuses built in the status process; the watchdog publishes them."""
        robot, hardware_id = self.monitor.robot, self.monitor.settings.hardware_id
        stamp = self.get_clock().now().nanoseconds

        def build():
            raw = None
            try:
                raw = self._printer.call_for(robot, 'statuses', snapshot, stamp, hardware_id)
            finally:  # a failure is the worker's to report; the snapshot is no longer away
                self._printed.append((snapshot, raw))

        self._status_worker.submit('every status' if snapshot.only is None else 'changes',
                                   build)

    def _publish_markers(self):
        """
        Hand the markers of the newest pose, and of its section when outdated, to the worker.

        Return whether it handed any, or outdated section markers wait for ``section_period``.
        """
        last, robot, settings = self.monitor.last, self.monitor.robot, self.monitor.settings
        if last is None:
            return False
        last = last.copy()  # the worker draws it while the next poses come
        stamp = self.get_clock().now().nanoseconds
        handed = self._pose_dirty
        if handed:
            approach = None if self.monitor.time_left() is None else self.monitor.approach
            self._worker.submit('pose markers', lambda: self._markers.publish(
                self._offload.call_for(robot, 'pose', pose_scene(
                    robot, last, settings.warning_distance, approach), stamp)))
            self._pose_dirty = False
        z, now = float(last.position[2]), self._now()
        outdated = section_outdated(self._section_key, last.rotation, z)
        if outdated and section_due(self._section_key, now, settings.section_period):
            heights = (z,) + settings.section_heights
            self._section_key = SectionKey(last.rotation, z, now)
            self._worker.submit('section markers', lambda: self._section_markers.publish(
                self._offload.call_for(robot, 'section', last.rotation, heights, stamp)))
            handed, outdated = True, False
        return handed or outdated

    def _on_path(self, raw):
        """Queue a serialised nav_msgs/Path for the path worker (at most MAX_WAITING_PATHS)."""
        waiting = self._path_worker.waiting()
        if waiting >= MAX_WAITING_PATHS:
            refusal = f'{waiting} paths wait to be checked already; this one is not checked'
            self._record_path(refusal)
            self._log('warning', ('path',), f'path refused: {refusal}')
            return
        robot, settings = self.monitor.robot, self.monitor.settings
        self._paths_received += 1
        self._path_worker.submit(self._paths_received,
                                 lambda: self._check_path(robot, settings, raw))

    def _check_path(self, robot, settings, raw):
        """Have a path checked and publish its report and markers (in the path worker)."""
        report, markers, refusal = self._paths.call(
            'check', robot, raw, self.monitor.prefix, settings.hardware_id,
            settings.path_resolution, settings.warning_distance)
        # Counted first: whoever has the report finds the path in the counters.
        self._record_path(refusal)
        self._path_report.publish(report)
        self._path_markers.publish(markers)
        if refusal is not None:
            self._log('warning', ('path',), f'path refused: {refusal}')

    def _record_path(self, refusal):
        # Both the executor (a full queue) and the path worker count paths.
        with self._path_lock:
            self.monitor.record_path(refusal)

    def destroy_node(self):
        """End the helper processes and their workers, then destroy the node as rclpy does."""
        for offload in (self._offload, self._paths, self._printer):
            offload.close()
        for worker in (self._worker, self._path_worker, self._status_worker,
                       self._lookahead_worker, self._tension_worker):
            worker.stop()
        return super().destroy_node()

    def set_parameters_atomically(self, parameter_list):
        """
        Set parameters as rclpy does, and count the update and log a refusal.

        The parameter services call this for every remote update, so each refusal is
        counted whatever refused it: rclpy's read-only and range checks, or the validation
        of ``_check_parameters``. No public callback would do: rclpy applies the descriptors
        (read-only, ranges) before any on-set callback and returns without calling one, the
        pre-set callback cannot know the outcome, and the post-set one sees successes only;
        counting those refusals through callbacks would mean re-deriving rclpy's rules and
        its reason. test_faults refuses updates of each kind through the services and
        checks the counts, so that a release whose services stop calling this would fail.
        """
        result = super().set_parameters_atomically(parameter_list)
        if not self.context.ok():
            return result
        self.monitor.record_update(None if result.successful else result.reason)
        if not result.successful:
            self._log('warning', ('update refused', result.reason.split(':')[0]),
                      f'parameter update refused: {result.reason}')
        return result

    def set_parameters(self, parameter_list):
        """Set parameters one by one, each as its own update (rclpy's semantics)."""
        return [self.set_parameters_atomically([parameter]) for parameter in parameter_list]

    def _guarded_check_parameters(self, parameters):
        try:
            return self._check_parameters(parameters)
        except Exception as error:  # noqa: B902 (a rejected update must not kill the node)
            if self.context.ok():
                self._record_error('parameters', error)
            return _rejected(f'internal error: {type(error).__name__}: {error}')

    def _check_parameters(self, parameters):
        """Validate a whole update (``live.updates``); keep it for ``_apply_parameters``."""
        self._pending = None
        monitor = self.monitor
        changes = [(p.name, ros_parameters.plain(p), self.has_parameter(p.name))
                   for p in parameters]
        try:
            self._pending = checked_update(ros_parameters.values(self), changes, monitor.robot,
                                           monitor.settings)
        except InputError as error:
            return _rejected(str(error))
        return SetParametersResult(successful=True)

    def _apply_parameters(self, parameters):
        """
        Apply a checked update: the monitor judges its newest pose again under it at once.

        ``~/interference``, ``~/min_margin``, the statuses that changed and ``~/safe`` then
        say what the new parameters mean for that pose, without waiting for the next one.
        """
        update, self._pending = self._pending, None
        if update is None:
            return
        self.monitor = self.monitor.replace(update.robot, update.settings)
        self._publication.replace(self.monitor, update.settings.status_min_interval)
        if update.periods_changed:
            self._start_timers(update.settings)
        self._redraw()
        for timer in self.demand.values():  # a look-ahead or tensions to redo, markers
            timer.wake()
        names = ', '.join(p.name for p in parameters)
        self._log('info', ('update accepted',), f'parameters accepted: {names}' + (
            f' (geometry: {update.robot.wire_count} wires)' if update.geometry else ''))
        last = self.monitor.last
        if last is not None:
            self._interference.publish(ros_messages.bool_bytes(last.interference))
            self._min_margin.publish(ros_messages.float64_bytes(last.min_margin))
            if last.capacity_margin is not None:
                self._capacity_margin.publish(ros_messages.float64_bytes(last.capacity_margin))
        self._publish_markers()
        self._publication.now(self._now())
        self._publish_safe()


def _rejected(reason):
    return SetParametersResult(successful=False, reason=reason)
