"""JSON documents of the CLI (the layout is documented in the README)."""

import math

from wire_interference.rotation import matrix_to_quaternion
from wire_interference.section import clip_piece, wedge_polygon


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
        'cells': [_cell_entry(cell) for cell in analysis.cells],
    }
    if euler is not None:
        document['euler_zxz_degrees'] = _floats(euler)
    return document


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
