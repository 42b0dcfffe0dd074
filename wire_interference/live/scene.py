"""
What the monitor draws, as plain geometry (the node turns it into RViz markers).

- ``pose_scene``: per pose, the wires coloured by state and the end-effector at its pose,
  and the look-ahead: C's extrapolated path, clear up to the time to interference;
- ``section_scene``: per orientation and height, the interference lines and the length-limit
  workspace outline at the current Z and at each requested height. It is recomputed only when
  the orientation turns by more than SECTION_REFRESH_ANGLE or Z moves by more than
  SECTION_REFRESH_HEIGHT (a display tolerance: margins and states are exact at every pose).
  End-effector and obstacle regions are left out of it (``wire-interference section`` draws
  them); the obstacles themselves are drawn.
"""

import dataclasses
from dataclasses import dataclass

import numpy as np

from wire_interference.analysis.section import (default_extent, interference_geometry,
                                                workspace_section)
from wire_interference.analysis.states import interference_states, State
from wire_interference.geometry.rotation import rotation_angle_between
from wire_interference.geometry.tolerances import SECTION_REFRESH_ANGLE, SECTION_REFRESH_HEIGHT
from wire_interference.wires.interference_lines import pair_sections


@dataclass(frozen=True, eq=False)
class PoseScene:
    """
    Wires (n, 2, 3) with a state code each; the end-effector's edges and triangles.

    ``lookahead`` (k, 3): C's path over the look-ahead's horizon, a State per point
    (``lookahead_states``): CLEAR up to the time to interference, INTERFERING after it.
    ``labels``, with the tension analysis on: each wire's tension at its middle, (point (3,),
    text) pairs.
    """

    wires: np.ndarray
    wire_states: np.ndarray
    platform_edges: np.ndarray = None
    platform_triangles: np.ndarray = None
    platform_state: State = State.CLEAR
    lookahead: np.ndarray = None
    lookahead_states: np.ndarray = None
    labels: tuple = ()


@dataclass(frozen=True, eq=False)
class SectionScene:
    """Per height: z, interference segments (k, 2, 3), points (p, 3), outline (m, 2, 3)."""

    heights: tuple
    lines: tuple
    points: tuple
    outlines: tuple


@dataclass(frozen=True, eq=False)
class SectionKey:
    """What the section markers last drawn were for: R (3, 3), Z, and the time (s)."""

    rotation: np.ndarray
    z: float
    time: float


def section_outdated(key, rotation, z):
    """
    Return whether the section markers drawn for ``key`` (None: none yet) are outdated.

    They are when the orientation turned by more than SECTION_REFRESH_ANGLE or Z moved by more
    than SECTION_REFRESH_HEIGHT since.
    """
    if key is None:
        return True
    return (rotation_angle_between(key.rotation, rotation) > SECTION_REFRESH_ANGLE
            or abs(z - key.z) > SECTION_REFRESH_HEIGHT)


def section_due(key, now, period):
    """Return whether outdated section markers drawn for ``key`` may be redrawn at ``now``."""
    return key is None or now - key.time >= period


def pose_scene(robot, update, warning_distance, approach=None):
    """
    Return the PoseScene of a PoseUpdate (and of its look-ahead's Approach, if any).

    A wire takes the worst state of its pairs and bodies, INTERFERING when its length is
    outside its limits; the end-effector the worst state of the wires against it (its row
    of the report's bodies, the first one).
    """
    scene = _pose_scene(robot, update, warning_distance)
    if approach is None:
        return scene
    # C moves on a straight line: clear from its start to where interference would begin,
    # interfering from there to its end.
    start, end = approach.positions[0], approach.positions[-1]
    if approach.time >= approach.horizon:
        points, states = np.array([start, end]), np.array([State.CLEAR] * 2)
    else:
        at = start + (approach.time / approach.horizon) * (end - start)
        points = np.array([start, at, at, end])
        states = np.array([State.CLEAR, State.CLEAR, State.INTERFERING, State.INTERFERING])
    return dataclasses.replace(scene, lookahead=points, lookahead_states=states)


def _pose_scene(robot, update, warning_distance):
    report = update.report
    states = np.full(robot.wire_count, State.CLEAR)
    for k, (i, j) in enumerate(robot.pairs):
        states[i] = max(states[i], update.pair_states[k])
        states[j] = max(states[j], update.pair_states[k])
    bodies = interference_states(report.body_interfering, report.body_margins,
                                 warning_distance)
    states = np.maximum(states, bodies.max(axis=0, initial=State.CLEAR))
    outside = report.length_margins < 0.0
    states = np.where(outside & (states < State.INTERFERING), State.INTERFERING, states)
    wires = np.stack([robot.anchors, report.attachment_points], axis=1)
    labels = _tension_labels(robot, update, wires)
    if robot.platform is None:
        return PoseScene(wires, states, labels=labels)
    move = update.rotation, update.position
    edges = robot.platform.edges @ move[0].T + move[1]
    triangles = robot.platform.triangles @ move[0].T + move[1]
    return PoseScene(wires, states, edges, triangles, State(bodies[0].max()), labels=labels)


def _tension_labels(robot, update, wires):
    """Return each wire's tension label at its middle ('-': no distribution), or ()."""
    if update.tension_state is None:
        return ()
    tensions = update.tensions
    middles = wires.mean(axis=1)
    return tuple((middles[k], f'{name}: ' + ('-' if tensions is None
                                             else f'{tensions[k]:.0f} N'))
                 for k, name in enumerate(robot.wire_names))


def section_scene(robot, rotation, heights):
    """Return the SectionScene of an orientation at the given heights."""
    lines, points, outlines = [], [], []
    for z in heights:
        workspace, _ = workspace_section(robot, rotation, z)
        extent = default_extent(robot, rotation, workspace)
        sections = pair_sections(robot, rotation, z)
        segments, isolated, _ = interference_geometry(sections, extent)
        lines.append(_lifted([np.asarray(s.coords) for s in segments], z))
        points.append(np.array([[p.x, p.y, z] for p in isolated]).reshape(-1, 3))
        rings = [ring for polygon in workspace.geoms
                 for ring in (polygon.exterior, *polygon.interiors)]
        outlines.append(_lifted([_ring_segments(np.asarray(r.coords)) for r in rings], z))
    return SectionScene(tuple(heights), tuple(lines), tuple(points), tuple(outlines))


def _ring_segments(coords):
    return np.stack([coords[:-1], coords[1:]], axis=1).reshape(-1, 2)


def _lifted(polylines, z):
    """Stack 2-D segment endpoints (pairs of rows) and lift them to height z: (k, 2, 3)."""
    if not polylines:
        return np.zeros((0, 2, 3))
    flat = np.concatenate([p.reshape(-1, 2) for p in polylines])
    flat = np.column_stack([flat, np.full(len(flat), z)])
    return flat.reshape(-1, 2, 3)
