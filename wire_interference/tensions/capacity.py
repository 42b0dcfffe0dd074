"""
Per pose: the structure matrix, the capacity margin and a tension distribution.

Wire k pulls the platform from ``B_k = C + R b_k`` towards its anchor along the unit vector
``u_k = (A_k - B_k) / |A_k - B_k|``: per newton of tension it applies the wrench
``w_k = [u_k; (R b_k) x u_k / L]`` about C, its moment divided by the moment length L
(``Statics.moment_length``) so that every row is in newtons. ``W = [w_1 .. w_m]`` is the
structure matrix, (d, m): d = 6, or d = 3 for a point mass (every b_k = 0: no moments).

**The required wrenches.** The platform is held when ``W t = r`` for some t within the
limits, ``t_min <= t <= t_max``, for every required wrench ``r = -(g + e)``: g is gravity's
wrench ``[m g; (R c) x m g / L]`` and e any external wrench: a point of the box
``Statics.external_box`` plus one of the hull of ``Statics.external`` (moments divided by
L). The *nominal* wrench is ``r_0 = -g``.

**The capacity margin** (hyperplane shifting: Bouchard, Gosselin and Moore; Gouttefarde and
Krut). The available set ``Z = {W t : t_min <= t <= t_max}`` is a zonotope. Each set of
d - 1 wires whose wrenches are independent gives the unit normal nu of the hyperplane they
span (the normalised generalised cross product of their wrenches, up to sign). In the
sets' lexicographic order consecutive sets share their first wires, and so the orthogonal
complement of those wires' wrenches: each complement is kept and narrowed by one
Householder reflection per further wire (``_extend_into``), 125 reflections for the 56 sets
of 8 wires rather than 56 eliminations. Z lies below ``nu . x = h(nu)``, its support
``h(nu) = sum_k max(t_min,k nu.w_k, t_max,k nu.w_k)``, and every facet of Z lies on one of
these planes, at nu or -nu: Z is the intersection of those half-spaces. The margin is the
least of ``h(s nu) - max_r s nu . r`` over the normals, both signs s and the required set.
Only a set whose wrenches are found exactly dependent (a projection of exactly zero) is
left out: Z lies below the plane of *any* unit nu at h(nu), so a normal computed from
nearly dependent wires can never raise the margin above its true value, while leaving out
a thin facet would. The margin is >= 0 exactly when every required wrench is available; for
a required set inside Z it is its distance from Z's boundary, and outside it is minus the
largest violation of a facet's plane (at most the distance to Z). The *limiting facet* is
the one of the least: the wires of its set are free along it, each other wire is at its
limit, t_max where ``s nu . w_k > 0`` and t_min where it is below. The *static margin* is
the same for ``r_0``.

**Singular.** A wire of no length (B_k at A_k) has no direction; when no d - 1 wires are
independent, or every w_k lies within ``RANK_TOLERANCE`` of its norm of one normal's plane,
W is rank deficient: Z is flat, no margin is a number, and the state says so.

**The tension distribution** for a controller: the t nearest the middle of the limits,
``t_c = (t_min + t_max) / 2``, in the Euclidean norm, with ``W t = r_0`` and t within the
limits: the strictly convex problem of which Pott's closed form ``t_c + W^+ (r_0 - W t_c)``
is the first step. Its dual is concave and smooth by pieces: ``t(lambda) = clip(t_c +
W^T lambda, t_min, t_max)`` and the dual's gradient ``r_0 - W t(lambda)``; a Newton step on
the unclipped wires with a backtracking line search reaches ``W t = r_0`` within
``BALANCE_TOLERANCE``. It runs when the static margin is >= 0 (a tension vector exists); it
is "none" otherwise, or when DISTRIBUTION_STEPS steps do not reach it (a static margin of
about 0).

**How fast the margin changes** (``margin_rate``, for proofs over a motion). Let M be the
least of ``h_Z(nu) - h_R(nu)`` over *every* unit nu (Z the available set, R the required
one): where M >= 0 it is the capacity margin (the facets' normals attain it), and where the
margin is below 0 so is M. Along a motion with parameter s, each point W t of Z moves by
``sum_k t_k |dw_k|`` <= ``sum_k t_max,k |dw_k|`` (t >= 0), so Z moves in Hausdorff distance,
and every support h_Z(nu) with it, by at most that; R moves with r_0 only (the external
wrenches are fixed in the base frame), by ``|d(R c) x m g| / L <= theta |c| m |g| / L``.
Hence M is Lipschitz in s with the sum of the two rates. Per wire, with B_k moving at most
``rho_k = |dC| + theta |b_k|`` per unit s (the length item's rate) and the wire at least
``l_k`` long: the unit vector turns at ``|du_k| <= rho_k / l_k`` (the derivative of v/|v| is
its normal part over |v|), and the moment ``(R b_k) x u_k / L`` changes at most by
``(theta |b_k| + |b_k| |du_k|) / L``, so ``|dw_k| <= |du_k| (1 + |b_k| / L) + theta |b_k| / L``
(``|du_k|`` alone for a point mass). A bound L_M of the margin's rate on a piece of a path
then proves it held on the whole piece as the geometric items are proved clear: M >= 0 at
both ends and ``min(m_0, m_1, (m_0 + m_1 - L_M h) / 2)`` beyond ``CAPACITY_ALLOWANCE``.

**A box of positions at one orientation** (``tensions_on_box``, the 3-D workspace's), C =
C_0 + delta, |delta_a| <= half_a, |delta| <= h: proved held, proved not held, or neither.
With c_k = A_k - R b_k at rho_k = |c_k - C_0| > h, u_k = (c_k - C) / |c_k - C| moves by at
most ``h / (rho_k - h)``; its Jacobian is ``J_k = -(I - u_k u_k^T) / rho_k`` and its second
derivative is at most ``2 / (sqrt 3 r^2)`` (of x / |x|, r = |x|), so that
``|u_k - u_k0 - J_k delta| <= h^2 / (sqrt 3 (rho_k - h)^2)``. w_k = G_k u_k with
``G_k = [I; [R b_k]x / L]``, ``|G_k| = sqrt(1 + |b_k|^2 / L^2)``.

*Held*, for each vertex r of the required set: t_0, the distribution for r at C_0, and
``K = -W_0^+ M``, M = sum_k t_0,k G_k J_k (d, 3), the first-order change of the tensions that
keeps ``W t = r``; ``s_k = sum_a |K_ka| half_a`` bounds ``|K_k delta|``. The residual ``F =
W(C) (t_0 + K delta) - r`` has no first-order term: ``|F| <= |W_0 t_0 - r| + |W_0 K + M| h +
sum_k |G_k| (h s_k / rho_k + h^2 (t_0,k + s_k) / (sqrt 3 (rho_k - h)^2))``. W(C) keeps full
rank: its least singular value is at least ``sigma = sqrt(lambda) - sqrt(sum_k (|G_k| h /
(rho_k - h))^2)`` (Weyl), lambda <= the least eigenvalue of W_0 W_0^T (``_least_singular``),
and ``t = t_0 + K delta - W(C)^+ F`` balances r exactly, each t_k within ``t_0,k +- (s_k +
|F| / sigma)``. When those lie within the limits (by the allowance) for every vertex, every
required wrench is available on the whole box (Z(C) is convex). The bounds are first order
in the box: t_0 needs that much slack, so when the distribution nearest the middle lacks it,
it is computed once more within limits narrowed by 1.5 times the bounds it needed.

*Not held*: ``M(C) <= h_Z(C)(nu) - h_R(nu)`` for any unit nu, and for any nu != 0 the sign
is nu / |nu|'s (both are positively homogeneous). From the limiting facet at C_0 (its normal
nu_0 and its wires S), ``nu = nu_0 + D delta`` turns with the facet: D = W_S Y,
``(W_S^T W_S) Y = -P`` with rows ``P_k = (J_k^T a_k)^T``, a_k = G_k^T nu_0, so that ``nu .
w_k`` has no first-order term for k in S. Then ``nu . w_k(C) <= a_k . u_k0 + (J_k^T a_k +
D^T w_k0) . delta + |a_k| q_k + |D delta| |G_k| (h / rho_k + q_k)``, q_k = h^2 / (sqrt 3
(rho_k - h)^2), and ``h_R(nu) >= h_R(nu_0) + g_R . D delta`` (h_R is convex, g_R its
gradient at nu_0: r_0, the box's corner and the external vertex that nu_0 picks).
max(t_min x, t_max x) grows with x and the sum of these is convex in delta, so the bound's
largest value on the box is at a corner. The box is not held when it stays below minus the
allowance there, with |D delta| < 1 (nu != 0).

**A pose judged on an earlier pose's tensions** (``carried_into``, the monitor's deferred
tensions). M is a function of the pose alone, so the straight motion from the earlier pose to
the later one (C on the segment, R by slerp: whatever the platform did in between) bounds its
change by L_M of that motion at s = 1: ``M_1 >= M_0 - L_M`` and ``M_1 <= M_0 + L_M``. Held at
the earlier pose (margin m_0 = M_0 >= 0), the later pose is proved held when
``m_0 - L_M`` is beyond the allowance, and is otherwise UNPROVED, its margin at least that.
Not held there, M_0 <= m_0 (M is the least over more normals) and the later pose is proved
not held when ``m_0 + L_M`` stays below minus the allowance: that sum, its figure, bounds M_1
from above (its margin lies between M_1 and 0). Otherwise, and after a singular pose, it is
UNPROVED with no bound (-inf).
"""

from dataclasses import dataclass
import itertools
import math

import numpy as np

from wire_interference.geometry.jit import floats_table, ints_table, kernel, pack, rows
from wire_interference.geometry.tolerances import (BALANCE_TOLERANCE, PROOF_ALLOWANCE,
                                                   RANK_TOLERANCE, RELATIVE_TOLERANCE)

#: The kernel's states of a pose's tensions: every required wrench is available (held), one
#: is not (not held), or W is rank deficient (singular: no margin is a number); a pose judged
#: on an earlier pose's tensions may be neither proved held nor not held (unproved).
HELD, NOT_HELD, SINGULAR, UNPROVED = range(4)
#: A result's numbers (float64): the state, the capacity and static margins (N; -inf when
#: singular), the limiting facet (its index in the facet sets, -1: none) and side (+1, -1),
#: whether a tension distribution was found (1.0) and the Newton steps it took.
STATE, MARGIN, STATIC_MARGIN, FACET, SIDE, DISTRIBUTED, STEPS = range(7)
RESULT_SIZE = 7
#: The packed tables: anchors (m, 3), attachments (m, 3), the limits (m,) each, gravity's
#: force m g (3,), the centre of mass (3,), the external box's half-widths (d,) and vertices
#: (v, d; moments / L) and the constants; ints: the sizes (m, d, facet sets, v) and the facet
#: sets (sets, d - 1, in lexicographic order); then the kernel's work array (``work_size``
#: floats). Another user of the tables packs them after its own, from its table ``base`` on.
(ANCHORS, ATTACHMENTS, MIN_TENSIONS, MAX_TENSIONS, WEIGHT, MASS_CENTRE, EXTERNAL_BOX, EXTERNAL,
 CONSTANTS) = range(9)
SIZES, FACET_SETS, WORK = range(9, 12)
TABLE_COUNT = 12
#: CONSTANTS: the moment length L, the robot's scale (a length: a wire shorter than
#: RELATIVE_TOLERANCE of it has no direction), and the proof allowance of a margin in N:
#: PROOF_ALLOWANCE (``analysis.margins``) of the largest forces, |m g| + sum t_max.
MOMENT_LENGTH, SCALE, CAPACITY_ALLOWANCE = range(3)
#: The most facet sets whose margin the monitor computes with every pose: 9 wires of a
#: platform with 6 degrees of freedom (126 sets, about 40 us a pose here; 10 wires take 60
#: to 100 us, 12 wires 150 to 200 us). With more, the newest pose's are computed in a
#: thread of their own (``live.monitor``).
PER_POSE_FACET_SETS = 126
#: sqrt(3), of the bound of the second derivative of x / |x| (``tensions_on_box``), and the
#: halvings of the bisection for the least singular value of W.
SQRT3 = math.sqrt(3.0)
BISECTIONS = 16
#: The most Newton steps of the distribution, and of halvings in one line search; the most
#: of a box's distribution (``tensions_on_box``), where one not found proves nothing.
DISTRIBUTION_STEPS = 100
BOX_STEPS = 20
HALVINGS = 60
#: The rounding of a sum of squares of tensions, as a fraction of it: a few units in the
#: last place.
ROUNDING = 8.0 * np.finfo(np.float64).eps


def is_point_mass(attachments, scale):
    """Return whether every attachment (m, 3) is at C, within RELATIVE_TOLERANCE x scale."""
    return bool((np.abs(np.asarray(attachments, dtype=float))
                 <= RELATIVE_TOLERANCE * scale).all())


def tables_off():
    """Return empty tables in the places of an evaluator's, for a pack without tensions."""
    ints = (SIZES, FACET_SETS)
    return [np.zeros(0, dtype=np.int64 if k in ints else np.float64)
            for k in range(TABLE_COUNT)]


@dataclass(frozen=True)
class Capacity:
    """
    The tensions of one pose: ``state`` (HELD, NOT_HELD, SINGULAR), the margins in N.

    ``margin`` and ``static_margin`` (-inf when singular); ``at_max`` and ``at_min``, the
    indices of the wires at their limits on the limiting facet (empty: none); ``tensions``
    (m,) in N, or None when no distribution was found.
    """

    state: int
    margin: float
    static_margin: float
    at_max: tuple
    at_min: tuple
    tensions: np.ndarray


class CapacityEvaluator:
    """
    The tension analysis of one robot's wires and Statics: tables packed once.

    ``anchors`` and ``attachments`` (m, 3) as in WireRobot; ``scale`` a length of the robot.
    ``evaluate_into`` writes a pose's output (result, tensions, limits: ``output_size``) into
    an array its caller owns; ``evaluate`` returns a Capacity. Both use the evaluator's own
    work arrays: one thread at a time. ``tables`` are for a kernel's own pack: the monitor's
    per-pose kernel and the path check use copies, and work arrays, of their own.
    """

    def __init__(self, anchors, attachments, statics, scale):
        """Pack the tables of m wires (``anchors``, ``attachments`` (m, 3)) and Statics."""
        anchors = np.asarray(anchors, dtype=float)
        attachments = np.asarray(attachments, dtype=float)
        m = len(anchors)
        self.dof = d = 3 if is_point_mass(attachments, scale) else 6
        self.wire_count = m
        self.statics = statics
        if m < d:
            sets = np.zeros((0, d - 1), dtype=np.int64)
        else:
            sets = np.array(list(itertools.combinations(range(m), d - 1)), dtype=np.int64)
        self.facet_sets = sets
        box = np.array(statics.external_box, dtype=float)
        box[3:] /= statics.moment_length
        external = np.array(statics.external, dtype=float)
        external[:, 3:] /= statics.moment_length
        #: The tables in their order (ANCHORS .. WORK): the work array last.
        self.tables = [
            anchors, attachments, statics.min_tensions, statics.max_tensions,
            statics.gravity_force, statics.centre_of_mass, box[:d], external[:, :d],
            np.array([statics.moment_length, scale, PROOF_ALLOWANCE * (
                np.linalg.norm(statics.gravity_force) + statics.max_tensions.sum())]),
            np.array([m, d, len(sets), len(external)], dtype=np.int64), sets,
            np.zeros(work_size(m, d))]
        self.floats, self.ints = pack(self.tables)
        self.work = self.floats[self.ints[2 * WORK]:self.ints[2 * WORK + 1]]

    @classmethod
    def of_robot(cls, robot):
        """Return the evaluator of a WireRobot's tensions, None when its analysis is off."""
        if robot.statics is None:
            return None
        return cls(robot.anchors, robot.attachments, robot.statics, robot.scale)

    def evaluate_into(self, position, rotation, out):
        """Write the tensions of pose (C (3,), R (3, 3)) into ``out`` (``output_size``)."""
        capacity_into(self.floats, self.ints, 0, np.asarray(position, dtype=float),
                      np.asarray(rotation, dtype=float), self.work, out)

    def evaluate(self, position, rotation):
        """Return the Capacity of a pose."""
        out = np.zeros(output_size(self.wire_count))
        self.evaluate_into(position, rotation, out)
        return capacity_of(out)

    def structure_matrix(self, position, rotation):
        """Return W (d, m) at a pose (None when a wire has no direction)."""
        matrix = np.zeros((self.dof, self.wire_count))
        found = structure_matrix_into(self.floats, self.ints, 0, np.asarray(position, float),
                                      np.asarray(rotation, float), matrix)
        return matrix if found else None


@kernel(inline=True)
def output_size(m):
    """Return the size of a pose's output for m wires: the result, tensions, limits."""
    return RESULT_SIZE + 2 * m


def capacity_of(out):
    """Return the Capacity that a pose's output (``capacity_into``) holds."""
    m = (len(out) - RESULT_SIZE) // 2
    tensions, limits = out[RESULT_SIZE:RESULT_SIZE + m], out[RESULT_SIZE + m:]
    return Capacity(int(out[STATE]), float(out[MARGIN]), float(out[STATIC_MARGIN]),
                    tuple(np.flatnonzero(limits > 0.0).tolist()),
                    tuple(np.flatnonzero(limits < 0.0).tolist()),
                    tensions.copy() if out[DISTRIBUTED] else None)


@kernel(inline=True)
def distribution_start(m, d):
    """
    Return where the distribution's work begins in a kernel's work array (m wires, d rows).

    Before it: W (d m), the limiting facet's normal (``limiting_normal``) and the nominal
    wrench (d each), and the complements of the facet sets' prefixes (``_extend_into``: d
    levels of at most d rows of d, the last level's row the normal at hand, and a
    reflection's d).
    """
    return d * m + 2 * d + d * d * d + d


@kernel(inline=True)
def limiting_normal(work, m, d):
    """Return the limiting facet's normal (d,) in a kernel's work array (``capacity_into``)."""
    return work[d * m:d * m + d]


@kernel(inline=True)
def work_size(m, d):
    """
    Return the size of a kernel's work array for m wires and d rows.

    ``distribution_start``'s, then the Hessian of the distribution (d^2), its multipliers,
    trial multipliers, step, residual and trial residual (d each), and the trial tensions,
    the columns' norms and the target tensions (m each).
    """
    return distribution_start(m, d) + d * d + 5 * d + 3 * m


@kernel(inline=True)
def _extend_into(matrix, wire, bases, level, reflected):
    """
    Write the complement of one more wire's wrench as level ``level + 1``; False: none.

    ``bases`` (d d, d) holds a level l's rows at ``l d`` on: d - l orthonormal rows B that
    span the orthogonal complement of the wrenches of a facet set's first l wires (level 0:
    the identity). The wrench w of ``wire`` has coordinates ``c = B w`` in it; when c is
    exactly zero (or not a number) w depends on those wires, and so does every facet set that
    starts with them. Otherwise the Householder reflection ``H = I - 2 v v^T / v^T v``,
    ``v = c + sign(c_0) |c| e_0``, maps c onto a multiple of e_0: the rows of ``H B`` are
    orthonormal, the first along w's projection and the others orthogonal to w, so rows
    1 .. of ``H B`` span the complement with w. After d - 1 wires one row is left: the unit
    normal of the hyperplane they span (its sign either: the margin takes both). ``reflected``
    (d,) gets ``v^T B`` meanwhile.
    """
    d = matrix.shape[0]
    at, to = level * d, (level + 1) * d
    count = d - level
    total = 0.0
    for r in range(count):
        along = 0.0
        for j in range(d):
            along += bases[at + r, j] * matrix[j, wire]
        bases[to + r, 0] = along  # c, in column 0 of the level's rows until it is used
        total += along * along
    size = math.sqrt(total)
    if not size > 0.0:
        return False
    first = bases[to, 0]
    lead = first + size if first >= 0.0 else first - size
    scale = 1.0 / (size * (size + abs(first)))  # 2 / v^T v
    for j in range(d):
        reflected[j] = lead * bases[at, j]
    for r in range(1, count):
        along = bases[to + r, 0]
        for j in range(d):
            reflected[j] += along * bases[at + r, j]
    for r in range(1, count):
        factor = scale * bases[to + r, 0]
        for j in range(d):
            bases[to + r - 1, j] = bases[at + r, j] - factor * reflected[j]
    return True


@kernel
def structure_matrix_into(floats, ints, base, position, rotation, matrix):
    """
    Write W (d, m) of pose (C (3,), R (3, 3)) into ``matrix`` (module documentation).

    Return False when a wire has no direction (its attachment at its anchor).
    """
    sizes = ints_table(ints, base + SIZES)
    m, d = sizes[0], sizes[1]
    anchors = rows(floats_table(floats, ints, base + ANCHORS), 3)
    attachments = rows(floats_table(floats, ints, base + ATTACHMENTS), 3)
    constants = floats_table(floats, ints, base + CONSTANTS)
    length, shortest = constants[MOMENT_LENGTH], RELATIVE_TOLERANCE * constants[SCALE]
    for k in range(m):
        bx, by, bz = attachments[k, 0], attachments[k, 1], attachments[k, 2]
        ax = rotation[0, 0] * bx + rotation[0, 1] * by + rotation[0, 2] * bz
        ay = rotation[1, 0] * bx + rotation[1, 1] * by + rotation[1, 2] * bz
        az = rotation[2, 0] * bx + rotation[2, 1] * by + rotation[2, 2] * bz
        ux = anchors[k, 0] - position[0] - ax
        uy = anchors[k, 1] - position[1] - ay
        uz = anchors[k, 2] - position[2] - az
        norm = math.sqrt(ux * ux + uy * uy + uz * uz)
        if norm <= shortest:
            return False
        ux, uy, uz = ux / norm, uy / norm, uz / norm
        matrix[0, k], matrix[1, k], matrix[2, k] = ux, uy, uz
        if d == 6:
            matrix[3, k] = (ay * uz - az * uy) / length
            matrix[4, k] = (az * ux - ax * uz) / length
            matrix[5, k] = (ax * uy - ay * ux) / length
    return True


@kernel(inline=True)
def _norms_into(matrix, norms):
    """Write each column's norm of W (d, m) into ``norms`` (m,)."""
    d, m = matrix.shape
    for k in range(m):
        total = 0.0
        for i in range(d):
            total += matrix[i, k] * matrix[i, k]
        norms[k] = math.sqrt(total)


@kernel(inline=True)
def _nominal_into(floats, ints, base, rotation, d, nominal):
    """Write r_0 = -g (d,): minus gravity's wrench about C, its moment / L."""
    weight = floats_table(floats, ints, base + WEIGHT)
    centre = floats_table(floats, ints, base + MASS_CENTRE)
    length = floats_table(floats, ints, base + CONSTANTS)[MOMENT_LENGTH]
    cx = rotation[0, 0] * centre[0] + rotation[0, 1] * centre[1] + rotation[0, 2] * centre[2]
    cy = rotation[1, 0] * centre[0] + rotation[1, 1] * centre[1] + rotation[1, 2] * centre[2]
    cz = rotation[2, 0] * centre[0] + rotation[2, 1] * centre[1] + rotation[2, 2] * centre[2]
    nominal[0], nominal[1], nominal[2] = -weight[0], -weight[1], -weight[2]
    if d == 6:
        nominal[3] = -(cy * weight[2] - cz * weight[1]) / length
        nominal[4] = -(cz * weight[0] - cx * weight[2]) / length
        nominal[5] = -(cx * weight[1] - cy * weight[0]) / length


@kernel
def capacity_into(floats, ints, base, position, rotation, work, out):
    """
    Write the tensions of pose (C (3,), R (3, 3)) into ``out`` (``output_size``).

    ``out`` holds the result (RESULT_SIZE,) as laid out by STATE .. STEPS, the tension
    distribution (m,) and each wire's limit on the limiting facet (m,: 1.0 at t_max, -1.0
    at t_min, 0.0 free, or no facet); the tables are the pack's from table ``base`` on
    (CapacityEvaluator.tables); ``work`` (``work_size``) holds W and the limiting facet's
    normal (``limiting_normal``) afterwards. Module documentation: the margins, the limiting
    facet, SINGULAR and the distribution.
    """
    sizes = ints_table(ints, base + SIZES)
    m, d, count, v = sizes[0], sizes[1], sizes[2], sizes[3]
    sets = rows(ints_table(ints, base + FACET_SETS), d - 1)
    low = floats_table(floats, ints, base + MIN_TENSIONS)
    high = floats_table(floats, ints, base + MAX_TENSIONS)
    box = floats_table(floats, ints, base + EXTERNAL_BOX)
    external = rows(floats_table(floats, ints, base + EXTERNAL), d)
    matrix = rows(work[:d * m], m)
    best = limiting_normal(work, m, d)
    start = d * m + d
    nominal = work[start:start + d]
    start += d
    bases = rows(work[start:start + d * d * d], d)
    normal = bases[(d - 1) * d]  # the last level's one row
    reflected = work[start + d * d * d:start + d * d * d + d]
    start = distribution_start(m, d)
    norms = work[len(work) - 2 * m:len(work) - m]
    result, tensions = out[:RESULT_SIZE], out[RESULT_SIZE:RESULT_SIZE + m]
    limits = out[RESULT_SIZE + m:]
    limits[:] = 0.0
    result[STATE], result[FACET], result[SIDE] = SINGULAR, -1.0, 0.0
    result[MARGIN] = result[STATIC_MARGIN] = -math.inf
    result[DISTRIBUTED], result[STEPS] = 0.0, 0.0
    if not structure_matrix_into(floats, ints, base, position, rotation, matrix):
        return
    _nominal_into(floats, ints, base, rotation, d, nominal)
    _norms_into(matrix, norms)
    margin = static = math.inf
    for r in range(d):
        for j in range(d):
            bases[r, j] = 1.0 if r == j else 0.0
    found = 0  # the levels of the set at hand's prefix known (``_extend_into``)
    for f in range(count):
        shared = 0  # the wires this set shares with the one before, in order
        while f > 0 and shared < d - 1 and sets[f, shared] == sets[f - 1, shared]:
            shared += 1
        found = min(found, shared)
        while found < d - 1 and _extend_into(matrix, sets[f, found], bases, found, reflected):
            found += 1
        if found < d - 1:
            continue  # dependent wires (an exact zero): no normal
        up = down = 0.0
        flat = True
        for k in range(m):
            reach = 0.0
            for i in range(d):
                reach += normal[i] * matrix[i, k]
            if abs(reach) > RANK_TOLERANCE * norms[k]:
                flat = False
            up += max(low[k] * reach, high[k] * reach)
            down += max(-low[k] * reach, -high[k] * reach)
        if flat:
            return
        toward = 0.0
        for i in range(d):
            toward += normal[i] * nominal[i]
        spread = 0.0
        for i in range(d):
            spread += abs(normal[i]) * box[i]
        least, most = math.inf, -math.inf
        for e in range(v):
            along = 0.0
            for i in range(d):
                along += normal[i] * external[e, i]
            least, most = min(least, along), max(most, along)
        static = min(static, up - toward, down + toward)
        # The required set is r_0 - box - hull(external): along nu its farthest is
        # nu.r_0 + spread - least, along -nu it is -nu.r_0 + spread + most.
        for side, value in ((1.0, up - toward + least - spread),
                            (-1.0, down + toward - most - spread)):
            if value < margin:
                margin = value
                result[FACET], result[SIDE] = f, side
                for i in range(d):
                    best[i] = normal[i]
    if margin == math.inf:
        return
    result[STATE] = HELD if margin >= 0.0 else NOT_HELD
    result[MARGIN], result[STATIC_MARGIN] = margin, static
    facet, side = int(result[FACET]), result[SIDE]
    for k in range(m):
        reach = 0.0
        for i in range(d):
            reach += best[i] * matrix[i, k]
        reach *= side
        if reach > RANK_TOLERANCE * norms[k]:
            limits[k] = 1.0
        elif reach < -RANK_TOLERANCE * norms[k]:
            limits[k] = -1.0
    for j in range(d - 1):
        limits[sets[facet, j]] = 0.0
    if static >= 0.0:
        steps = _distribute_into(matrix, low, high, nominal, norms, work[start:], tensions,
                                 DISTRIBUTION_STEPS)
        result[DISTRIBUTED], result[STEPS] = (1.0 if steps >= 0 else 0.0), abs(steps)


@kernel
def margin_rate(floats, ints, base, step, turn, lengths):
    """
    Return a bound of the capacity margin's rate (N per unit s) along a motion (module doc).

    ``step`` bounds |dC/ds|, ``turn`` the turn's rate (rad per unit s), ``lengths`` (m,) each
    wire's length from below over the motion: one of at most 0 gives no bound (inf).
    """
    sizes = ints_table(ints, base + SIZES)
    m, d = sizes[0], sizes[1]
    attachments = rows(floats_table(floats, ints, base + ATTACHMENTS), 3)
    high = floats_table(floats, ints, base + MAX_TENSIONS)
    weight = floats_table(floats, ints, base + WEIGHT)
    centre = floats_table(floats, ints, base + MASS_CENTRE)
    length = floats_table(floats, ints, base + CONSTANTS)[MOMENT_LENGTH]
    rate = 0.0
    for k in range(m):
        if lengths[k] <= 0.0:
            return math.inf
        arm = math.sqrt(attachments[k, 0] ** 2 + attachments[k, 1] ** 2
                        + attachments[k, 2] ** 2)
        turning = (step + turn * arm) / lengths[k]
        if d == 6:
            rate += high[k] * (turning * (1.0 + arm / length) + turn * arm / length)
        else:
            rate += high[k] * turning
    if d == 6:
        lever = math.sqrt(centre[0] ** 2 + centre[1] ** 2 + centre[2] ** 2)
        rate += turn * lever * math.sqrt(weight[0] ** 2 + weight[1] ** 2
                                         + weight[2] ** 2) / length
    return rate


@kernel
def carried_into(floats, ints, base, computed, step, turn, before, after, shortest, out):
    """
    Write the tensions of a pose judged on an earlier pose's (``computed``) into ``out``.

    Module documentation: the bounds. ``step`` is |C_1 - C_0|, ``turn`` a bound of the
    angle between the two orientations, ``before`` and ``after`` (m,) the wires' lengths at
    the two poses; ``shortest`` (m,) gets each wire's length from below on the straight
    motion. ``out`` is ``computed`` (``output_size``: its limiting facet and distribution
    too) with the state and the two margins of the later pose: bounds, not values (from
    below, except a not held pose's margin, ``m_0 + L_M``).
    """
    m = ints_table(ints, base + SIZES)[0]
    attachments = rows(floats_table(floats, ints, base + ATTACHMENTS), 3)
    allowance = floats_table(floats, ints, base + CONSTANTS)[CAPACITY_ALLOWANCE]
    for k in range(m):
        reach = step + turn * math.sqrt(attachments[k, 0] ** 2 + attachments[k, 1] ** 2
                                        + attachments[k, 2] ** 2)
        shortest[k] = min(before[k], after[k], 0.5 * (before[k] + after[k] - reach))
    change = margin_rate(floats, ints, base, step, turn, shortest) + allowance
    out[:] = computed
    margin, static = computed[MARGIN], computed[STATIC_MARGIN]
    if computed[STATE] == HELD:
        out[MARGIN] = margin - change
        out[STATE] = HELD if margin - change >= 0.0 else UNPROVED
    elif computed[STATE] == NOT_HELD and margin + change < 0.0:
        out[MARGIN] = margin + change
    else:
        out[STATE], out[MARGIN] = UNPROVED, -math.inf
    out[STATIC_MARGIN] = static - change if static >= 0.0 else -math.inf


@kernel
def tensions_on_box(floats, ints, base, centre, half, rotation, out):
    """
    Return HELD or NOT_HELD when proved on the whole box ``centre +- half`` (3,), else UNPROVED.

    At orientation ``rotation`` (3, 3); module documentation: the two proofs. Held is tried
    first, from W alone; then ``out`` (``output_size``) gets the output of ``capacity_into``
    at the centre, whose limiting facet the proof of not held takes. The pack's work arrays
    are used.
    """
    sizes = ints_table(ints, base + SIZES)
    m, d = sizes[0], sizes[1]
    work = floats_table(floats, ints, base + WORK)
    anchors = rows(floats_table(floats, ints, base + ANCHORS), 3)
    attachments = rows(floats_table(floats, ints, base + ATTACHMENTS), 3)
    allowance = floats_table(floats, ints, base + CONSTANTS)[CAPACITY_ALLOWANCE]
    h = math.sqrt(half[0] ** 2 + half[1] ** 2 + half[2] ** 2)
    length = floats_table(floats, ints, base + CONSTANTS)[MOMENT_LENGTH]
    units, arms, reach = np.empty((m, 3)), np.empty((m, 3)), np.empty(m)
    gains = np.empty(m)  # |G_k|
    for k in range(m):
        for i in range(3):
            arms[k, i] = (rotation[i, 0] * attachments[k, 0] + rotation[i, 1] * attachments[k, 1]
                          + rotation[i, 2] * attachments[k, 2])
            units[k, i] = anchors[k, i] - arms[k, i] - centre[i]
        reach[k] = math.sqrt(units[k, 0] ** 2 + units[k, 1] ** 2 + units[k, 2] ** 2)
        if reach[k] <= h:
            return UNPROVED
        units[k] /= reach[k]
        gains[k] = math.sqrt(1.0 + (arms[k, 0] ** 2 + arms[k, 1] ** 2 + arms[k, 2] ** 2)
                             / length ** 2) if d == 6 else 1.0
    matrix = rows(work[:d * m], m)
    if structure_matrix_into(floats, ints, base, centre, rotation, matrix) and _held_on_box(
            floats, ints, base, rotation, work, units, arms, reach, gains, half, h, allowance):
        return HELD
    capacity_into(floats, ints, base, centre, rotation, work, out)
    if out[STATE] != NOT_HELD:
        return UNPROVED
    return NOT_HELD if _not_held_on_box(floats, ints, base, rotation, work, out, units, arms,
                                        reach, gains, half, h, allowance) else UNPROVED


@kernel
def _not_held_on_box(floats, ints, base, rotation, work, out, units, arms, reach, gains, half,
                     h, allowance):
    """
    Return whether the required set is proved not available on the whole box (module doc).

    From the limiting facet of ``out`` at the centre (W, its normal in ``work``).
    """
    sizes = ints_table(ints, base + SIZES)
    m, d, v = sizes[0], sizes[1], sizes[3]
    members = rows(ints_table(ints, base + FACET_SETS), d - 1)[int(out[FACET])]
    low = floats_table(floats, ints, base + MIN_TENSIONS)
    high = floats_table(floats, ints, base + MAX_TENSIONS)
    box = floats_table(floats, ints, base + EXTERNAL_BOX)
    external = rows(floats_table(floats, ints, base + EXTERNAL), d)
    length = floats_table(floats, ints, base + CONSTANTS)[MOMENT_LENGTH]
    matrix = rows(work[:d * m], m)
    normal = limiting_normal(work, m, d) * out[SIDE]
    nominal = np.zeros(d)
    _nominal_into(floats, ints, base, rotation, d, nominal)
    # h_R(nu) and a subgradient g_R of it: r_0, the box's corner and the external vertex.
    chosen, least = 0, math.inf
    for e in range(v):
        along = 0.0
        for i in range(d):
            along += normal[i] * external[e, i]
        if along < least:
            chosen, least = e, along
    required, pull = -least, np.empty(d)
    for i in range(d):
        corner = box[i] if normal[i] >= 0.0 else -box[i]
        required += normal[i] * (nominal[i] + corner)
        pull[i] = nominal[i] + corner - external[chosen, i]
    lever, slope, level, sizes_a = np.empty(3), np.empty((m, 3)), np.empty(m), np.empty(m)
    for k in range(m):
        _lever_into(normal, arms[k], length, d, lever)
        level[k] = lever[0] * units[k, 0] + lever[1] * units[k, 1] + lever[2] * units[k, 2]
        sizes_a[k] = math.sqrt(lever[0] ** 2 + lever[1] ** 2 + lever[2] ** 2)
        for i in range(3):
            slope[k, i] = -(lever[i] - level[k] * units[k, i]) / reach[k]
    # The normal turned with the facet's wires: nu + D delta, D = W_S Y with
    # (W_S^T W_S) Y = -P (rows P_k = slope_k, k in S): first order, nu . w_k stays 0 on S.
    gram, vector = np.empty((d - 1, d - 1)), np.empty(d - 1)
    turn = np.zeros((d, 3))
    for a in range(3):
        for p in range(d - 1):
            vector[p] = -slope[members[p], a]
            for q in range(d - 1):
                total = 0.0
                for i in range(d):
                    total += matrix[i, members[p]] * matrix[i, members[q]]
                gram[p, q] = total
        _solve(gram, vector, d - 1)
        for i in range(d):
            for p in range(d - 1):
                turn[i, a] += matrix[i, members[p]] * vector[p]
    reach_turn = 0.0  # |D delta| at most
    for a in range(3):
        total = 0.0
        for i in range(d):
            total += turn[i, a] ** 2
        reach_turn += half[a] * math.sqrt(total)
    if not reach_turn < 1.0:
        return False
    coefficient, drift = np.empty((m, 3)), np.zeros(3)
    for a in range(3):
        for i in range(d):
            drift[a] += turn[i, a] * pull[i]
        for k in range(m):
            total = slope[k, a]
            for i in range(d):
                total += turn[i, a] * matrix[i, k]
            coefficient[k, a] = total
    for k in range(m):
        square = h * h / (SQRT3 * (reach[k] - h) ** 2)
        level[k] += sizes_a[k] * square + reach_turn * gains[k] * (h / reach[k] + square)
    most = -math.inf
    for corner in range(8):
        total = 0.0
        for a in range(3):
            total -= drift[a] * (half[a] if (corner >> a) & 1 else -half[a])
        for k in range(m):
            x = level[k]
            for a in range(3):
                x += coefficient[k, a] * (half[a] if (corner >> a) & 1 else -half[a])
            total += max(low[k] * x, high[k] * x)
        most = max(most, total)
    return most - required < -allowance


@kernel(inline=True)
def _lever_into(normal, arm, length, d, lever):
    """Write a = G^T nu (3,): ``nu . w = a . u`` for a wire of arm R b (module doc)."""
    for i in range(3):
        lever[i] = normal[i]
    if d == 6:
        lever[0] += (normal[4] * arm[2] - normal[5] * arm[1]) / length
        lever[1] += (normal[5] * arm[0] - normal[3] * arm[2]) / length
        lever[2] += (normal[3] * arm[1] - normal[4] * arm[0]) / length


@kernel
def _held_on_box(floats, ints, base, rotation, work, units, arms, reach, gains, half, h,
                 allowance):
    """Return whether every vertex of the required set is available on the box (module doc)."""
    sizes = ints_table(ints, base + SIZES)
    m, d, v = sizes[0], sizes[1], sizes[3]
    low = floats_table(floats, ints, base + MIN_TENSIONS)
    high = floats_table(floats, ints, base + MAX_TENSIONS)
    box = floats_table(floats, ints, base + EXTERNAL_BOX)
    external = rows(floats_table(floats, ints, base + EXTERNAL), d)
    length = floats_table(floats, ints, base + CONSTANTS)[MOMENT_LENGTH]
    matrix = rows(work[:d * m], m)
    start = distribution_start(m, d)
    norms = work[len(work) - 2 * m:len(work) - m]
    _norms_into(matrix, norms)
    nominal = np.zeros(d)
    _nominal_into(floats, ints, base, rotation, d, nominal)
    wide = np.flatnonzero(box > 0.0)
    target, tensions, spread = np.empty(d), np.empty(m), np.empty(m)
    narrow_low, narrow_high = np.empty(m), np.empty(m)
    gram = np.empty((d, d))  # W_0 W_0^T, once for the box
    _gram_into(matrix, gram)
    moved = 0.0  # |W(C) - W_0|_F at most
    for k in range(m):
        moved += (gains[k] * h / (reach[k] - h)) ** 2
    sigma = _least_singular(gram) - math.sqrt(moved)
    if not sigma > 0.0:
        return False
    for corner in range(1 << len(wide)):
        for e in range(v):
            for i in range(d):
                target[i] = nominal[i] - external[e, i]
            for j in range(len(wide)):
                i = wide[j]
                target[i] -= box[i] if (corner >> j) & 1 else -box[i]
            if _distribute_into(matrix, low, high, target, norms, work[start:], tensions,
                                BOX_STEPS) < 0:
                return False
            _tension_spread(matrix, gram, units, arms, reach, gains, length, tensions, target,
                            half, h, sigma, spread)
            if _within(tensions, spread, low, high, allowance):
                continue
            for k in range(m):
                narrow_low[k] = low[k] + 1.5 * spread[k]
                narrow_high[k] = high[k] - 1.5 * spread[k]
                if narrow_low[k] >= narrow_high[k]:
                    return False
            if _distribute_into(matrix, narrow_low, narrow_high, target, norms, work[start:],
                                tensions, BOX_STEPS) < 0:
                return False
            _tension_spread(matrix, gram, units, arms, reach, gains, length, tensions, target,
                            half, h, sigma, spread)
            if not _within(tensions, spread, low, high, allowance):
                return False
    return True


@kernel(inline=True)
def _within(tensions, spread, low, high, allowance):
    """Return whether every t_k +- spread_k lies within its limits by the allowance."""
    for k in range(len(tensions)):
        if tensions[k] - spread[k] < low[k] + allowance or (
                tensions[k] + spread[k] > high[k] - allowance):
            return False
    return True


@kernel
def _gram_into(matrix, gram):
    """Write W W^T (d, d) of W (d, m) (loops: numba's matmul would need scipy's BLAS)."""
    d, m = matrix.shape
    for i in range(d):
        for j in range(d):
            total = 0.0
            for k in range(m):
                total += matrix[i, k] * matrix[j, k]
            gram[i, j] = total


@kernel
def _least_singular(gram):
    """
    Return a lower bound of the least singular value of W (d, m), of ``gram`` W W^T (d, d).

    The square root of the largest mu (bisection, BISECTIONS halvings) for which the
    Cholesky factorisation of ``W W^T - mu I`` succeeds, which proves it positive definite;
    less the rounding of the factorisation.
    """
    d = gram.shape[0]
    factor = np.empty((d, d))
    trace = 0.0
    for i in range(d):
        trace += gram[i, i]
    low, high = 0.0, trace
    for _ in range(BISECTIONS):
        middle = 0.5 * (low + high)
        if _definite(gram, middle, factor):
            low = middle
        else:
            high = middle
    low -= ROUNDING * d * trace
    return math.sqrt(low) if low > 0.0 else 0.0


@kernel(inline=True)
def _definite(gram, shift, factor):
    """Return whether the Cholesky factorisation of ``gram - shift I`` (d, d) succeeds."""
    d = gram.shape[0]
    for j in range(d):
        total = gram[j, j] - shift
        for k in range(j):
            total -= factor[j, k] * factor[j, k]
        if not total > 0.0:
            return False
        factor[j, j] = math.sqrt(total)
        for i in range(j + 1, d):
            total = gram[i, j]
            for k in range(j):
                total -= factor[i, k] * factor[j, k]
            factor[i, j] = total / factor[j, j]
    return True


@kernel
def _tension_spread(matrix, gram, units, arms, reach, gains, length, tensions, target, half, h,
                    sigma, spread):
    """Write each t_k's reach over the box around t_0 = ``tensions`` (module doc: held)."""
    d, m = matrix.shape
    change = np.zeros((d, 3))  # M = sum_k t_k G_k J_k
    column = np.empty(3)
    for k in range(m):
        for a in range(3):
            for i in range(3):  # J_k e_a
                column[i] = -((1.0 if i == a else 0.0) - units[k, i] * units[k, a]) / reach[k]
            for i in range(3):
                change[i, a] += tensions[k] * column[i]
            if d == 6:
                change[3, a] += tensions[k] * (arms[k, 1] * column[2]
                                               - arms[k, 2] * column[1]) / length
                change[4, a] += tensions[k] * (arms[k, 2] * column[0]
                                               - arms[k, 0] * column[2]) / length
                change[5, a] += tensions[k] * (arms[k, 0] * column[1]
                                               - arms[k, 1] * column[0]) / length
    copy, solved, vector = np.empty((d, d)), np.empty((d, 3)), np.empty(d)
    for a in range(3):
        copy[:, :] = gram
        for i in range(d):
            vector[i] = change[i, a]
        _solve(copy, vector, d)
        for i in range(d):
            solved[i, a] = vector[i]
    gain = np.zeros((m, 3))  # K = -W^T (W W^T)^-1 M
    for k in range(m):
        for a in range(3):
            for i in range(d):
                gain[k, a] -= matrix[i, k] * solved[i, a]
    rest, residual = 0.0, 0.0  # |W_0 K + M|_F (rounding) and |W_0 t_0 - r|
    for i in range(d):
        for a in range(3):
            total = change[i, a]
            for k in range(m):
                total += matrix[i, k] * gain[k, a]
            rest += total * total
        total = -target[i]
        for k in range(m):
            total += matrix[i, k] * tensions[k]
        residual += total * total
    bound = math.sqrt(residual) + math.sqrt(rest) * h
    for k in range(m):  # |K_k delta| at most its first-order reach
        spread[k] = (abs(gain[k, 0]) * half[0] + abs(gain[k, 1]) * half[1]
                     + abs(gain[k, 2]) * half[2])
        bound += gains[k] * (h * spread[k] / reach[k] + h * h * (tensions[k] + spread[k])
                             / (SQRT3 * (reach[k] - h) ** 2))
    for k in range(m):
        spread[k] += bound / sigma


@kernel(inline=True)
def _dual_into(matrix, low, high, target, nominal, multipliers, tensions, residual):
    """
    Write t(lambda) and r_0 - W t(lambda); return the dual's value at lambda.

    ``t = clip(t_c + W^T lambda)``; the dual ``|t - t_c|^2 / 2 + lambda . (r_0 - W t)``.
    """
    d, m = matrix.shape
    value = 0.0
    for i in range(d):
        residual[i] = nominal[i]
    for k in range(m):
        t = target[k]
        for i in range(d):
            t += matrix[i, k] * multipliers[i]
        t = min(max(t, low[k]), high[k])
        tensions[k] = t
        value += 0.5 * (t - target[k]) ** 2
        for i in range(d):
            residual[i] -= matrix[i, k] * t
    for i in range(d):
        value += multipliers[i] * residual[i]
    return value


@kernel
def _distribute_into(matrix, low, high, nominal, norms, work, tensions, most):
    """
    Write the tensions nearest the middle of the limits with W t = r_0 (module doc).

    Return the Newton steps taken, or minus them when the balance was not reached in ``most``.
    """
    d, m = matrix.shape
    hessian = rows(work[:d * d], d)
    start = d * d
    multipliers, trial = work[start:start + d], work[start + d:start + 2 * d]
    step, residual = work[start + 2 * d:start + 3 * d], work[start + 3 * d:start + 4 * d]
    trial_residual = work[start + 4 * d:start + 5 * d]
    start += 5 * d
    trial_tensions = work[start:start + m]
    target = work[start + 2 * m:start + 3 * m]
    tolerance = 0.0
    for i in range(d):
        tolerance += nominal[i] * nominal[i]
    tolerance = math.sqrt(tolerance)
    for k in range(m):
        target[k] = 0.5 * (low[k] + high[k])
        tolerance += high[k] * norms[k]
    tolerance *= BALANCE_TOLERANCE
    multipliers[:] = 0.0
    value = _dual_into(matrix, low, high, target, nominal, multipliers, tensions, residual)
    for count in range(most):
        gap = 0.0
        for i in range(d):
            gap += residual[i] * residual[i]
        if math.sqrt(gap) <= tolerance:
            return count
        # The Hessian of the wires within their limits, kept definite by a trace's share.
        hessian[:, :] = 0.0
        trace = 0.0
        for k in range(m):
            if low[k] < tensions[k] < high[k]:
                for i in range(d):
                    for j in range(d):
                        hessian[i, j] += matrix[i, k] * matrix[j, k]
            trace += norms[k] * norms[k]
        for i in range(d):
            hessian[i, i] += RELATIVE_TOLERANCE * trace / m
            step[i] = residual[i]
        _solve(hessian, step, d)
        slope = 0.0
        for i in range(d):
            slope += residual[i] * step[i]
        fraction = 1.0
        for _ in range(HALVINGS):
            for i in range(d):
                trial[i] = multipliers[i] + fraction * step[i]
            tried = _dual_into(matrix, low, high, target, nominal, trial, trial_tensions,
                               trial_residual)
            # Armijo's rule; a rise within the rounding of the dual's value is no fall.
            if tried - value >= 1e-4 * fraction * slope - ROUNDING * abs(value):
                break
            fraction *= 0.5
        else:
            return -count
        value = tried
        for i in range(d):
            multipliers[i], residual[i] = trial[i], trial_residual[i]
        for k in range(m):
            tensions[k] = trial_tensions[k]
    return -most


@kernel(inline=True)
def _solve(matrix, vector, size):
    """Solve matrix x = vector in place (Gaussian elimination, partial pivoting)."""
    for column in range(size):
        pivot, largest = column, abs(matrix[column, column])
        for row in range(column + 1, size):
            if abs(matrix[row, column]) > largest:
                pivot, largest = row, abs(matrix[row, column])
        if pivot != column:
            for k in range(size):
                matrix[column, k], matrix[pivot, k] = matrix[pivot, k], matrix[column, k]
            vector[column], vector[pivot] = vector[pivot], vector[column]
        for row in range(column + 1, size):
            factor = matrix[row, column] / matrix[column, column]
            for k in range(column, size):
                matrix[row, k] -= factor * matrix[column, k]
            vector[row] -= factor * vector[column]
    for row in range(size - 1, -1, -1):
        total = vector[row]
        for k in range(row + 1, size):
            total -= matrix[row, k] * vector[k]
        vector[row] = total / matrix[row, row]
