"""
What the statuses of a moment are built from: a ``StatusSnapshot``, and when a pose is fresh.

A snapshot holds copies of the newest pose's arrays and of the monitor's counters, crossings
and look-ahead: building statuses from it (``live.statuses``) reads nothing that the next pose
overwrites, and writes nothing of the monitor. It is small and picklable (the robot is not in
it), so that the statuses can be built in another process: ``live.statuses.monitor_statuses``
takes a snapshot and the robot's evaluator, and nothing else.
"""

from dataclasses import dataclass

import numpy as np

from wire_interference.live.settings import MonitorSettings


def is_stale(last_time, now, settings):
    """Return True when no pose was accepted (at ``last_time``) within ``pose_timeout`` of now."""
    return last_time is None or now - last_time > settings.pose_timeout


def time_to_interference(approach, stamp, settings):
    """
    Return a look-ahead's time to interference counted from a pose stamped ``stamp`` (s).

    None when there is none (``approach`` None), or it started from a pose more than
    ``pose_timeout`` older (or a later one: the stamps went back).
    """
    if approach is None or not 0.0 <= stamp - approach.stamp <= settings.pose_timeout:
        return None
    return approach.time_at(stamp)


@dataclass(frozen=True)
class StatusSnapshot:
    """
    What the statuses of a moment ``now`` are built from, in arrays of its own.

    ``pose`` is the newest accepted pose's values, verdicts, judgement, code and tension buffer
    (``live.step.PoseUpdate``; None before one), accepted at ``last_time`` and stamped
    ``last_stamp``; ``crossed`` the latched crossings, ``counters`` the monitor's
    ``live.counters.Counters``, ``approach`` the newest look-ahead; ``only`` the mask of the
    statuses it names (None: all of them).
    """

    now: float
    prefix: str
    settings: MonitorSettings
    last_time: float
    last_stamp: float
    pose: tuple
    crossed: np.ndarray
    counters: object
    approach: object
    only: np.ndarray = None

    def stale(self):
        """Return True when no pose was accepted within ``pose_timeout`` of the moment."""
        return is_stale(self.last_time, self.now, self.settings)

    def time_left(self):
        """Return the look-ahead's time to interference at the newest pose (None: unknown)."""
        if self.last_stamp is None:
            return None
        return time_to_interference(self.approach, self.last_stamp, self.settings)
