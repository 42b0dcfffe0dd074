"""
Geometry that knows nothing of wires.

Vectors, rotations, segment distances, line arrangements, polygons, triangulation, and the
numerical tolerances of the whole core.
"""
