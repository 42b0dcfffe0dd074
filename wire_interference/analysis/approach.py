"""
The look-ahead: how long until interference if the platform keeps its twist.

nav2_collision_monitor's approach model asks how long a robot that keeps its velocity has
before it collides; this asks the same of a wire robot. The platform keeps a constant twist,
the velocity v of C and the angular velocity w, both in the robot's frame, for ``horizon``
seconds: C(t) = C0 + v t and R(t) = exp([w]x t) R0. Constant angular velocity is slerp
between the orientations it passes through, as long as each step turns by less than pi (slerp
takes the shorter rotation); the path of poses at equal steps of t, each turning by at most
MAX_STEP_TURN, is therefore exactly that motion, and the certified path check
(``path_check``) decides it: no violation before the time it reports, and one begins within
``resolution`` of motion after it.
"""

from dataclasses import dataclass
import math

import numpy as np

from wire_interference.analysis.path_check import check_path, DEFAULT_RESOLUTION, subject_words
from wire_interference.geometry.rotation import quaternion_product

#: The largest turn (rad) of one segment of the extrapolated path: below pi, where slerp
#: would take the other way round.
MAX_STEP_TURN = 0.5 * math.pi
#: The most segments of an extrapolated path: a faster turn (over 16 turns within the horizon,
#: no robot's) is looked ahead over a shorter horizon, the one these segments cover.
MAX_STEPS = 64
#: The most pieces one look-ahead evaluates (the live monitor's budget); a motion not decided
#: within it is reported from the start of what is left unproved.
MAX_APPROACH_PIECES = 20_000


@dataclass(frozen=True)
class Approach:
    """
    The answer of ``time_to_interference``, for the pose stamped ``stamp`` (s).

    ``time`` (s): no violation begins before it; ``inf`` when the motion is proved clear for
    the whole ``horizon``. ``horizon`` is the one checked: the one asked, shorter only for a
    turn faster than MAX_STEPS segments cover (then a clear motion's time is that horizon).
    ``violation`` is the path check's first violation (a ``PathViolation``, None when clear)
    and ``what`` says what it concerns (``subject_words``; '' when clear). ``positions``
    (k + 1, 3) and ``quaternions`` (k + 1, 4) are the extrapolated path.
    """

    stamp: float
    time: float
    horizon: float
    violation: object
    what: str
    positions: np.ndarray
    quaternions: np.ndarray

    def time_at(self, stamp):
        """Return the time to interference counted from a later stamp (never below 0)."""
        return max(0.0, self.time - (stamp - self.stamp))


def twist_between(first, second):
    """
    Return (v (3,), w (3,)) of the constant twist that takes pose ``first`` to ``second``.

    Each pose is (stamp s, C (3,), unit quaternion (4,) x, y, z, w); ``second`` is later.
    ``w`` is the rotation ``q2 q1^-1`` (the shorter one, in the robot's frame) per second.
    """
    (t1, c1, q1), (t2, c2, q2) = first, second
    dt = t2 - t1
    x, y, z, w = quaternion_product(q2, np.array([-q1[0], -q1[1], -q1[2], q1[3]]))
    if w < 0.0:
        x, y, z, w = -x, -y, -z, -w
    sine = math.sqrt(x * x + y * y + z * z)
    angle = 2.0 * math.atan2(sine, w)
    axis = np.array([x, y, z]) / sine if sine > 0.0 else np.zeros(3)
    return (np.asarray(c2, dtype=float) - c1) / dt, axis * (angle / dt)


def extrapolated_path(position, quaternion, velocity, angular_velocity, horizon):
    """
    Return (positions (k + 1, 3), quaternions (k + 1, 4)) of the motion at a constant twist.

    The poses at k + 1 equal steps of t over ``horizon``, each turning by at most
    MAX_STEP_TURN (module documentation); k is 1 for a turn below it.
    """
    velocity = np.asarray(velocity, dtype=float)
    angular_velocity = np.asarray(angular_velocity, dtype=float)
    rate = float(np.linalg.norm(angular_velocity))
    steps = max(1, math.ceil(rate * horizon / MAX_STEP_TURN))
    times = np.linspace(0.0, horizon, steps + 1)
    positions = np.asarray(position, dtype=float) + times[:, None] * velocity
    axis = angular_velocity / rate if rate > 0.0 else np.zeros(3)
    quaternions = np.array([quaternion_product(np.append(axis * math.sin(0.5 * rate * t),
                                                         math.cos(0.5 * rate * t)), quaternion)
                            for t in times])
    return positions, quaternions


def time_to_interference(robot, stamp, position, quaternion, velocity, angular_velocity,
                         horizon, resolution=DEFAULT_RESOLUTION, evaluator=None):
    """
    Return the Approach of the pose (C (3,), unit quaternion (4,)) at a constant twist.

    ``velocity`` (3,) and ``angular_velocity`` (3,) in the robot's frame, per second;
    ``evaluator``, the robot's ``PoseEvaluator`` if one is at hand. The time is that of the
    earliest point proved clear before a violation (0 when the pose itself is in violation);
    a motion the check leaves unresolved counts from where the unproved interval starts.
    """
    rate = float(np.linalg.norm(angular_velocity))
    checked = min(horizon, MAX_STEPS * MAX_STEP_TURN / rate) if rate > 0.0 else horizon
    positions, quaternions = extrapolated_path(position, quaternion, velocity,
                                               angular_velocity, checked)
    report = check_path(robot, positions, quaternions, resolution,
                        max_pieces=MAX_APPROACH_PIECES, evaluator=evaluator)
    steps = len(positions) - 1
    first, time = None, math.inf if checked == horizon else checked
    for violation in report.violations:
        clear = 0.0 if violation.clear_until is None else violation.clear_until
        at = checked * (violation.segment + clear) / steps
        if at < time:
            first, time = violation, at
    return Approach(stamp, time, checked, first,
                    '' if first is None else subject_words(robot, first),
                    positions, quaternions)
