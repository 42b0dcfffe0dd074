"""
When the monitor looks ahead, and from what: the newest pose and a twist (``analysis.approach``).

At most every ``approach_period`` (the node's timer) ``LookAhead.job`` takes the newest
accepted pose and a twist: the one of the ``twist`` topic if it came within
``pose_timeout``, otherwise the estimate from the pose the previous look-ahead started from
to this one (``analysis.approach.twist_between``: over one period, about). ``run`` runs it
(the node, in a thread of its own) and keeps the answer, whose time
``time_to_interference`` counts from a later pose's stamp. A new geometry asks the newest
job again (``redo``): its answer was for the old one.
"""

import numpy as np

from wire_interference.analysis.approach import time_to_interference, twist_between
from wire_interference.geometry.rotation import matrix_to_quaternion
from wire_interference.live.log_throttle import shortened


class LookAhead:
    """The look-ahead of one monitor: its twist, its jobs and its newest answer."""

    def __init__(self, settings, frame_id, counters):
        self.settings, self.frame_id, self.counters = settings, frame_id, counters
        #: The newest answer (an ``analysis.approach.Approach``; None: none yet, or off).
        self.approach = None
        # The pose the newest look-ahead started from (stamp, C, quaternion), the newest job,
        # and the newest twist of the twist topic (the monitor's time it came, v, w).
        self._reference = self._job = self._twist = None
        self._redo = False

    def carry(self, other, same_answers):
        """
        Take over another look-ahead's twist and reference (a new geometry or new settings).

        Its answer too when ``same_answers`` (the robot, the horizon and the resolution are
        the same); otherwise its newest job is asked again.
        """
        self._twist, self._reference, self._job = other._twist, other._reference, other._job
        if same_answers:
            self.approach = other.approach
        else:
            self._redo = self._job is not None

    def twist(self, frame_id, now, linear, angular):
        """
        Take a twist of the platform (v (3,), w (3,) per second in ``frame_id``); return it.

        Refused (counted, the reason kept; None returned) in another frame than the robot's
        or with a value that is not finite.
        """
        velocity = np.array(linear, dtype=float)
        angular_velocity = np.array(angular, dtype=float)
        if frame_id != self.frame_id:
            reason = f'frame: twist in {frame_id!r}, expected {self.frame_id!r}'
        elif not (np.isfinite(velocity).all() and np.isfinite(angular_velocity).all()):
            reason = f'non-finite value in {velocity.tolist()}, {angular_velocity.tolist()}'
        else:
            self._twist = (now, velocity, angular_velocity)
            return self._twist
        self.counters.twists_rejected += 1
        self.counters.last_twist_rejection = shortened(reason)
        return None

    def job(self, now, stamp, update):
        """
        Return what the next look-ahead starts from, or None when there is nothing new.

        (stamp, C (3,), quaternion (4,), v (3,), w (3,)) for the newest accepted pose
        (``stamp``, ``update``; the caller asks only while it is fresh), if newer than the
        previous look-ahead's, and the twist (module documentation). The first pose of a
        stream only starts the estimate, and so does a pose more than ``pose_timeout`` after
        that of the previous look-ahead, or stamped before it.
        """
        reference = self._reference
        if reference is not None and stamp == reference[0]:
            if self._redo and self._job is not None and self._job[0] == stamp:
                self._redo = False
                return self._job
            return None
        self._redo = False
        pose = (stamp, update.position.copy(), matrix_to_quaternion(update.rotation))
        self._reference = pose
        twist = self._twist
        if twist is not None and now - twist[0] <= self.settings.pose_timeout:
            self._job = pose + twist[1:]
        elif reference is None or not 0.0 < stamp - reference[0] <= self.settings.pose_timeout:
            return None
        else:
            self._job = pose + twist_between(reference, pose)
        return self._job

    def run(self, robot, evaluator, job):
        """Run the look-ahead of a ``job`` and keep its answer; return its Approach."""
        settings = self.settings
        self.approach = time_to_interference(robot, *job, settings.approach_horizon,
                                             settings.path_resolution, evaluator)
        return self.approach
