"""
The section Z = z of the workspace at a fixed orientation, as drawn in the paper's Fig. 1.

- The length-limit workspace section: the positions (x, y) of C where every wire length lies
  in [min, max]. Wire i contributes an annulus centred on (A_i - R b_i)_xy; the section is the
  intersection of the annuli (shapely). Circles become polygons with ``arc_segments``
  vertices: the outer circles inscribed, the inner circles circumscribed, so the polygon lies
  inside the exact section and its border is within ``arc_error`` of it.
- The interference lines of every pair (``wires.interference_lines``).
- The sections of the end-effector and obstacle interference regions of every wire
  (``bodies.sections``, §4).
- The interference-free cells: the workspace section minus those regions, cut by the
  interference lines. A planner that keeps C in one cell never carries two wires through each
  other, nor a wire through the end-effector or an obstacle, at this orientation.
  Interference lines that end inside a cell do not split it; they are the cell's
  ``barriers``, which a path inside the cell must still go around.
- Cells and fragments. The faces above are of the polygon inside the exact section; the
  same faces of the polygon around it (outer circles circumscribed, inner ones inscribed)
  are where they may meet, within ``arc_error`` of the border. Faces of one outer face are
  not proved apart: the largest is a *cell*, the others its *fragments*; cells are proved
  separate from each other, as the 3-D workspace's are.
"""

from dataclasses import dataclass
import math

import numpy as np
from shapely.geometry import box, LineString, MultiPolygon, Point, Polygon
from shapely.ops import polygonize, unary_union

from wire_interference.analysis.robot import WireRobot
from wire_interference.bodies.sections import obstacle_section, platform_section
from wire_interference.geometry.shapes import as_multipolygon
from wire_interference.geometry.tolerances import MIN_EXTENT_SPAN, RELATIVE_TOLERANCE
from wire_interference.wires.interference_lines import pair_sections

#: Polygon vertices per full circle of an annulus (the arc resolution).
ARC_SEGMENTS = 256
#: Margin added around the workspace section by the default extent, as a fraction of its span.
EXTENT_MARGIN = 0.1


@dataclass(frozen=True, eq=False)
class Cell:
    """One interference-free cell: a polygon, and the barriers (lines, points) inside it."""

    polygon: Polygon
    barriers: tuple = ()


@dataclass(frozen=True, eq=False)
class SectionAnalysis:
    """Everything drawn in Fig. 1 for one height and orientation."""

    z: float
    rotation: np.ndarray
    extent: tuple
    workspace: MultiPolygon
    arc_error: float
    pair_sections: tuple
    cells: tuple
    fragments: tuple = ()
    platform_regions: tuple = ()
    obstacle_regions: tuple = ()

    def locate(self, point):
        """
        Return the index of the cell that contains (x, y), or None.

        None means outside the workspace section, or on an interference line or a cell border
        (within RELATIVE_TOLERANCE of the extent's diagonal).
        """
        target = Point(float(point[0]), float(point[1]))
        xmin, xmax, ymin, ymax = self.extent
        tolerance = RELATIVE_TOLERANCE * math.hypot(xmax - xmin, ymax - ymin)
        for index, cell in enumerate(self.cells):
            if not cell.polygon.contains(target):
                continue
            edges = [cell.polygon.boundary, *cell.barriers]
            if any(edge.distance(target) <= tolerance for edge in edges):
                return None
            return index
        return None

    def place(self, point):
        """
        Return where (x, y) lies, in words.

        ``cell k``, ``fragment k`` (not proved separate from a cell), ``outside`` the
        workspace section, ``in a body region`` (a wire meets the end-effector or an obstacle
        there) or ``on a line`` (an interference line or a cell's border, within ``locate``'s
        tolerance).
        """
        index = self.locate(point)
        if index is not None:
            return f'cell {index}'
        target = Point(float(point[0]), float(point[1]))
        for number, fragment in enumerate(self.fragments):
            if fragment.polygon.contains(target):
                return f'fragment {number} (not proved separate)'
        xmin, xmax, ymin, ymax = self.extent
        tolerance = RELATIVE_TOLERANCE * math.hypot(xmax - xmin, ymax - ymin)
        if self.workspace.distance(target) > tolerance:
            return 'outside'
        regions = [polygons for _, polygons in self.platform_regions]
        regions += [polygons for _, _, polygons in self.obstacle_regions]
        if any(region.distance(target) <= 0.0 for region in regions if not region.is_empty):
            return 'in a body region'
        return 'on a line'


def analyse_section(robot: WireRobot, rotation, z: float, extent: tuple = None,
                    arc_segments: int = ARC_SEGMENTS) -> SectionAnalysis:
    """
    Return the SectionAnalysis of ``robot`` at orientation ``rotation`` (3, 3) and height z.

    ``platform_regions`` holds (wire, polygons) per wire when the robot has an end-effector
    model, ``obstacle_regions`` (wire, obstacle name, polygons). ``extent`` (xmin, xmax,
    ymin, ymax) is the window of the output: interference lines, regions and cells are exact
    and clipped to it. By default it is the workspace section's
    bounding box grown by EXTENT_MARGIN of its span on each side.
    """
    rotation = np.asarray(rotation, dtype=float)
    workspace, arc_error = workspace_section(robot, rotation, z, arc_segments)
    if extent is None:
        extent = default_extent(robot, rotation, workspace)
    sections = pair_sections(robot, rotation, z)
    platform = tuple((wire, platform_section(robot, rotation, z, extent, wire))
                     for wire in range(robot.wire_count) if robot.platform is not None)
    obstacles = tuple((wire, obstacle.name,
                       obstacle_section(robot, rotation, z, extent, wire, obstacle))
                      for obstacle in robot.obstacles for wire in range(robot.wire_count))
    excluded = unary_union([r for _, r in platform] + [r for _, _, r in obstacles])
    outer, _ = workspace_section(robot, rotation, z, arc_segments, around=True)
    cells, fragments = interference_free_cells(workspace, sections, extent, excluded, outer)
    return SectionAnalysis(z, rotation, tuple(extent), workspace, arc_error, sections, cells,
                           fragments, platform, obstacles)


def workspace_section(robot, rotation, z, arc_segments=ARC_SEGMENTS, around=False):
    """
    Return (polygons, arc_error): the length-limit workspace section at height z.

    The polygons lie inside the exact section, within ``arc_error`` of it; with ``around``,
    they hold it (the outer circles circumscribed, the inner ones inscribed).
    """
    rotated = robot.attachments @ rotation.T
    centres = robot.anchors - rotated
    inner_factor = 1.0 / math.cos(math.pi / arc_segments)
    outer_factor = inner_factor if around else 1.0
    if around:
        inner_factor = 1.0
    region = None
    arc_error = 0.0
    for k in range(robot.wire_count):
        height = z - centres[k, 2]
        outer_squared = robot.max_lengths[k] ** 2 - height ** 2
        if outer_squared < 0.0:
            return MultiPolygon(), arc_error
        outer = math.sqrt(outer_squared)
        annulus = _regular_polygon(centres[k, :2], outer * outer_factor, arc_segments)
        arc_error = max(arc_error, outer * (1.0 - math.cos(math.pi / arc_segments)))
        inner_squared = robot.min_lengths[k] ** 2 - height ** 2
        if inner_squared > 0.0:
            inner = math.sqrt(inner_squared)
            annulus = annulus.difference(
                _regular_polygon(centres[k, :2], inner * inner_factor, arc_segments))
            arc_error = max(arc_error, inner * (inner_factor - 1.0))
        region = annulus if region is None else region.intersection(annulus)
        if region.is_empty:
            return MultiPolygon(), arc_error
    return as_multipolygon(region), arc_error


def default_extent(robot, rotation, workspace):
    """Return the workspace's bounds grown by EXTENT_MARGIN, or the anchors' when empty."""
    if workspace.is_empty:
        centres = robot.anchors - robot.attachments @ rotation.T
        reach = float(robot.max_lengths.max())
        xmin, ymin = centres[:, :2].min(axis=0) - reach
        xmax, ymax = centres[:, :2].max(axis=0) + reach
    else:
        xmin, ymin, xmax, ymax = workspace.bounds
    margin = EXTENT_MARGIN * max(xmax - xmin, ymax - ymin, MIN_EXTENT_SPAN * robot.scale)
    return (xmin - margin, xmax + margin, ymin - margin, ymax + margin)


def clip_piece(piece, extent):
    """Return the part of a LinePiece inside the extent as ((x0, y0), (x1, y1)), or None."""
    t0, t1 = piece.t_min, piece.t_max
    for axis, (low, high) in enumerate(((extent[0], extent[1]), (extent[2], extent[3]))):
        start, step = piece.point[axis], piece.direction[axis]
        if step == 0.0:
            if not low <= start <= high:
                return None
            continue
        a, b = sorted(((low - start) / step, (high - start) / step))
        t0, t1 = max(t0, a), min(t1, b)
    if t0 > t1:
        return None
    return tuple(piece.at(t0)), tuple(piece.at(t1))


def wedge_polygon(wedge, extent):
    """Return a Wedge in x, y clipped to the extent as a shapely Polygon (exact in the box)."""
    xmin, xmax, ymin, ymax = extent
    corners = [(xmin, ymin), (xmax, ymin), (xmax, ymax), (xmin, ymax)]
    turn = 1.0 if _cross(wedge.first, wedge.second) > 0.0 else -1.0
    # The wedge (angle below 180 degrees) is the intersection of two half-planes.
    for normal in (turn * np.array([-wedge.first[1], wedge.first[0]]),
                   turn * np.array([wedge.second[1], -wedge.second[0]])):
        corners = _clip_half_plane(corners, normal, float(normal @ wedge.apex))
        if len(corners) < 3:
            return Polygon()
    return Polygon(corners)


def _cross(a, b):
    return float(a[0] * b[1] - a[1] * b[0])


def _clip_half_plane(points, normal, offset):
    """Clip a convex polygon to {x : normal . x >= offset} (Sutherland–Hodgman)."""
    points = np.asarray(points, dtype=float)
    clipped = []
    for k, current in enumerate(points):
        previous = points[k - 1]
        a = float(normal @ previous) - offset
        b = float(normal @ current) - offset
        if (a >= 0.0) != (b >= 0.0):
            clipped.append(tuple(previous + a / (a - b) * (current - previous)))
        if b >= 0.0:
            clipped.append(tuple(current))
    return clipped


def interference_geometry(sections, extent):
    """Return (lines, points, regions) of all pair sections, clipped to the extent."""
    lines, points, regions = [], [], []
    window = box(extent[0], extent[2], extent[1], extent[3])
    for section in sections:
        for piece in section.pieces:
            clipped = clip_piece(piece, extent)
            if clipped is not None and clipped[0] != clipped[1]:
                lines.append(LineString(clipped))
        points.extend(Point(*p) for p in section.points if window.covers(Point(*p)))
        regions.extend(wedge_polygon(wedge, extent) for wedge in section.regions)
    return lines, points, regions


def interference_free_cells(workspace, sections, extent, excluded=None, outer=None):
    """
    Split the workspace section by the interference lines: (cells, fragments) (module doc).

    Two-dimensional interference regions lying in the section plane, and ``excluded`` (a
    shapely geometry, for example end-effector interference regions), are removed first.
    With a pair whose wires cross everywhere there is no interference-free cell. ``outer``
    holds the exact section (``workspace_section``'s ``around``): faces of one face of it
    are not proved apart; None: the workspace's own faces.
    """
    if workspace.is_empty or any(section.everywhere for section in sections):
        return (), ()
    lines, points, regions = interference_geometry(sections, extent)
    free = workspace.intersection(box(extent[0], extent[2], extent[1], extent[3]))
    removed = unary_union(regions + ([excluded] if excluded is not None else []))
    if not removed.is_empty:
        free = free.difference(removed)
    if free.is_empty:
        return (), ()
    faces = []
    for face in polygonize(unary_union([free.boundary] + lines)):
        if not free.contains(face.representative_point()):
            continue
        inside = [line.intersection(face).difference(face.boundary) for line in lines]
        barriers = [g for g in inside if not g.is_empty and g.length > 0.0]
        barriers += [p for p in points if face.contains(p)]
        faces.append(Cell(face, tuple(barriers)))
    faces.sort(key=lambda cell: -cell.polygon.area)
    around = workspace if outer is None else outer
    if not removed.is_empty:
        around = around.difference(removed)
    groups = [g for g in polygonize(unary_union([around.boundary] + lines))
              if around.contains(g.representative_point())]
    cells, fragments, seen = [], [], set()
    for face in faces:
        point = face.polygon.representative_point()
        group = next((k for k, g in enumerate(groups) if g.contains(point)), None)
        if group is None or group not in seen:
            cells.append(face)
            seen.add(group)
        else:
            fragments.append(face)
    return tuple(cells), tuple(fragments)


def _regular_polygon(centre, radius, segments):
    angles = np.linspace(0.0, 2.0 * math.pi, segments, endpoint=False)
    ring = np.column_stack([centre[0] + radius * np.cos(angles),
                            centre[1] + radius * np.sin(angles)])
    return Polygon(ring)
