"""
A sampled estimate of the positions of C free for every orientation of a set: the oracle.

It shares no code with the analyses it judges: its own rotations, segment distances,
coplanarity determinants and body test, in numpy. Positions are drawn uniformly in a box;
orientations are a grid of the set. A position is *free* when, at every orientation of the
grid, every length lies within its limits, no two wires are within contact and no wire
enters the end-effector, and no pair of wires *changes sides* between two neighbouring
orientations of the grid while the closest points of their lines lie within both wires (the
wires passed through each other between them). The fraction of free positions estimates the
truth; its Wilson interval bounds the estimate's sampling error (not the grid's, which only
overestimates the free set: a violation between grid orientations is missed).
"""

import math

import numpy as np


def rotation_zxz(psi, theta, phi):
    """Return Rz(psi) Rx(theta) Rz(phi) (radians), (3, 3)."""
    def about_z(a):
        return np.array([[math.cos(a), -math.sin(a), 0.0], [math.sin(a), math.cos(a), 0.0],
                         [0.0, 0.0, 1.0]])
    about_x = np.array([[1.0, 0.0, 0.0], [0.0, math.cos(theta), -math.sin(theta)],
                        [0.0, math.sin(theta), math.cos(theta)]])
    return about_z(psi) @ about_x @ about_z(phi)


def axis_angle(axis, angle):
    """Return the rotation by ``angle`` about the unit ``axis`` (Rodrigues)."""
    x, y, z = axis
    cross = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + math.sin(angle) * cross + (1.0 - math.cos(angle)) * cross @ cross


def euler_grid(centre_degrees, spread_degrees, count):
    """
    Return (rotations (g, 3, 3), neighbours (e, 2)): a grid of an Euler box, ``count`` per angle.

    Each angle within its spread of the centre's (degrees); neighbours differ by one step of
    one angle.
    """
    axes = [np.radians(np.linspace(c - s, c + s, count if s > 0 else 1))
            for c, s in zip(centre_degrees, spread_degrees)]
    shape = tuple(len(a) for a in axes)
    rotations = np.array([rotation_zxz(axes[0][i], axes[1][j], axes[2][k])
                          for i in range(shape[0]) for j in range(shape[1])
                          for k in range(shape[2])])
    return rotations, _grid_neighbours(shape, np.ones(shape, dtype=bool))


def cone_grid(base, tilt_degrees, yaw_degrees, count):
    """
    Return (rotations, neighbours) of a tilt cone with a yaw range, on a grid.

    R = base exp([tx, ty, 0]) Rz(gamma): (tx, ty) on a count x count grid of the square of
    the tilt, those within the disk, gamma on ``count`` steps of the yaw range.
    """
    tilt, yaw = math.radians(tilt_degrees), math.radians(yaw_degrees)
    steps = np.linspace(-tilt, tilt, count)
    yaws = np.linspace(-yaw, yaw, count if yaw > 0 else 1)
    shape = (len(steps), len(steps), len(yaws))
    kept = np.zeros(shape, dtype=bool)
    rotations = []
    for i, tx in enumerate(steps):
        for j, ty in enumerate(steps):
            angle = math.hypot(tx, ty)
            if angle > tilt * (1.0 + 1e-12):
                continue
            turn = np.eye(3) if angle == 0.0 else axis_angle((tx / angle, ty / angle, 0.0), angle)
            for k, gamma in enumerate(yaws):
                kept[i, j, k] = True
                rotations.append(base @ turn @ rotation_zxz(gamma, 0.0, 0.0))
    return np.array(rotations), _grid_neighbours(shape, kept)


def _grid_neighbours(shape, kept):
    """Return the pairs of kept grid points one step apart, as indices among the kept."""
    index = np.full(shape, -1)
    index[kept] = np.arange(kept.sum())
    pairs = []
    for axis in range(3):
        first = [slice(None)] * 3
        second = [slice(None)] * 3
        first[axis], second[axis] = slice(0, -1), slice(1, None)
        a, b = index[tuple(first)].ravel(), index[tuple(second)].ravel()
        both = (a >= 0) & (b >= 0)
        pairs.append(np.column_stack([a[both], b[both]]))
    return np.concatenate(pairs).reshape(-1, 2)


def _segment_distances(p, u, q, v):
    """Return the distances between segments p + s u and q + t v (rows, (m, 3) each)."""
    r = p - q
    a, e = np.einsum('ij,ij->i', u, u), np.einsum('ij,ij->i', v, v)
    b, c, f = (np.einsum('ij,ij->i', u, v), np.einsum('ij,ij->i', u, r),
               np.einsum('ij,ij->i', v, r))
    denominator = a * e - b * b
    s = np.where(denominator > 1e-18 * a * e, (b * f - c * e) / np.maximum(denominator, 1e-300),
                 0.0)
    s = np.clip(s, 0.0, 1.0)
    t = (b * s + f) / e
    low, high = t < 0.0, t > 1.0
    s = np.where(low, np.clip(-c / a, 0.0, 1.0),
                 np.where(high, np.clip((b - c) / a, 0.0, 1.0), s))
    t = np.clip(t, 0.0, 1.0)
    gap = r + s[:, None] * u - t[:, None] * v
    return np.sqrt(np.einsum('ij,ij->i', gap, gap))


def _line_parameters(p, u, q, v):
    """Return (s, t) of the closest points of the lines p + s u and q + t v."""
    r = p - q
    a, e = np.einsum('ij,ij->i', u, u), np.einsum('ij,ij->i', v, v)
    b, c, f = (np.einsum('ij,ij->i', u, v), np.einsum('ij,ij->i', u, r),
               np.einsum('ij,ij->i', v, r))
    denominator = np.maximum(a * e - b * b, 1e-300)
    return (b * f - c * e) / denominator, (a * f - b * c) / denominator


def _facets(body):
    """Return (normals (f, 3), offsets (f,)) of a convex body's outward facets, from vertices."""
    normals, offsets = [], []
    centre = body.vertices.mean(axis=0)
    for facet in body.facets:
        corners = body.vertices[list(facet)]
        normal = np.cross(corners[1] - corners[0], corners[2] - corners[0])
        normal /= np.linalg.norm(normal)
        if normal @ (corners[0] - centre) < 0.0:
            normal = -normal
        normals.append(normal)
        offsets.append(normal @ corners[0])
    return np.array(normals), np.array(offsets)


def _enters(apexes, ends, normals, offsets, slack):
    """
    Return, per row, whether the segment from ``apexes`` to ``ends`` enters a convex body.

    Cyrus–Beck: the part of the segment inside every facet's half-space, [0, t_out]; it
    enters when that part reaches beyond its apex by more than ``slack`` of its length and
    the apex lies on the body (or the segment crosses it anywhere, for an apex off it).
    """
    direction = ends - apexes
    t_in, t_out = np.zeros(len(apexes)), np.ones(len(apexes))
    for normal, offset in zip(normals, offsets):
        height = apexes @ normal - offset
        speed = direction @ normal
        with np.errstate(divide='ignore', invalid='ignore'):
            t = -height / speed
        leaving, entering = speed > 0.0, speed < 0.0
        t_out = np.where(leaving, np.minimum(t_out, t), t_out)
        t_in = np.where(entering, np.maximum(t_in, t), t_in)
        outside = (speed == 0.0) & (height > 0.0)
        t_out = np.where(outside, -1.0, t_out)
    return t_out - t_in > slack


def free_positions(robot, rotations, neighbours, points, bodies=True):
    """Return whether each point (n, 3) is free for every orientation (module documentation)."""
    n = robot.wire_count
    pairs = np.array(robot.pairs)
    contact = 1e-9 * robot.scale
    free = np.ones(len(points), dtype=bool)
    signs = np.zeros((len(rotations), len(points), len(pairs)), dtype=np.int8)
    inside = np.zeros((len(rotations), len(points), len(pairs)), dtype=bool)
    facets = _facets(robot.platform) if bodies and robot.platform is not None else None
    for g, rotation in enumerate(rotations):
        ends = points[:, None, :] + (robot.attachments @ rotation.T)[None, :, :]  # (m, n, 3)
        lengths = np.linalg.norm(ends - robot.anchors[None, :, :], axis=2)
        free &= np.all((lengths >= robot.min_lengths) & (lengths <= robot.max_lengths), axis=1)
        for k, (i, j) in enumerate(pairs):
            p = np.broadcast_to(robot.anchors[i], (len(points), 3))
            q = np.broadcast_to(robot.anchors[j], (len(points), 3))
            u, v = ends[:, i] - p, ends[:, j] - q
            free &= _segment_distances(p, u, q, v) > contact
            s, t = _line_parameters(p, u, q, v)
            inside[g, :, k] = (s >= 0.0) & (s <= 1.0) & (t >= 0.0) & (t <= 1.0)
            signs[g, :, k] = np.sign(np.einsum('ij,ij->i', q - p, np.cross(u, v)))
        if facets is not None:
            # In the platform frame: the wire from its attachment to the anchor seen there.
            seen = (robot.anchors[None, :, :] - points[:, None, :]) @ rotation
            for w in range(n):
                apexes = np.broadcast_to(robot.attachments[w], (len(points), 3))
                free &= ~_enters(apexes, seen[:, w], *facets, 1e-9)
    for a, b in neighbours:
        crossed = (signs[a] * signs[b] < 0) & inside[a] & inside[b]
        free &= ~crossed.any(axis=1)
    return free


def estimate(robot, rotations, neighbours, box, count, seed=0, bodies=True, z=2.576):
    """
    Return (volume, low, high): the sampled free volume in ``box`` and its Wilson interval.

    ``count`` points drawn uniformly in the box (x0, y0, z0, x1, y1, z1); ``z`` the normal
    quantile of the interval (99 % by default).
    """
    lower, upper = np.array(box[:3]), np.array(box[3:])
    points = lower + np.random.default_rng(seed).random((count, 3)) * (upper - lower)
    hits = int(free_positions(robot, rotations, neighbours, points, bodies).sum())
    volume = float(np.prod(upper - lower))
    share = hits / count
    centre = (share + z * z / (2 * count)) / (1 + z * z / count)
    half = z * math.sqrt(share * (1 - share) / count + z * z / (4 * count * count)) / (
        1 + z * z / count)
    return volume * share, volume * max(centre - half, 0.0), volume * min(centre + half, 1.0)
