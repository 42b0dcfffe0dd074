"""
Everything about one pose, for all wires and pairs at once: lengths, distances, margins.

``PoseEvaluator`` precomputes what depends on the geometry only; ``evaluate`` then does a
fixed, small number of numpy operations over all pairs and wires (the per-pose path of the
monitor and of ``wire-interference check``).

Figures, all in the frame's units:

- length margin of wire i: ``min(l_i - l_min, l_max - l_i)``, negative outside the limits;
- wire distance of a pair: the distance between the two wire segments minus
  ``wire_diameter``; the pair is *interfering* when it is at most RELATIVE_TOLERANCE x the
  robot's scale (contact);
- translational margin of a pair: the distance from C to the pair's interference region at
  the current orientation (§3): how far the platform can translate before the wires meet; 0
  for a pair crossing everywhere. It is never below the wire distance (the wires' points
  move by at most the translation), so it decides no state and no minimum margin, and it is
  computed when first read (diagnostics, ``check``) rather than at every pose;
- end-effector and obstacle margins of a wire: the distance the platform can translate before
  the wire touches the body (``body_interference``), 0 when it does.
"""

import numpy as np

from wire_interference.bodies.interference import body_interference
from wire_interference.geometry.tolerances import RELATIVE_TOLERANCE
from wire_interference.geometry.vectors import clip, cross, dot
from wire_interference.wires.pair import PairKind

#: Names of the pair kinds of ``PoseReport.pair_kinds``, as in ``wire_pair.PairKind``.
PAIR_KINDS = tuple(kind.value for kind in PairKind)


class PoseReport:
    """
    The figures of one pose; pair arrays follow ``robot.pairs``.

    ``pair_margins`` and ``pair_kinds`` (indices of PAIR_KINDS: general, parallel,
    antiparallel at this orientation) are computed when first read. ``platform_*`` are None
    without an end-effector model; ``obstacle_*`` have one row per obstacle.
    """

    def __init__(self, evaluator, position, rotated, points, lengths, length_margins,
                 pair_distances, bodies):
        self._evaluator, self._position, self._rotated = evaluator, position, rotated
        self._margins = None
        self.attachment_points = points
        self.lengths = lengths
        self.length_margins = length_margins
        self.pair_distances = pair_distances
        self.pair_interfering = pair_distances <= evaluator.contact
        (self.platform_interfering, self.platform_margins, self.obstacle_interfering,
         self.obstacle_margins) = bodies

    @property
    def pair_margins(self):
        """Return the translational margins of the pairs."""
        if self._margins is None:
            self._margins = self._evaluator.pair_margins(self._position, self._rotated)
        return self._margins[0]

    @property
    def pair_kinds(self):
        """Return the kinds of the pairs at this orientation (indices of PAIR_KINDS)."""
        self.pair_margins
        return self._margins[1]

    @property
    def within_limits(self):
        """Return, per wire, whether its length lies within its limits."""
        return self.length_margins >= 0.0

    @property
    def interfering(self):
        """Return True when any pair, or any wire with the end-effector or an obstacle, is."""
        platform = self.platform_interfering
        return bool(self.pair_interfering.any() or self.obstacle_interfering.any()
                    or (platform is not None and platform.any()))


class PoseEvaluator:
    """The per-pose computations of one robot (see the module documentation)."""

    def __init__(self, robot):
        self.robot = robot
        pairs = np.array(robot.pairs, dtype=int).reshape(-1, 2)
        self.first, self.second = pairs[:, 0], pairs[:, 1]
        self.contact = RELATIVE_TOLERANCE * robot.scale
        self._anchors = robot.anchors
        self._pair_starts = (robot.anchors[self.first], robot.anchors[self.second])
        self._d = robot.anchors[self.second] - robot.anchors[self.first]
        self._d_norm = np.linalg.norm(self._d, axis=1)
        self._platform = (None if robot.platform is None
                          else body_interference(robot.platform, robot.attachments))
        self._obstacles = [body_interference(o.body, robot.anchors) for o in robot.obstacles]
        # Shared by every report of a robot without obstacles, hence read-only.
        self._no_obstacles = (np.zeros((0, robot.wire_count), dtype=bool),
                              np.zeros((0, robot.wire_count)))
        for empty in self._no_obstacles:
            empty.flags.writeable = False

    def evaluate(self, position, rotation):
        """Return the PoseReport of C = ``position`` (3,) at orientation ``rotation`` (3, 3)."""
        position = np.asarray(position, dtype=float)
        rotated = self.robot.attachments @ np.asarray(rotation, dtype=float).T
        points = position + rotated
        wires = points - self._anchors
        lengths = np.sqrt(dot(wires, wires))
        length_margins = np.minimum(lengths - self.robot.min_lengths,
                                    self.robot.max_lengths - lengths)
        distances = segment_distances(self._pair_starts[0], wires[self.first],
                                      self._pair_starts[1], wires[self.second])
        bodies = self._bodies(position, rotation, points)
        return PoseReport(self, position, rotated, points, lengths, length_margins,
                          distances - self.robot.wire_diameter, bodies)

    def _bodies(self, position, rotation, points):
        platform_interfering = platform_margins = None
        if self._platform is not None:
            seen = (self._anchors - position) @ rotation
            platform_interfering, platform_margins = self._platform.evaluate(seen)
        if not self._obstacles:
            return (platform_interfering, platform_margins, *self._no_obstacles)
        results = [region.evaluate(points) for region in self._obstacles]
        return (platform_interfering, platform_margins, np.array([r[0] for r in results]),
                np.array([r[1] for r in results]))

    def pair_margins(self, position, rotated):
        """
        Return the distance from C to every pair's region, and the pairs' kinds.

        The region is two wedges, or two rays for a parallel pair; kinds index PAIR_KINDS.
        """
        first, second, d = self.first, self.second, self._d
        e = rotated[second] - rotated[first]
        normal = cross(d, e)
        area = dot(normal, normal)
        e_norm = np.sqrt(dot(e, e))
        degenerate = area <= (RELATIVE_TOLERANCE * self._d_norm * e_norm) ** 2
        antiparallel = degenerate & (dot(d, e) < 0.0)
        safe_area = np.where(degenerate, 1.0, area)
        near = position - (self._anchors[second] - rotated[first])
        far = position - (self._anchors[first] - rotated[second])
        wedges = np.minimum(_wedge_distances(near, d, e, normal, safe_area, degenerate),
                            _wedge_distances(far, -d, -e, normal, safe_area, degenerate))
        kinds = np.where(antiparallel, 2, np.where(degenerate, 1, 0))
        return np.where(antiparallel, 0.0, wedges), kinds


def segment_distances(starts_a, vectors_a, starts_b, vectors_b):
    """
    Return the distances between segments ``s + t v`` (t in [0, 1]) of two arrays, row-wise.

    Closest points after Ericson (Real-Time Collision Detection, 5.1.9): the lines' closest
    point, then the clamping that handles the segments' ends, parallel segments and segments
    of zero length.
    """
    r = starts_a - starts_b
    a = dot(vectors_a, vectors_a)
    e = dot(vectors_b, vectors_b)
    b = dot(vectors_a, vectors_b)
    c = dot(vectors_a, r)
    f = dot(vectors_b, r)
    point_a, point_b = a <= 1e-300, e <= 1e-300
    a_safe, e_safe = np.where(point_a, 1.0, a), np.where(point_b, 1.0, e)
    # The closest point of the two lines, from cross products: accurate to eps / angle even
    # for nearly parallel segments, where a e - b^2 would lose everything to cancellation.
    normal = cross(vectors_a, vectors_b)
    area = dot(normal, normal)
    general = area > 0.0
    s = np.where(general, clip(dot(cross(vectors_b, r), normal) / np.where(general, area, 1.0),
                               0.0, 1.0), 0.0)
    t = (b * s + f) / e_safe
    s = np.where(t < 0.0, clip(-c / a_safe, 0.0, 1.0),
                 np.where(t > 1.0, clip((b - c) / a_safe, 0.0, 1.0), s))
    t = clip(t, 0.0, 1.0)
    # Zero-length segments: a point against a segment, or two points.
    s = np.where(point_a, 0.0, np.where(point_b, clip(-c / a_safe, 0.0, 1.0), s))
    t = np.where(point_b, 0.0, np.where(point_a, clip(f / e_safe, 0.0, 1.0), t))
    gap = r + s[:, None] * vectors_a - t[:, None] * vectors_b
    return np.sqrt(dot(gap, gap))


def _wedge_distances(offset, u, v, normal, area, degenerate):
    """Distance of points at ``offset`` from the apex to the wedges apex + cone(u, v)."""
    a = dot(cross(offset, v), normal) / area
    b = dot(cross(u, offset), normal) / area
    inside = (a >= 0.0) & (b >= 0.0) & ~degenerate
    height = np.abs(dot(offset, normal)) / np.sqrt(area)
    return np.where(inside, height, np.minimum(_ray_distances(offset, u),
                                               _ray_distances(offset, v)))


def _ray_distances(offset, direction):
    t = np.maximum(dot(offset, direction) / dot(direction, direction), 0.0)
    gap = offset - t[:, None] * direction
    return np.sqrt(dot(gap, gap))
