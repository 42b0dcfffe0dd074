"""
Triangles of a simple polygon, for the non-convex facets of a polyhedron (§4).

GEOS's constrained Delaunay triangulation when shapely has it (2.1 and later, the pinned
venv); ear clipping otherwise (Ubuntu 24.04's python3-shapely is 2.0), bounded to
``MAX_EAR_CLIPPING_CORNERS`` corners since it takes time cubic in them.
"""

from fractions import Fraction

import shapely
from shapely.geometry import Polygon

from wire_interference.errors import InputError
from wire_interference.geometry.tolerances import TURN_BOUND, UNDERFLOW

#: Products of lengths above this are normal numbers with room to spare: the bound holds.
_NO_UNDERFLOW = UNDERFLOW / TURN_BOUND

#: Largest polygon ear clipping is asked to cut (a few seconds of work at most).
MAX_EAR_CLIPPING_CORNERS = 256


def polygon_triangles(corners, parameter, index):
    """Return index triples into ``corners`` (k, 2 tuples) that tile the simple polygon."""
    if hasattr(shapely, 'constrained_delaunay_triangles'):
        lookup = {xy: k for k, xy in enumerate(corners)}
        pieces = shapely.constrained_delaunay_triangles(Polygon(corners)).geoms
        return [tuple(lookup[xy] for xy in piece.exterior.coords[:3]) for piece in pieces]
    if len(corners) > MAX_EAR_CLIPPING_CORNERS:
        raise InputError(parameter, f'non-convex facet {index} has {len(corners)} corners: '
                                    f'more than {MAX_EAR_CLIPPING_CORNERS} need shapely 2.1 '
                                    '(constrained Delaunay), or split the facet')
    return ear_clipping(corners)


def ear_clipping(corners):
    """
    Return index triples into ``corners`` that tile the simple polygon, by ear clipping.

    An ear is a convex corner whose triangle holds no other corner (on its border counts);
    cutting one leaves a simple polygon, and a simple polygon always has one. Collinear
    corners are cut last as triangles of zero area, which the caller drops.
    """
    order = list(range(len(corners)))
    if _signed_area([corners[k] for k in order]) < 0:
        order.reverse()
    triangles = []
    while len(order) > 3:
        ear = _ear(corners, order, strict=True)
        if ear is None:
            ear = _ear(corners, order, strict=False)
        if ear is None:
            raise ValueError('no ear: the polygon is not simple')
        triangles.append((order[ear - 1], order[ear], order[(ear + 1) % len(order)]))
        order.pop(ear)
    triangles.append(tuple(order))
    return triangles


def _ear(corners, order, strict):
    for k in range(len(order)):
        a, b, c = (corners[order[m % len(order)]] for m in (k - 1, k, k + 1))
        turn = _turn(a, b, c)
        if turn < 0 or (strict and turn == 0):
            continue
        others = (corners[order[m]] for m in range(len(order))
                  if m not in (k, (k - 1) % len(order), (k + 1) % len(order)))
        if not any(_inside(p, a, b, c) for p in others if p not in (a, b, c)):
            return k
    return None


def _turn(a, b, c):
    """
    Return the sign (-1, 0, 1) of the turn a -> b -> c, exactly.

    In floating point when the result is far enough from zero for its sign to be right
    (Shewchuk's bound for this determinant, products clear of underflow); otherwise in
    rationals, so that nearly collinear corners or coordinates of 1e-200 are never misread.
    """
    left = (b[0] - a[0]) * (c[1] - b[1])
    right = (b[1] - a[1]) * (c[0] - b[0])
    determinant = left - right
    magnitude = abs(left) + abs(right)
    if abs(determinant) > TURN_BOUND * magnitude and magnitude > _NO_UNDERFLOW:
        return 1 if determinant > 0.0 else -1
    (ax, ay), (bx, by), (cx, cy) = ((Fraction(x), Fraction(y)) for x, y in (a, b, c))
    exact = (bx - ax) * (cy - by) - (by - ay) * (cx - bx)
    return (exact > 0) - (exact < 0)


def _inside(p, a, b, c):
    """Whether p lies in the counter-clockwise triangle abc, border included."""
    return _turn(a, b, p) >= 0 and _turn(b, c, p) >= 0 and _turn(c, a, p) >= 0


def _signed_area(corners):
    """Return twice the signed area of the ring, in rationals (its sign decides the order)."""
    return sum(Fraction(x0) * Fraction(y1) - Fraction(x1) * Fraction(y0)
               for (x0, y0), (x1, y1) in zip(corners, corners[1:] + corners[:1]))
