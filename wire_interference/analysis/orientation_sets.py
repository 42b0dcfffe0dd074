"""
Sets of orientations, and how far the wires can move when the platform turns within one.

A set is a box of three parameters q, ``lower`` to ``upper`` (3,), and a map q -> R(q):

- an *Euler box*: the paper's z-x-z angles (§2), ``R(q) = Rz(psi) Rx(theta) Rz(phi)``, each
  angle within its spread of the centre's. The angle between two rotations is a metric that
  a rotation on either side leaves unchanged, and one angle changes one factor: the angle
  between R(q) and R(q') is at most ``|dpsi| + |dtheta| + |dphi|``;
- a *tilt cone* with a yaw range around R0: ``R(q) = R0 exp([tx, ty, 0]) Rz(gamma)`` with
  ``|(tx, ty)| <= tilt`` (the platform's z axis within ``tilt`` of R0's) and
  ``|gamma| <= yaw``. The exponential map of rotations never lengthens a step (it shortens
  the part across the rotation axis by sin(a/2)/(a/2)): the angle between R(q) and R(q') is
  at most ``|t - t'| + |dgamma|``.

``representative_into`` picks, in a box of parameters, one that lies in the set and bounds the
angle from it to every R of the box. A turn by an angle a moves a vector v by at most
``2 sin(a/2) |v|`` (the *chord*, ``margins.chord``), so with the pose's margins and their
levers (``margin_levers_into``, the margin model's) a displacement bound proves a whole box of
poses free, and a pose alone gives ``orientation_margin``: how far the platform may turn
about any axis through C. Where a bound needs the direction of the turns, not only their
angle, ``turn_axes_into`` gives their first-order axes over a box and a second-order
remainder.
"""

from dataclasses import dataclass
import math

import numpy as np

from wire_interference.analysis.evaluation import (ALLOWANCE, ANCHORS, CONSTANTS, ITEM_ANCHORED,
                                                   ITEM_LEVERS, ITEM_LIMITS, item_values_into,
                                                   POSE, POSE_FIELDS, POSITION, SIZES)
from wire_interference.analysis.margins import turn_lever
from wire_interference.errors import InputError
from wire_interference.geometry.jit import floats_table, ints_table, kernel, rows
from wire_interference.geometry.layout import field

#: The kinds of set, by code.
EULER_BOX, TILT_CONE = 0, 1


@dataclass(frozen=True, eq=False)
class OrientationSet:
    """
    A set of orientations: the parameter box ``lower`` to ``upper`` (3,) of its ``kind``.

    ``base`` (3, 3) is R0 of a tilt cone (unused by an Euler box), ``tilt`` its largest tilt
    (radians; 0 for an Euler box). ``spread`` is the largest angle from the centre's
    orientation to any of the set (radians), by the bound of the module documentation.
    """

    kind: int
    base: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    tilt: float
    description: str

    @property
    def spread(self):
        """Return the bound of the angle from the centre's orientation to any of the set."""
        half = 0.5 * (self.upper - self.lower)
        if self.kind == EULER_BOX:
            return float(half.sum())
        return float(self.tilt + half[2])

    def rotation(self, q):
        """Return R(q) (3, 3) for parameters q (3,) (radians)."""
        out = np.empty(9)
        set_rotation_into(self.kind, self.base.ravel(), np.asarray(q, dtype=float), out)
        return out.reshape(3, 3)

    def sample(self, generator, count):
        """Return ``count`` parameters (count, 3) drawn uniformly from the set's own region."""
        low, high = self.lower, self.upper
        if self.kind == EULER_BOX:
            return generator.uniform(low, high, size=(count, 3))
        radius = self.tilt * np.sqrt(generator.uniform(0.0, 1.0, count))
        angle = generator.uniform(0.0, 2.0 * math.pi, count)
        return np.column_stack([radius * np.cos(angle), radius * np.sin(angle),
                                generator.uniform(low[2], high[2], count)])


def euler_box(euler_degrees, spread_degrees):
    """
    Return the Euler box of z-x-z angles ``euler_degrees`` +- ``spread_degrees`` (3 each).

    Raise InputError (parameter ``spread``) for a negative or non-finite spread.
    """
    centre = _finite_angles(euler_degrees, 'euler')
    spread = _finite_angles(spread_degrees, 'spread')
    if np.any(spread < 0.0):
        raise InputError('spread', f'{list(spread_degrees)} has a negative angle')
    return OrientationSet(EULER_BOX, np.eye(3), centre - spread, centre + spread, 0.0,
                          'Euler box ({:g}, {:g}, {:g}) deg +- ({:g}, {:g}, {:g}) deg'.format(
                              *euler_degrees, *spread_degrees))


def tilt_cone(rotation, tilt_degrees, yaw_spread_degrees):
    """
    Return the tilt cone of R0 = ``rotation`` (3, 3): tilts up to ``tilt_degrees``, yaw +- D.

    Raise InputError (parameter ``tilt`` or ``yaw_spread``) for a negative or non-finite
    angle, or a tilt of 180 degrees or more.
    """
    tilt = float(_finite_angles([tilt_degrees], 'tilt')[0])
    yaw = float(_finite_angles([yaw_spread_degrees], 'yaw_spread')[0])
    if not 0.0 <= tilt < math.pi:
        raise InputError('tilt', f'{tilt_degrees!r} is not in [0, 180) degrees')
    if yaw < 0.0:
        raise InputError('yaw_spread', f'{yaw_spread_degrees!r} is negative')
    return OrientationSet(TILT_CONE, np.asarray(rotation, dtype=float).copy(),
                          np.array([-tilt, -tilt, -yaw]), np.array([tilt, tilt, yaw]), tilt,
                          f'tilt up to {tilt_degrees:g} deg, yaw +- {yaw_spread_degrees:g} deg')


def _finite_angles(degrees, parameter):
    try:
        values = np.radians(np.asarray(degrees, dtype=float).ravel())
    except (TypeError, ValueError):
        raise InputError(parameter, f'expected angles in degrees, got {degrees!r}') from None
    if not np.all(np.isfinite(values)):
        raise InputError(parameter, f'{degrees!r} is not finite')
    return values


def orientation_margin(report):
    """
    Return a certified lower bound of the angle (rad) the platform may turn about C.

    About any axis through C, before a pair touches, a wire meets a body or a length leaves
    its limits, from the pose's margins (``report``, a PoseReport) and their levers; pi when
    no turn can. 0 when the pose is not free.
    """
    evaluator = report.evaluator
    items = evaluator.items.count
    room, levers = np.empty(items), np.empty(items)
    violated = np.empty(items, dtype=np.bool_)
    values = report.values.copy()  # with every body margin computed, none left as a bound
    POSE.views(values, evaluator.sizes)['body_margins'][:] = report.body_margins
    if margin_levers_into(evaluator.floats, evaluator.ints, values, room, levers, violated):
        return 0.0
    turns = levers > 0.0
    if not turns.any():
        return math.pi
    reach = float(np.min(np.maximum(room[turns], 0.0) / levers[turns]))
    return math.pi if reach >= 2.0 else 2.0 * math.asin(reach / 2.0)


@kernel
def margin_levers_into(floats, ints, values, room, levers, violated):
    """
    Fill each item's room and lever at a pose (the margin model's); return whether it violates.

    ``room`` (items,): how much the item's margin may shrink and stay proved clear
    (``margins.proved_clear``: its value less its contact limit and the proof allowance);
    ``levers`` (items,): its lever of a turn at this C (``margins.turn_lever``, |A_i - C| for
    the end-effector's items). Over a box of C of half diagonal h and a turn of chord s an
    item stays clear when ``room > margins.displacement(h, s, ...)``. A body margin left as
    minus a lower bound gives that bound. ``violated`` is scratch room (items,).
    """
    n, p, b = ints_table(ints, SIZES)
    anchors = rows(floats_table(floats, ints, ANCHORS), 3)
    limits = floats_table(floats, ints, ITEM_LIMITS)
    item_levers = floats_table(floats, ints, ITEM_LEVERS)
    anchored = ints_table(ints, ITEM_ANCHORED)
    allowance = floats_table(floats, ints, CONSTANTS)[ALLOWANCE]
    position = field(values, ints_table(ints, POSE_FIELDS), POSITION)
    item_values_into(floats, ints, values, room, violated)
    touching = False
    for k in range(len(room)):
        touching = touching or violated[k]
        room[k] -= limits[k] + allowance
        distance = 0.0
        if anchored[k]:
            wire = (k - n - p) % n
            distance = math.sqrt((anchors[wire, 0] - position[0]) ** 2
                                 + (anchors[wire, 1] - position[1]) ** 2
                                 + (anchors[wire, 2] - position[2]) ** 2)
        levers[k] = turn_lever(item_levers[k], anchored[k], distance)
    return touching


@kernel
def set_rotation_into(kind, base, q, out):
    """Write R(q) (row-major, (9,)) of a set of ``kind`` (R0 ``base`` (9,)) into ``out``."""
    if kind == EULER_BOX:
        c1, s1 = math.cos(q[0]), math.sin(q[0])
        c2, s2 = math.cos(q[1]), math.sin(q[1])
        c3, s3 = math.cos(q[2]), math.sin(q[2])
        out[0], out[1], out[2] = c1 * c3 - s1 * c2 * s3, -c1 * s3 - s1 * c2 * c3, s1 * s2
        out[3], out[4], out[5] = s1 * c3 + c1 * c2 * s3, -s1 * s3 + c1 * c2 * c3, -c1 * s2
        out[6], out[7], out[8] = s2 * s3, s2 * c3, c2
        return
    # exp([tx, ty, 0]) by Rodrigues' formula, then Rz(gamma), then R0 on the left.
    angle = math.hypot(q[0], q[1])
    ux, uy = (q[0] / angle, q[1] / angle) if angle > 0.0 else (1.0, 0.0)
    c, s = math.cos(angle), math.sin(angle)
    tilt = np.empty((3, 3))
    tilt[0, 0], tilt[0, 1], tilt[0, 2] = c + ux * ux * (1 - c), ux * uy * (1 - c), uy * s
    tilt[1, 0], tilt[1, 1], tilt[1, 2] = ux * uy * (1 - c), c + uy * uy * (1 - c), -ux * s
    tilt[2, 0], tilt[2, 1], tilt[2, 2] = -uy * s, ux * s, c
    cg, sg = math.cos(q[2]), math.sin(q[2])
    for row in range(3):
        turned = np.empty(3)
        for col in range(3):
            turned[col] = (base[3 * row] * tilt[0, col] + base[3 * row + 1] * tilt[1, col]
                           + base[3 * row + 2] * tilt[2, col])
        out[3 * row] = turned[0] * cg + turned[1] * sg
        out[3 * row + 1] = -turned[0] * sg + turned[1] * cg
        out[3 * row + 2] = turned[2]


@kernel
def representative_into(kind, tilt, lower, upper, q):
    """
    Write into q (3,) parameters of the box ``lower`` to ``upper`` that lie in the set.

    Return the bound of the angle from R(q) to R of every parameter of the box, or -1 when
    the box holds no parameter of the set (a tilt cone's box beyond its disk).
    """
    for axis in range(3):
        q[axis] = 0.5 * (lower[axis] + upper[axis])
    if kind == EULER_BOX:
        return 0.5 * ((upper[0] - lower[0]) + (upper[1] - lower[1]) + (upper[2] - lower[2]))
    if q[0] * q[0] + q[1] * q[1] > tilt * tilt:
        # The box's point nearest the cone's axis, in the disk unless the box misses it.
        q[0], q[1] = min(max(0.0, lower[0]), upper[0]), min(max(0.0, lower[1]), upper[1])
        if q[0] * q[0] + q[1] * q[1] > tilt * tilt:
            return -1.0
    dx, dy = max(q[0] - lower[0], upper[0] - q[0]), max(q[1] - lower[1], upper[1] - q[1])
    return math.sqrt(dx * dx + dy * dy) + 0.5 * (upper[2] - lower[2])


@kernel
def turn_axes_into(kind, base, lower, upper, q, rotation, axes):
    """
    Bound the turns R(q') R(q)^T of a box of parameters to first order; return the remainder.

    For every q' of the box ``lower`` to ``upper`` and every vector g (3,), with D =
    R(q') R(q)^T (``rotation``: R(q), row-major (9,); q in the box) and v(D) =
    vee((D - D^T) / 2), which is sin(a) k for a turn by a about k: ``|g . v(D)| <= sum_k
    |g . axes[k]| + remainder |g|``. Row k of ``axes`` (3, 3) is u_k d_k: dR/dq_k = [u_k]x R
    at q, d_k the box's largest |q'_k - q_k|. Euler box: u = (e_z, Rz(psi) e_x, R e_z);
    tilt cone: u = (R0 J(t) e_x, R0 J(t) e_y, R e_z), J the left Jacobian of exp at t.

    g . v(D) = -tr([g]x R(q') R(q)^T) / 2 is 0 at q, its gradient there is (g . u_k), and
    each of its second derivatives is -tr([g]x X R(q)^T) / 2 with X a second derivative of
    R, so at most sqrt(2) |g| sqrt(3) |X| / 2 (Frobenius norms, |X| spectral). |X| <= 1 for
    an Euler box (rotations and generators [e]x) and <= e^tau for a cone (the series of exp,
    tau the box's largest |t|). Taylor's remainder is then at most
    ``sqrt(3/8) e^tau (sum_k d_k)^2 |g|``.
    """
    spread, tau = 0.0, 0.0
    for axis in range(3):
        spread += max(q[axis] - lower[axis], upper[axis] - q[axis])
    for axis in range(3):
        axes[2, axis] = rotation[3 * axis + 2]  # R e_z
    if kind == EULER_BOX:
        axes[0, 0], axes[0, 1], axes[0, 2] = 0.0, 0.0, 1.0
        axes[1, 0], axes[1, 1], axes[1, 2] = math.cos(q[0]), math.sin(q[0]), 0.0
    else:
        tau = math.hypot(max(abs(lower[0]), abs(upper[0])), max(abs(lower[1]), abs(upper[1])))
        angle = math.hypot(q[0], q[1])
        if angle > 1e-4:
            alpha = (1.0 - math.cos(angle)) / angle ** 2
            beta = (angle - math.sin(angle)) / angle ** 3
        else:  # their series, exact to rounding there
            alpha, beta = 0.5 - angle * angle / 24.0, 1.0 / 6.0 - angle * angle / 120.0
        tx, ty = q[0], q[1]
        # J e_x = e_x + alpha t x e_x + beta t x (t x e_x), t = (tx, ty, 0); likewise e_y.
        local = np.empty((2, 3))
        local[0, 0], local[0, 1], local[0, 2] = 1.0 - beta * ty * ty, beta * tx * ty, -alpha * ty
        local[1, 0], local[1, 1], local[1, 2] = beta * tx * ty, 1.0 - beta * tx * tx, alpha * tx
        for k in range(2):
            for axis in range(3):
                axes[k, axis] = (base[3 * axis] * local[k, 0] + base[3 * axis + 1] * local[k, 1]
                                 + base[3 * axis + 2] * local[k, 2])
    for k in range(3):
        reach = max(q[k] - lower[k], upper[k] - q[k])
        for axis in range(3):
            axes[k, axis] *= reach
    return math.sqrt(3.0 / 8.0) * math.exp(tau) * spread * spread
