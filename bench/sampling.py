"""
The sampling baseline of the section benchmark, written for the benchmark only.

It grids the section plane at a fixed step and, for each pair, marks the grid edges where the
coplanarity determinant of the two wires changes sign while both wire parameters, at the
edge's middle, lie in [0, 1]: the way tools in the field find interference lines by sampling.
"""

import numpy as np


def sampled_crossings(robot, rotation, z, extent, step):
    """Return {pair index: (k, 2) array of edge midpoints where the wires meet}."""
    xmin, xmax, ymin, ymax = extent
    xs = np.arange(xmin, xmax + step, step)
    ys = np.arange(ymin, ymax + step, step)
    grid_x, grid_y = np.meshgrid(xs, ys)
    rotated = robot.attachments @ np.asarray(rotation).T
    found = {}
    for k, (i, j) in enumerate(robot.pairs):
        a_i, a_j = robot.anchors[i], robot.anchors[j]
        d = a_j - a_i
        p_i, p_j = rotated[i] - a_i, rotated[j] - a_i
        # det(d, B_i - A_i, B_j - A_i) with B = (x, y, z) + p, expanded in x and y.
        u = np.stack([grid_x + p_i[0], grid_y + p_i[1], np.full_like(grid_x, z + p_i[2])])
        w = np.stack([grid_x + p_j[0], grid_y + p_j[1], np.full_like(grid_x, z + p_j[2])])
        determinant = (d[0] * (u[1] * w[2] - u[2] * w[1]) + d[1] * (u[2] * w[0] - u[0] * w[2])
                       + d[2] * (u[0] * w[1] - u[1] * w[0]))
        points = []
        for axis in (0, 1):
            first = determinant[:-1, :] if axis == 0 else determinant[:, :-1]
            second = determinant[1:, :] if axis == 0 else determinant[:, 1:]
            rows, columns = np.nonzero(np.sign(first) != np.sign(second))
            x = xs[columns] + (0.0 if axis == 0 else 0.5 * step)
            y = ys[rows] + (0.5 * step if axis == 0 else 0.0)
            points.append(np.column_stack([x, y]))
        candidates = np.concatenate(points)
        if len(candidates):
            found[k] = candidates[_meets(robot, rotated, i, j, candidates, z)]
    return found


def _meets(robot, rotated, i, j, points, z):
    """Whether both wire parameters of the wires' closest points lie in [0, 1]."""
    c = np.column_stack([points, np.full(len(points), z)])
    a_i, a_j = robot.anchors[i], robot.anchors[j]
    u, v = c + rotated[i] - a_i, c + rotated[j] - a_j
    r = a_i - a_j
    uu, vv, uv = (u * u).sum(1), (v * v).sum(1), (u * v).sum(1)
    ur, vr = u @ r, v @ r
    denominator = uu * vv - uv * uv
    with np.errstate(divide='ignore', invalid='ignore'):
        s = (uv * vr - vv * ur) / denominator
        t = (uu * vr - uv * ur) / denominator
    return (s >= 0.0) & (s <= 1.0) & (t >= 0.0) & (t <= 1.0)
