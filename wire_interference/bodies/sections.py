"""
Cross-sections Z = z of the end-effector and obstacle interference regions (§4), exact.

At a fixed orientation every constraint plane of §4 (``interference.body_constraint_planes``)
is a plane of positions of C, so its trace on Z = z is a line, and the border of the region's
section lies on those lines. The lines cut the extent into the faces of their arrangement
(shapely noding and polygonize); each face is wholly inside or outside the region, which an
exact test at one interior point decides (the same test as the per-pose check). The union of
the inside faces is the section, exact within the extent. Parts of a region without area in
the section (a wire sliding exactly within the plane of a facet that does not carry its
attachment) are not drawn; the per-pose check reports them.
"""

import numpy as np
from shapely.geometry import box, MultiPolygon
from shapely.ops import polygonize, unary_union

from wire_interference.bodies.interference import (body_constraint_planes, body_interference,
                                                   convex_region_halfspaces)
from wire_interference.geometry.shapes import as_multipolygon, clipped_line


def platform_section(robot, rotation, z, extent, wire):
    """Return the section of the end-effector interference region of one wire (polygons)."""
    return _section(*_frame(robot, rotation, wire, None), z, extent)


def obstacle_section(robot, rotation, z, extent, wire, obstacle):
    """Return the section of the interference region of one wire with one obstacle."""
    return _section(*_frame(robot, rotation, wire, obstacle), z, extent)


def region_halfspaces(robot, rotation, wire, obstacle=None):
    """
    Return (gradients (k, 3), constants (k,)): the region is ``g . C + c <= 0`` for all rows.

    The region of one wire with a convex end-effector (``obstacle`` None) or obstacle, at
    orientation ``rotation`` (``interference.convex_region_halfspaces``); None where that
    gives None (a non-convex body, or an anchor within the tolerance of a facet's plane).
    """
    body, apex, linear, offset = _frame(robot, rotation, wire, obstacle)
    halfspaces = convex_region_halfspaces(apex, body)
    return None if halfspaces is None else _in_positions(*halfspaces, linear, offset)


def _frame(robot, rotation, wire, obstacle):
    """
    Return (body, apex, linear, offset) of one wire's region.

    The wire is fixed at ``apex`` in the body's frame and its free end is q = linear C + offset.
    """
    rotation = np.asarray(rotation, dtype=float)
    if obstacle is None:
        # In the platform frame the anchor is seen at q = R^T (A_j - C) = -R^T C + R^T A_j.
        return (robot.platform, robot.attachments[wire], -rotation.T,
                rotation.T @ robot.anchors[wire])
    # The wire's free end is B_j = C + R b_j, in the base frame of the obstacle.
    return obstacle.body, robot.anchors[wire], np.eye(3), rotation @ robot.attachments[wire]


def _in_positions(normals, offsets, linear, offset):
    """Return (g, c): the planes ``normals . q = offsets``, q = linear C + offset, as g . C + c."""
    # normal . (linear C + offset) = offset_q  ->  g . C + c = 0 with g = linear^T normal.
    return normals @ linear, normals @ offset - offsets


def _section(body, apex, linear, offset, z, extent):
    """Section at height z of {C : linear C + offset in the region of (apex, body)}."""
    xmin, xmax, ymin, ymax = extent
    window = box(xmin, ymin, xmax, ymax)
    gradients, constants = _in_positions(*body_constraint_planes(apex, body), linear, offset)
    constants = constants + gradients[:, 2] * z
    segments = [clipped_line(g[0], g[1], c, window)
                for g, c in zip(gradients, constants)]
    linework = unary_union([window.boundary] + [s for s in segments if s is not None])
    faces = [face for face in polygonize(linework) if face.area > 0.0]
    if not faces:
        return MultiPolygon()
    points = np.array([face.representative_point().coords[0] for face in faces])
    positions = np.column_stack([points, np.full(len(points), z)])
    queries = positions @ linear.T + offset
    interfering, _ = body_interference(body, apex[None, :]).evaluate(queries[:, None, :])
    inside = [face for face, flag in zip(faces, interfering[:, 0]) if flag]
    return as_multipolygon(unary_union(inside)) if inside else MultiPolygon()
