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
  the wire touches the body (``bodies.interference``), 0 when it does.
"""

from dataclasses import dataclass

import numpy as np

from wire_interference.bodies.interference import body_interference
from wire_interference.geometry.segments import segment_distances
from wire_interference.geometry.tolerances import RELATIVE_TOLERANCE
from wire_interference.geometry.vectors import cross, dot
from wire_interference.wires.pair import PairKind


@dataclass(frozen=True)
class BodyRow:
    """
    A body that every wire is checked against: the end-effector or one obstacle.

    ``label`` names it in the statuses' keys (``end_effector``, ``obstacle.<name>``);
    ``obstacle`` is the obstacle's name, None for the end-effector.
    """

    label: str
    obstacle: str = None


class PoseReport:
    """
    The figures of one pose, for n wires, p pairs (in ``robot.pairs`` order) and b bodies.

    ``attachment_points`` (n, 3); ``lengths`` and ``length_margins`` (n,); ``pair_distances``
    and ``pair_interfering`` (p,); ``body_interfering`` and ``body_margins`` (b, n), row k
    for ``body_rows[k]`` (the end-effector first, then the obstacles).
    ``pair_margins`` and ``pair_kinds`` (p,; kinds as PairKind codes) are computed when first
    read.
    """

    def __init__(self, evaluator, position, rotated, points, lengths, length_margins,
                 pair_distances, body_interfering, body_margins):
        self._evaluator, self._position, self._rotated = evaluator, position, rotated
        self._translational = None
        self.attachment_points = points
        self.lengths = lengths
        self.length_margins = length_margins
        self.pair_distances = pair_distances
        self.pair_interfering = pair_distances <= evaluator.contact
        self.body_interfering = body_interfering
        self.body_margins = body_margins

    @property
    def body_rows(self):
        """Return the BodyRow of each row of ``body_interfering`` and ``body_margins``."""
        return self._evaluator.body_rows

    def _translational_margins(self):
        """Return (margins, kinds) of the pairs, computed once."""
        if self._translational is None:
            self._translational = self._evaluator.pair_margins(self._position, self._rotated)
        return self._translational

    @property
    def pair_margins(self):
        """Return the translational margins of the pairs."""
        return self._translational_margins()[0]

    @property
    def pair_kinds(self):
        """Return the kinds of the pairs at this orientation (PairKind codes)."""
        return self._translational_margins()[1]

    @property
    def within_limits(self):
        """Return, per wire, whether its length lies within its limits."""
        return self.length_margins >= 0.0

    @property
    def interfering(self):
        """Return True when any pair, or any wire with the end-effector or an obstacle, is."""
        return bool(self.pair_interfering.any() or self.body_interfering.any())

    @property
    def min_margin(self):
        """
        Return the smallest margin of the pose: lengths, pairs, end-effector and obstacles.

        Translational margins of pairs are never below their wire distances and are left out.
        """
        value = min(self.length_margins.min(), self.pair_distances.min())
        if self.body_margins.size:
            value = min(value, self.body_margins.min())
        return float(value)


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
        #: The bodies of ``PoseReport.body_interfering`` and ``body_margins``, by row.
        self.body_rows = (((BodyRow('end_effector'),) if robot.platform is not None else ())
                          + tuple(BodyRow(f'obstacle.{o.name}', o.name)
                                  for o in robot.obstacles))
        # Shared by every report of a robot without bodies, hence read-only.
        self._no_bodies = (np.zeros((0, robot.wire_count), dtype=bool),
                           np.zeros((0, robot.wire_count)))
        for empty in self._no_bodies:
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
        return PoseReport(self, position, rotated, points, lengths, length_margins,
                          distances - self.robot.wire_diameter,
                          *self._bodies(position, rotation, points))

    def _bodies(self, position, rotation, points):
        """Return (interfering, margins), (b, n), of every wire against every body."""
        if not self.body_rows:
            return self._no_bodies
        results = []
        if self._platform is not None:
            results.append(self._platform.evaluate((self._anchors - position) @ rotation))
        results += [region.evaluate(points) for region in self._obstacles]
        return np.array([r[0] for r in results]), np.array([r[1] for r in results])

    def pair_margins(self, position, rotated):
        """
        Return the distance from C to every pair's region, and the pairs' kinds (codes).

        The region is two wedges, or two rays for a parallel pair.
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
        kinds = np.where(antiparallel, PairKind.ANTIPARALLEL.code,
                         np.where(degenerate, PairKind.PARALLEL.code, PairKind.GENERAL.code))
        return np.where(antiparallel, 0.0, wedges), kinds


def _wedge_distances(offset, first, second, normal, area, degenerate):
    """Distance of points at ``offset`` from the apex to the wedges apex + cone(first, second)."""
    a = dot(cross(offset, second), normal) / area
    b = dot(cross(first, offset), normal) / area
    inside = (a >= 0.0) & (b >= 0.0) & ~degenerate
    height = np.abs(dot(offset, normal)) / np.sqrt(area)
    return np.where(inside, height, np.minimum(_ray_distances(offset, first),
                                               _ray_distances(offset, second)))


def _ray_distances(offset, direction):
    t = np.maximum(dot(offset, direction) / dot(direction, direction), 0.0)
    gap = offset - t[:, None] * direction
    return np.sqrt(dot(gap, gap))
