"""Small shapely helpers shared by the section modules."""

import numpy as np
from shapely.geometry import LineString, MultiPolygon, Polygon


def as_multipolygon(geometry):
    """Return the polygons of a shapely geometry as a MultiPolygon (empty if none)."""
    polygons = [g for g in getattr(geometry, 'geoms', [geometry])
                if isinstance(g, Polygon) and not g.is_empty]
    return MultiPolygon(polygons) if polygons else MultiPolygon()


def clipped_line(a, b, c, window):
    """Return the part of the line a x + b y + c = 0 inside the window, or None."""
    norm = np.hypot(a, b)
    if norm == 0.0:
        return None
    normal = np.array([a, b]) / norm
    xmin, ymin, xmax, ymax = window.bounds
    centre = np.array([0.5 * (xmin + xmax), 0.5 * (ymin + ymax)])
    reach = float(np.hypot(xmax - xmin, ymax - ymin))
    foot = centre - (normal @ centre + c / norm) * normal
    along = np.array([-normal[1], normal[0]])
    line = LineString([foot - reach * along, foot + reach * along]).intersection(window)
    return None if line.is_empty or line.length == 0.0 else line
