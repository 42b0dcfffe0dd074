"""JSON documents of the CLI (the layout is documented in the README)."""

import math

import numpy as np

from wire_interference.analysis.section import clip_piece, wedge_polygon
from wire_interference.analysis.states import (interference_states, length_states, LengthState,
                                               State, TensionState)
from wire_interference.analysis.total_workspace import TotalLeaf
from wire_interference.analysis.workspace import WorkspaceLeaf
from wire_interference.geometry.rotation import matrix_to_quaternion
from wire_interference.wires.pair import PAIR_KINDS


def check_document(robot, report, position, rotation, warning_distance, capacity=None):
    """
    Return the JSON-ready dict of one pose (``wire-interference check``).

    ``capacity``: the pose's ``tensions.capacity.Capacity``, None when the analysis is off
    (then the document has no ``tensions``: nothing changes without it).
    """
    # The translational margin is never below the distance: the distance decides warnings.
    pair_states = interference_states(report.pair_interfering, report.pair_distances,
                                      warning_distance)
    lengths = length_states(report.length_margins, warning_distance)
    wires = []
    for k, name in enumerate(robot.wire_names):
        wire = {'wire': k, 'name': name, 'length': float(report.lengths[k]),
                'min_length': float(robot.min_lengths[k]),
                'max_length': float(robot.max_lengths[k]),
                'length_margin': float(report.length_margins[k]),
                'length_state': LengthState(lengths[k]).label}
        obstacles = []
        for row, body in enumerate(report.body_rows):
            entry = _body_entry(report.body_interfering[row, k], report.body_margins[row, k],
                                warning_distance)
            if body.obstacle is None:
                wire['platform'] = entry
            else:
                obstacles.append(dict(entry, obstacle=body.obstacle))
        wire['obstacles'] = obstacles
        wires.append(wire)
    pairs = [{'wires': [i, j], 'name': robot.pair_name(i, j),
              'kind': PAIR_KINDS[report.pair_kinds[p]].value,
              'distance': float(report.pair_distances[p]),
              'margin': float(report.pair_margins[p]), 'state': State(pair_states[p]).label}
             for p, (i, j) in enumerate(robot.pairs)]
    document = {
        'frame_id': robot.frame_id,
        'position': _floats(position),
        'quaternion': _floats(matrix_to_quaternion(rotation)),
        'warning_distance': warning_distance,
        'interference': report.interfering,
        'within_limits': bool(report.within_limits.all()),
        'min_margin': report.min_margin,
        'wires': wires,
        'pairs': pairs,
    }
    if capacity is not None:
        document['tensions'] = tension_entry(robot, capacity)
    return document


def tension_entry(robot, capacity):
    """Return the JSON-ready dict of a pose's Capacity: state, margins (N), wires, tensions."""
    state = TensionState(capacity.state)
    names = robot.wire_names
    return {
        'state': state.label,
        'capacity_margin': _finite_or_none(capacity.margin),
        'static_margin': _finite_or_none(capacity.static_margin),
        'at_max_tension': [names[k] for k in capacity.at_max],
        'at_min_tension': [names[k] for k in capacity.at_min],
        'tensions': None if capacity.tensions is None else _floats(capacity.tensions),
    }


def path_document(robot, report, resolution):
    """Return the JSON-ready dict of a PathReport (``wire-interference path``)."""
    violations = []
    for v in report.violations:
        entry = {'segment': v.segment, 'fraction': v.fraction,
                 'position': _floats(v.position), 'quaternion': _floats(v.quaternion),
                 'kind': v.kind.label, 'subject': v.subject, 'value': _finite_or_none(v.value)}
        if v.wires is not None:
            entry['wires'] = list(v.wires)
        elif v.wire is not None:
            entry['wire'] = v.wire
        if v.obstacle is not None:
            entry['obstacle'] = v.obstacle
        if v.fraction_end is not None:
            entry['fraction_end'] = v.fraction_end
        entry['clear_until'] = v.clear_until
        violations.append(entry)
    return {
        'frame_id': robot.frame_id,
        'valid': report.valid,
        'certified': report.certified,
        'resolution': resolution,
        'violations': violations,
        'violations_left_out': report.violations_left_out,
        'min_margin': _finite_or_none(report.min_margin),
        'min_margin_at': {'segment': report.min_margin_at[0],
                          'fraction': report.min_margin_at[1]},
        'segments_checked': report.segments_checked,
        'pieces': report.pieces,
    }


def _body_entry(interfering, margin, warning_distance):
    state = State(int(interference_states(interfering, margin, warning_distance)))
    return {'state': state.label, 'margin': float(margin)}


def section_document(robot, analysis, euler=None):
    """Return the JSON-ready dict of a SectionAnalysis (``wire-interference section``)."""
    document = {
        'frame_id': robot.frame_id,
        'z': analysis.z,
        'quaternion': _floats(matrix_to_quaternion(analysis.rotation)),
        'extent': _floats(analysis.extent),
        'wire_names': list(robot.wire_names),
        'workspace': [_ring(p.exterior) for p in analysis.workspace.geoms],
        'workspace_holes': [[_ring(h) for h in p.interiors] for p in analysis.workspace.geoms],
        'workspace_arc_error': analysis.arc_error,
        'interference_lines': [_pair_entry(robot, s, analysis.extent)
                               for s in analysis.pair_sections],
        'platform_regions': [_region_entry(robot, wire, polygons)
                             for wire, polygons in analysis.platform_regions],
        'obstacle_regions': [dict(_region_entry(robot, wire, polygons), obstacle=name)
                             for wire, name, polygons in analysis.obstacle_regions],
        'cells': [_cell_entry(cell) for cell in analysis.cells],
        'fragments': [_cell_entry(fragment) for fragment in analysis.fragments],
    }
    if euler is not None:
        document['euler_zxz_degrees'] = _floats(euler)
    return document


def workspace_document(robot, analysis, euler=None):
    """Return the JSON-ready dict of a WorkspaceAnalysis (``wire-interference workspace``)."""
    leaves = analysis.leaves
    document = {
        'frame_id': robot.frame_id,
        'quaternion': _floats(matrix_to_quaternion(analysis.rotation)),
        'box': _floats(analysis.box),
        'resolution': analysis.resolution,
        'seconds': analysis.seconds,
        'leaf_count': int(len(leaves['class'])),
        'leaf_counts': {leaf.label: int(np.count_nonzero(leaves['class'] == leaf))
                        for leaf in WorkspaceLeaf},
        'volumes': dict(analysis.volumes),
        'crossing_everywhere': list(analysis.crossing_everywhere),
        'cells': [_part_entry(cell) for cell in analysis.cells],
        'fragments': [_part_entry(fragment) for fragment in analysis.fragments],
    }
    if euler is not None:
        document['euler_zxz_degrees'] = _floats(euler)
    return document


def total_workspace_document(robot, analysis):
    """Return the JSON-ready dict of a TotalWorkspace (``wire-interference total-workspace``)."""
    leaves, orientations = analysis.leaves, analysis.orientations
    return {
        'frame_id': robot.frame_id,
        'orientations': {
            'description': orientations.description,
            'kind': ('euler_box', 'tilt_cone')[orientations.kind],
            'lower_degrees': _floats(np.degrees(orientations.lower)),
            'upper_degrees': _floats(np.degrees(orientations.upper)),
            'base_quaternion': _floats(matrix_to_quaternion(orientations.base)),
            'spread_degrees': math.degrees(orientations.spread)},
        'box': _floats(analysis.box),
        'resolution': analysis.resolution,
        'angle_resolution_degrees': math.degrees(analysis.angle_resolution),
        'seconds': analysis.seconds,
        'evaluations': analysis.evaluations,
        'leaf_count': int(len(leaves['class'])),
        'leaf_counts': {leaf.label: int(np.count_nonzero(leaves['class'] == leaf))
                        for leaf in TotalLeaf},
        'volumes': dict(analysis.volumes),
        'cells': [_part_entry(cell) for cell in analysis.cells],
        'fragments': [_part_entry(fragment) for fragment in analysis.fragments],
    }


def _part_entry(part):
    """Return the JSON-ready dict of a workspace's cell or fragment (``octree.Cell``)."""
    return {'volume': part.volume, 'volume_upper': part.volume_upper,
            'bounds': _floats(part.bounds), 'point': _floats(part.point),
            'pieces': int(len(part.pieces))}


def _pair_entry(robot, section, extent):
    segments, unbounded = [], []
    for piece in section.pieces:
        clipped = clip_piece(piece, extent)
        if clipped is None:
            continue
        segments.append([_floats(clipped[0]), _floats(clipped[1])])
        unbounded.append([math.isinf(piece.t_min), math.isinf(piece.t_max)])
    return {
        'wires': [section.i, section.j],
        'name': robot.pair_name(section.i, section.j),
        'kind': section.kind.value,
        'everywhere': section.everywhere,
        'segments': segments,
        'segment_is_ray': unbounded,
        'exact': [{'point': _floats(p.point), 'direction': _floats(p.direction),
                   't_min': _finite_or_none(p.t_min), 't_max': _finite_or_none(p.t_max)}
                  for p in section.pieces],
        'points': [_floats(p) for p in section.points],
        'regions': [{'apex': _floats(w.apex), 'first': _floats(w.first),
                     'second': _floats(w.second),
                     'polygon': _polygon_ring(wedge_polygon(w, extent))}
                    for w in section.regions],
    }


def _region_entry(robot, wire, polygons):
    return {
        'wire': wire,
        'name': robot.wire_names[wire],
        'polygons': [_ring(p.exterior) for p in polygons.geoms],
        'holes': [[_ring(h) for h in p.interiors] for p in polygons.geoms],
        'area': polygons.area,
    }


def _cell_entry(cell):
    parts = list(_parts(cell.barriers))
    return {
        'polygon': _ring(cell.polygon.exterior),
        'holes': [_ring(h) for h in cell.polygon.interiors],
        'area': cell.polygon.area,
        'barriers': [_ring(b) for b in parts if b.geom_type == 'LineString'],
        'barrier_points': [[b.x, b.y] for b in parts if b.geom_type == 'Point'],
    }


def _parts(geometries):
    for geometry in geometries:
        yield from getattr(geometry, 'geoms', [geometry])


def _polygon_ring(polygon):
    return [] if polygon.is_empty else _ring(polygon.exterior)


def _ring(ring):
    return [_floats(xy) for xy in ring.coords]


def _floats(values):
    return [float(v) for v in values]


def _finite_or_none(value):
    return None if math.isinf(value) else float(value)
