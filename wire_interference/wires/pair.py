"""
Wire–wire interference at a fixed orientation (Merlet 2004, §2 and §3).

Notation, for wires i < j at orientation R and platform position C:
``p_i = R b_i``, ``d = A_j - A_i``, ``e = p_j - p_i = R(b_j - b_i)``,
``u = B_i - A_i = C + p_i - A_i`` and ``v = B_j - A_j = u + e - d``.

The wires meet at M with ``A_i M = l_i u`` and ``A_j M = l_j v`` (eq. (1)). Crossing eq. (1)
with v and with u and projecting on ``n = d x e`` gives the paper's ratios with numerators and
denominator that are affine in C (the products C x C cancel):

    l_i = N(l_i) / D,   N(l_i) = n . (d x v),   D = D(l_i) = D(l_j) = n . (u x v),
    l_j = N(l_j) / D,   N(l_j) = n . (d x u).

Their zero sets and ``N = D`` are the five constraint planes (§3.1). Using n for the
projection, rather than two of the three coordinate equations, keeps them well defined for any
orientation of the plane P.
"""

from dataclasses import dataclass
import enum
import math
import typing

import numpy as np

from wire_interference.geometry.arrangement import line_from_coefficients, region_border
from wire_interference.geometry.jit import kernel
from wire_interference.geometry.tolerances import RELATIVE_TOLERANCE
from wire_interference.geometry.vectors import (cross, difference, dot, rotated, scaled, sum_of,
                                                turned_bound, vector)


class PairKind(enum.Enum):
    """
    How the two wires of a pair can meet at this orientation.

    Per-pose arrays hold a kind as its ``code``, the index in PAIR_KINDS.
    """

    #: d and e not parallel: the wires meet only when C lies on the interference region, two
    #: opposite wedges in the interference plane P.
    GENERAL = 'general'
    #: d and e parallel and in the same direction: A_i, A_j, B_i, B_j are coplanar for every C
    #: and form a trapezoid whose legs are the wires, so the wires never cross; they overlap
    #: only when the four points are collinear, on two rays of positions of C.
    PARALLEL = 'parallel'
    #: d and e antiparallel: the wires are the diagonals of a convex trapezoid (or lie on one
    #: line, overlapping) and cross for every position of C.
    ANTIPARALLEL = 'antiparallel'

    @property
    def code(self):
        """Return the index of this kind in PAIR_KINDS."""
        return PAIR_KINDS.index(self)


#: The pair kinds, indexed by code, and the codes as plain ints for the compiled kernels.
PAIR_KINDS = tuple(PairKind)
GENERAL_CODE, PARALLEL_CODE, ANTIPARALLEL_CODE = (
    kind.code for kind in (PairKind.GENERAL, PairKind.PARALLEL, PairKind.ANTIPARALLEL))


class WireSet(typing.Protocol):
    """
    What the analysis of wire pairs needs of a robot (``analysis.robot.WireRobot`` has it).

    ``anchors`` A_i (n, 3) in the base frame, ``attachments`` b_i (n, 3) in the platform
    frame, ``pairs`` the (i, j) with i < j, and ``scale`` a length that sizes the robot.
    """

    anchors: np.ndarray
    attachments: np.ndarray
    pairs: tuple
    scale: float


@kernel(inline=True)
def pair_kind(d, e):
    """
    Return the PairKind code of a pair from d = A_j - A_i and e = R (b_j - b_i) (3-vectors).

    The one rule, for every analysis: d and e are parallel when |d x e| <= RELATIVE_TOLERANCE
    |d| |e| (the sine of their angle below it), antiparallel when parallel and d . e < 0.
    """
    normal = cross(d, e)
    limit = RELATIVE_TOLERANCE * math.sqrt(dot(d, d)) * math.sqrt(dot(e, e))
    if dot(normal, normal) > limit * limit:
        return GENERAL_CODE
    return ANTIPARALLEL_CODE if dot(d, e) < 0.0 else PARALLEL_CODE


@kernel(inline=True)
def region_is_level(d, e, kind):
    """
    Return whether a pair's region lies in a horizontal plane, from d, e and its kind code.

    The paper's eq. (2) for a GENERAL pair (P's normal within RELATIVE_TOLERANCE of vertical),
    d within it of horizontal for a PARALLEL one (its rays are level); never ANTIPARALLEL.
    """
    if kind == GENERAL_CODE:
        normal = cross(d, e)
        return math.hypot(normal[0], normal[1]) <= RELATIVE_TOLERANCE * math.sqrt(
            dot(normal, normal))
    if kind == PARALLEL_CODE:
        return abs(d[2]) <= RELATIVE_TOLERANCE * math.sqrt(dot(d, d))
    return False


@dataclass(frozen=True, eq=False)
class AffineFunction:
    """``f(C) = gradient . C + offset``; its zero set is a plane of positions of C."""

    gradient: np.ndarray
    offset: float

    def __call__(self, points):
        """Evaluate at one point (3,) or many (k, 3)."""
        return np.asarray(points) @ self.gradient + self.offset

    def __sub__(self, other):
        """Return the difference of two affine functions."""
        return AffineFunction(self.gradient - other.gradient, self.offset - other.offset)


@dataclass(frozen=True, eq=False)
class InterferencePlane:
    """
    The interference plane P (§3.1): ``normal . C = offset``, with ``normal`` a unit vector.

    C lies on P exactly when A_i, A_j, B_i, B_j are coplanar. ``height`` is set in the case of
    the paper's eq. (2): P is the horizontal plane ``Z = height`` (both A_iA_j and B_iB_j are
    horizontal; for instance anchors and attachments at equal heights).
    """

    normal: np.ndarray
    offset: float
    height: float = None

    def signed_distance(self, points):
        """Return the signed distance of points to P."""
        return np.asarray(points) @ self.normal - self.offset


@dataclass(frozen=True, eq=False)
class ConstraintPlanes:
    """
    The five constraint planes of §3.1 as affine functions of C, with the ratios l_i, l_j.

    ``numerator_i`` is N(l_i), ``denominator`` D(l_i) = D(l_j), ``numerator_i_minus_denominator``
    is N(l_i) - D(l_i), whose zero set is the plane C^{N(l_i)=D(l_i)}; likewise for j.
    N(l_i) and N(l_j) share their gradient (parallel planes), as do the two N - D.
    """

    numerator_i: AffineFunction
    numerator_j: AffineFunction
    denominator: AffineFunction
    numerator_i_minus_denominator: AffineFunction
    numerator_j_minus_denominator: AffineFunction

    def wire_parameters(self, points):
        """Return (l_i, l_j) at points of P (inf where D = 0)."""
        with np.errstate(divide='ignore', invalid='ignore'):
            d = self.denominator(points)
            return self.numerator_i(points) / d, self.numerator_j(points) / d

    def functions(self):
        """Return N(l_i), N(l_j), D, N(l_i) - D, N(l_j) - D: the order ``inside_values`` takes."""
        return (self.numerator_i, self.numerator_j, self.denominator,
                self.numerator_i_minus_denominator, self.numerator_j_minus_denominator)

    def inside(self, points):
        """Return, for points of P, whether 0 <= l_i <= 1 and 0 <= l_j <= 1."""
        return inside_values(*(f(points) for f in self.functions()))


def inside_values(n_i, n_j, d, n_i_minus_d, n_j_minus_d):
    """
    Return whether 0 <= l_i = N(l_i)/D <= 1 and 0 <= l_j <= 1, from the five values.

    Written with signs rather than divisions: with D > 0, 0 <= N <= D; with D < 0,
    D <= N <= 0; D = 0 (parallel wires) is never inside.
    """
    sign = np.sign(d)
    return ((d != 0.0) & (sign * n_i >= 0.0) & (sign * n_j >= 0.0)
            & (sign * n_i_minus_d <= 0.0) & (sign * n_j_minus_d <= 0.0))


@dataclass(frozen=True, eq=False)
class SeparatingPlanes:
    """
    The separating planes S1, S2, S3 of §3.1, and their mirrors.

    S1 (S2) is the one of the parallel planes C^{N(l_i)=0}, C^{N(l_j)=0}
    (C^{N(l_i)=D}, C^{N(l_j)=D}) that bounds the half-space where both numerators are >= 0
    (both N - D are <= 0), chosen by the paper's test at a point of the first plane; S3 is
    C^{D=0}. These bound the part of the region where D > 0. Where D < 0 the inequalities
    reverse and the other plane of each parallel pair bounds the region: ``s1_mirror`` and
    ``s2_mirror``. §3.1 names only the first three; without the mirrors the §3.2 algorithm
    finds one of the two wedges of the region.
    """

    s1: AffineFunction
    s2: AffineFunction
    s3: AffineFunction
    s1_mirror: AffineFunction
    s2_mirror: AffineFunction

    def planes(self):
        """Return the five planes, S1, S2, S3 first."""
        return (self.s1, self.s2, self.s3, self.s1_mirror, self.s2_mirror)


@dataclass(frozen=True, eq=False)
class Wedge:
    """
    The closed planar cone ``apex + a * first + b * second`` (a, b >= 0) of positions of C.

    The three arrays have shape (3,) for a wedge of the interference region in space, (2,)
    for one lying in a section plane (``interference_lines``). When ``first`` and ``second``
    are parallel it is a ray.
    """

    apex: np.ndarray
    first: np.ndarray
    second: np.ndarray


@dataclass(frozen=True, eq=False)
class InterferenceRegion:
    """
    The positions of C, at this orientation, where the two wires share a point.

    A union of ``wedges`` (two opposite wedges for a GENERAL pair, two opposite rays for a
    PARALLEL pair), or every position when ``everywhere`` (ANTIPARALLEL).
    """

    wedges: tuple = ()
    everywhere: bool = False


@dataclass(frozen=True, eq=False)
class WirePair:
    """Everything §3 says about wires i and j at one orientation."""

    i: int
    j: int
    kind: PairKind
    d: np.ndarray
    e: np.ndarray
    region: InterferenceRegion
    plane: InterferencePlane = None
    constraint_planes: ConstraintPlanes = None
    separating_planes: SeparatingPlanes = None

    @property
    def angle(self):
        """Return the angle in radians between d = A_iA_j and e = R(b_j - b_i)."""
        return math.atan2(np.linalg.norm(np.cross(self.d, self.e)), float(self.d @ self.e))

    @property
    def level(self):
        """Return whether the region lies in a horizontal plane (``region_is_level``)."""
        return bool(region_is_level(self.d, self.e, self.kind.code))


def wire_pairs(robot: WireSet, rotation):
    """Return the WirePair of every pair (i < j) of a robot at orientation ``rotation``."""
    rotated = robot.attachments @ np.asarray(rotation, dtype=float).T
    return [wire_pair(robot.anchors, rotated, i, j) for i, j in robot.pairs]


def wire_pair(anchors, rotated_attachments, i, j):
    """Return the WirePair of wires i, j given A (n, 3) and p = R b (n, 3)."""
    a_i, a_j = anchors[i], anchors[j]
    p_i, p_j = rotated_attachments[i], rotated_attachments[j]
    d, e = a_j - a_i, p_j - p_i
    kind = PAIR_KINDS[pair_kind(d, e)]
    if kind is not PairKind.GENERAL:
        return _parallel_pair(i, j, a_i, a_j, p_i, p_j, d, e, kind)
    constraint = pair_constraint_planes(a_i, a_j, p_i, p_j)
    separating = separating_planes(constraint)
    plane = interference_plane(a_i, p_i, d, e)
    region = interference_region(a_i - p_i, d, e)
    return WirePair(i, j, PairKind.GENERAL, d, e, region, plane, constraint, separating)


def interference_plane(a_i, p_i, d, e):
    """Return P: C such that det(A_j - A_i, B_i - A_i, B_j - A_i) = 0, through A_i - p_i."""
    normal = np.cross(d, e)
    unit = normal / np.linalg.norm(normal)
    offset = float(unit @ (a_i - p_i))
    level = region_is_level(d, e, GENERAL_CODE)
    return InterferencePlane(unit, offset, offset / unit[2] if level else None)


def pair_constraint_planes(a_i, a_j, p_i, p_j):
    """Return the five constraint planes of §3.1 for a GENERAL pair (A_i, A_j, p_i, p_j: (3,))."""
    d, e = a_j - a_i, p_j - p_i
    n = np.cross(d, e)
    # u = C + (p_i - A_i) and v = C + (p_j - A_j); n . (x x y) = y . (n x x).
    n_cross_d = np.cross(n, d)
    numerator_i = AffineFunction(n_cross_d, float((p_j - a_j) @ n_cross_d))
    numerator_j = AffineFunction(n_cross_d, float((p_i - a_i) @ n_cross_d))
    k_cross_n = np.cross(e - d, n)
    denominator = AffineFunction(k_cross_n, float((p_i - a_i) @ k_cross_n))
    return ConstraintPlanes(numerator_i, numerator_j, denominator,
                            numerator_i - denominator, numerator_j - denominator)


def separating_planes(constraint):
    """Select S1, S2, S3 (and the mirrors) among the constraint planes by the test of §3.1."""
    point = _point_on(constraint.numerator_i)
    if constraint.numerator_j(point) >= 0.0:
        s1, s1_mirror = constraint.numerator_i, constraint.numerator_j
    else:
        s1, s1_mirror = constraint.numerator_j, constraint.numerator_i
    point = _point_on(constraint.numerator_i_minus_denominator)
    if constraint.numerator_j_minus_denominator(point) <= 0.0:
        s2 = constraint.numerator_i_minus_denominator
        s2_mirror = constraint.numerator_j_minus_denominator
    else:
        s2 = constraint.numerator_j_minus_denominator
        s2_mirror = constraint.numerator_i_minus_denominator
    return SeparatingPlanes(s1, s2, constraint.denominator, s1_mirror, s2_mirror)


#: The five constraint functions of every GENERAL pair, in the affine coordinates (a, b) of P
#: where ``C = A_i - p_i + a d + b e`` and divided by |d x e|^2: N(l_i) = b + 1, N(l_j) = b,
#: D = a + b, N(l_i) - D = 1 - a, N(l_j) - D = -a. They are the same for every pair
#: (``pair_constraint_planes`` gives them in space; a test checks the correspondence).
AFFINE_CONSTRAINT_PLANES = ConstraintPlanes(
    AffineFunction(np.array([0.0, 1.0]), 1.0), AffineFunction(np.array([0.0, 1.0]), 0.0),
    AffineFunction(np.array([1.0, 1.0]), 0.0), AffineFunction(np.array([-1.0, 0.0]), 1.0),
    AffineFunction(np.array([-1.0, 0.0]), 0.0))


def affine_region():
    """
    Return the interference region in P's affine coordinates by the algorithm of §3.2.

    Step 1 intersects P with the separating planes (lines D_k), steps 2–4 find and connect the
    border pieces (``geometry.arrangement.region_border``). In the coordinates (a, b) of
    ``C = A_i - p_i + a d + b e`` the §3.1 planes are the same five lines for every pair
    (``AFFINE_CONSTRAINT_PLANES``), so the algorithm runs once and every pair's region is the
    image of its result: two wedges, each a vertex with two rays. Returns their (apex, first,
    second) in (a, b); anything but two convex wedges contradicts the paper's analysis and
    raises ArithmeticError.
    """
    constraint = AFFINE_CONSTRAINT_PLANES
    lines = [line_from_coefficients(float(f.gradient[0]), float(f.gradient[1]), f.offset)
             for f in separating_planes(constraint).planes()]
    wedges = []
    for chain in region_border(lines, constraint.inside, RELATIVE_TOLERANCE):
        if len(chain.vertices) != 1 or chain.start_direction is None \
                or chain.end_direction is None:
            raise ArithmeticError(f'§3.2 border is not a wedge: {chain}')
        apex, first, second = (np.array(v) for v in (
            chain.vertices[0], chain.start_direction, chain.end_direction))
        if not constraint.inside(apex + first + second):
            raise ArithmeticError('§3.2 region is not the convex side of its border')
        wedges.append((apex, first, second))
    if len(wedges) != 2:
        raise ArithmeticError(f'§3.2 found {len(wedges)} wedges instead of 2')
    return tuple(wedges)


def interference_region(origin, d, e):
    """
    Return the interference region (§3.2) of a GENERAL pair: two wedges in P.

    The image of ``AFFINE_WEDGES`` by ``C = origin + a d + b e``, with origin = A_i - p_i.
    """
    return InterferenceRegion(tuple(
        Wedge(origin + (a * d + b * e), fa * d + fb * e, sa * d + sb * e)
        for a, b, fa, fb, sa, sb in AFFINE_WEDGES))


@kernel
def regions_into(anchors, rotated, pairs, kinds, levels, wedges):
    """
    Fill, for every pair at one orientation, what ``wire_pair`` says of its region.

    ``rotated`` is R b (n, 3), ``pairs`` (p, 2); per pair: ``kinds`` its PairKind code,
    ``levels`` whether its region lies in a horizontal plane (the paper's eq. (2), or a
    parallel pair with level d), ``wedges`` (p, 2, 9) its two wedges' apex, first and second
    edge (rays for a parallel pair, zeros for an antiparallel one).
    """
    for k in range(len(pairs)):
        i, j = pairs[k, 0], pairs[k, 1]
        a_i, a_j = vector(anchors[i]), vector(anchors[j])
        p_i, p_j = vector(rotated[i]), vector(rotated[j])
        d, e = difference(a_j, a_i), difference(p_j, p_i)
        kinds[k] = pair_kind(d, e)
        levels[k] = region_is_level(d, e, kinds[k])
        wedges[k] = 0.0
        if kinds[k] == ANTIPARALLEL_CODE:
            continue
        if kinds[k] == PARALLEL_CODE:
            _put(wedges[k, 0], difference(a_j, p_i), d, d)
            _put(wedges[k, 1], difference(a_i, p_j), scaled(d, -1.0), scaled(d, -1.0))
            continue
        origin = difference(a_i, p_i)
        for w in range(2):
            a, b, fa, fb, sa, sb = AFFINE_WEDGES[w]
            _put(wedges[k, w], sum_of(origin, sum_of(scaled(d, a), scaled(e, b))),
                 sum_of(scaled(d, fa), scaled(e, fb)), sum_of(scaled(d, sa), scaled(e, sb)))


@kernel(inline=True)
def _put(row, apex, first, second):
    """Write a wedge's apex, first and second edge into a row of 9."""
    for axis in range(3):
        row[axis], row[3 + axis], row[6 + axis] = apex[axis], first[axis], second[axis]


def _parallel_pair(i, j, a_i, a_j, p_i, p_j, d, e, kind):
    """
    Return the WirePair of a pair with d parallel to e (P undefined: always coplanar).

    With ``e = s d``: for s < 0 the wires cross at every C (ANTIPARALLEL). For s > 0 they
    meet only when B_i lies on the line A_iA_j at ``C = A_i - p_i + t d`` with t >= 1 or
    t <= -s, the rays from ``A_j - p_i`` along d and from ``A_i - p_j`` along -d.
    """
    if kind is PairKind.ANTIPARALLEL:
        return WirePair(i, j, PairKind.ANTIPARALLEL, d, e, InterferenceRegion(everywhere=True))
    rays = (Wedge(a_j - p_i, d, d), Wedge(a_i - p_j, -d, -d))
    return WirePair(i, j, PairKind.PARALLEL, d, e, InterferenceRegion(rays))


def _point_on(function):
    gradient = function.gradient
    return -function.offset * gradient / float(gradient @ gradient)


#: ``affine_region()``: (apex, first, second) in (a, b) of the two wedges, as numbers.
AFFINE_WEDGES = tuple(tuple(float(c) for v in wedge for c in v) for wedge in affine_region())


@kernel
def clear_of_region(a_i, a_j, b_i, b_j, rotation, turn, axes, remainder, middle, half, reach,
                    contact, longest_i, longest_j):
    """
    Return whether wires i and j are more than ``contact`` apart for every C of a box and turn.

    The box is ``middle +- half`` (3,) of half diagonal ``reach``; the turns R are those
    within a chord ``turn`` of ``rotation`` (R*, row-major (9,)), with the first-order
    ``axes`` (3, 3) and ``remainder`` of a box of parameters (zeros and 0 for one
    orientation: ``geometry.vectors.turned_bound``); ``a_*`` are the anchors,
    ``b_*`` the attachments in the platform frame; the lengths are at most ``longest_*``.

    With d = A_j - A_i, e = R (b_j - b_i), apex = A_j - R b_i, n = d x e and f = n . (C -
    apex), the wires' lines are ``|f| / |U x V|`` apart (U, V the wires, ``|U x V| <= l_i
    l_j``): clear where ``|f| > contact l_i l_j``, the contact slab of ``workspace``.

    Beside the slab's region: C - apex = alpha d + beta e + gamma n, alpha and beta those of
    C's projection C_P on P (least squares). At C_P the wires' lines meet, at the parameters
    (1 + beta) / g along wire i and beta / g along wire j, g = 1 + alpha + beta, and they
    cross (the region of §3) when alpha, beta >= 0 (g > 0) or alpha, beta <= -1 (g < 0).
    Beyond a border by sigma the meeting point lies off one wire by sigma / |g| of its length,
    so the wires are at least ``|n| sigma / L`` apart (their cross product is g n, L their
    longest length at C_P); at C at least that less |C - C_P| = |f| / |n|, and at least
    ``|f| / (l_i l_j)``: for every f one of the two exceeds the contact when
    ``sigma > contact L (1 + l_i l_j / |n|) / |n|``.

    The ranges of f, alpha and beta over the box and the turns are bounded by interval
    arithmetic on the dot products they are made of. A turn R = T R* by an angle a, of chord
    s >= sin a, moves a vector v to T v with ``|x . (T v - v)| <= s |v x x| + s^2 |v| |x| / 2``,
    whose part in sin a, ``(v x x) . sin(a) k``, is bounded with the box's turn axes where
    that is less (``turned_bound``; the parts of one dot product's change in one bound).
    """
    d = (a_j[0] - a_i[0], a_j[1] - a_i[1], a_j[2] - a_i[2])
    delta = (b_j[0] - b_i[0], b_j[1] - b_i[1], b_j[2] - b_i[2])
    e = rotated(rotation, delta)
    p = rotated(rotation, b_i)
    w = (middle[0] - a_j[0] + p[0], middle[1] - a_j[1] + p[1], middle[2] - a_j[2] + p[2])
    dd, ee = dot(d, d), dot(e, e)
    d_norm, e_norm, p_norm = math.sqrt(dd), math.sqrt(ee), math.sqrt(dot(p, p))
    w_norm = math.sqrt(dot(w, w))
    second = 0.5 * turn * turn
    n = cross(d, e)
    n_norm = math.sqrt(dot(n, n))
    normal = n_norm - turn * e_norm * d_norm  # |n| at least: |d x (T e - e)| <= s |d| |e|
    if normal <= 0.0:
        return False
    # The box's own reach along a vector x: sum |x_a| half_a.
    f = dot(n, w)
    f_width = (_spread(n, half) + turned_bound(sum_of(cross(e, cross(w, d)), cross(p, n)), turn,
                                               axes, remainder)
               + second * (e_norm * _norm(cross(w, d)) + p_norm * n_norm)
               + (turn + second) * e_norm * (reach * d_norm + p_norm * (turn + second) * d_norm))
    lengths = longest_i * longest_j
    if abs(f) - f_width > contact * lengths:
        return True
    x = dot(w, d)
    x_width = (_spread(d, half) + turned_bound(cross(p, d), turn, axes, remainder)
               + second * p_norm * d_norm)
    y = dot(w, e)
    y_width = (_spread(e, half) + reach * (turn + second) * e_norm
               + turned_bound(sum_of(cross(e, w), cross(p, e)), turn, axes, remainder)
               + second * (e_norm * w_norm + p_norm * e_norm)
               + (turn + second) ** 2 * p_norm * e_norm)
    z = dot(e, d)
    z_width = turned_bound(cross(e, d), turn, axes, remainder) + second * e_norm * d_norm
    z_square = max(abs(z - z_width), abs(z + z_width)) ** 2
    denominator = dd * ee - z_square
    if denominator <= 0.0:
        return False
    # alpha = (x |e|^2 - y z) / den, beta = (y |d|^2 - x z) / den, den in [den, dd ee].
    yz_low, yz_high = _product(y, y_width, z, z_width)
    xz_low, xz_high = _product(x, x_width, z, z_width)
    alpha_low, alpha_high = _quotient((x - x_width) * ee - yz_high, (x + x_width) * ee - yz_low,
                                      denominator, dd * ee)
    beta_low, beta_high = _quotient((y - y_width) * dd - xz_high, (y + y_width) * dd - xz_low,
                                    denominator, dd * ee)
    slab = contact * lengths / normal
    longest = max(longest_i, longest_j) + slab
    sigma = contact * longest * (1.0 + lengths / normal) / normal
    meeting_low, meeting_high = 1.0 + alpha_low + beta_low, 1.0 + alpha_high + beta_high
    if meeting_low > 0.0:
        return alpha_high < -sigma or beta_high < -sigma
    if meeting_high < 0.0:
        return alpha_low > -1.0 + sigma or beta_low > -1.0 + sigma
    return False


@kernel(inline=True)
def _norm(v):
    """Return |v|."""
    return math.sqrt(dot(v, v))


@kernel(inline=True)
def _spread(v, half):
    """Return the half range of v . C over the box of half widths ``half``."""
    return abs(v[0]) * half[0] + abs(v[1]) * half[1] + abs(v[2]) * half[2]


@kernel(inline=True)
def _product(a, a_width, b, b_width):
    """Return the range of (a +- a_width) (b +- b_width)."""
    first, second = (a - a_width) * (b - b_width), (a - a_width) * (b + b_width)
    third, fourth = (a + a_width) * (b - b_width), (a + a_width) * (b + b_width)
    return (min(min(first, second), min(third, fourth)),
            max(max(first, second), max(third, fourth)))


@kernel(inline=True)
def _quotient(low, high, smallest, largest):
    """Return the range of [low, high] / [smallest, largest], the divisor positive."""
    return (min(low / smallest, low / largest), max(high / smallest, high / largest))
