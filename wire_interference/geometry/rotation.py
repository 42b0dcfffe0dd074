"""
Orientation of the end-effector: the rotation matrix R of the paper (§2).

R maps platform-frame components to base-frame components: ``B_i = C + R b_i``.
Two inputs are accepted:

- a quaternion ``(x, y, z, w)`` (the order of geometry_msgs/Quaternion), normalised;
- the paper's Euler angles ``(psi, theta, phi)`` in degrees, z-x-z convention:
  ``R = Rz(psi) @ Rx(theta) @ Rz(phi)``.
"""

import math

import numpy as np

from wire_interference.errors import InputError
from wire_interference.geometry.jit import kernel


#: What ``quaternion_problem`` finds: nothing, or why the quaternion is no rotation.
(QUATERNION_OK, QUATERNION_NOT_FINITE, QUATERNION_ZERO, QUATERNION_NOT_UNIT) = range(4)


def quaternion_to_matrix(quaternion, parameter='quaternion', max_norm_error=math.inf):
    """
    Return R for a quaternion ``(x, y, z, w)``.

    A non-finite or zero quaternion is rejected. Any other is normalised, unless its norm
    differs from 1 by more than ``max_norm_error`` (the monitor uses this to refuse garbage
    poses).
    """
    try:
        x, y, z, w = (float(v) for v in quaternion)
    except (TypeError, ValueError):
        raise InputError(parameter, 'expected 4 numbers (x, y, z, w)') from None
    problem = quaternion_problem(x, y, z, w, max_norm_error)
    if problem != QUATERNION_OK:
        raise InputError(parameter, quaternion_message(problem, (x, y, z, w), max_norm_error))
    rotation = np.empty(9)
    quaternion_matrix_into(x, y, z, w, rotation)
    return rotation.reshape(3, 3)


def quaternion_message(problem, quaternion, max_norm_error):
    """Return the text of a ``quaternion_problem`` code for this quaternion."""
    if problem == QUATERNION_NOT_FINITE:
        return f'non-finite component in {[float(v) for v in quaternion]}'
    if problem == QUATERNION_ZERO:
        return 'zero quaternion is not a rotation'
    norm = math.hypot(*(float(v) for v in quaternion))
    return f'norm {norm:.6g} differs from 1 by more than {max_norm_error:g}'


@kernel(inline=True)
def quaternion_problem(x, y, z, w, max_norm_error):
    """Return QUATERNION_OK, or the code of what keeps (x, y, z, w) from being a rotation."""
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z) and math.isfinite(w)):
        return QUATERNION_NOT_FINITE
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if norm == 0.0:
        return QUATERNION_ZERO
    if abs(norm - 1.0) > max_norm_error:
        return QUATERNION_NOT_UNIT
    return QUATERNION_OK


@kernel(inline=True)
def quaternion_matrix_into(x, y, z, w, out):
    """Write R of the quaternion (x, y, z, w), normalised, row-major into ``out`` (9,)."""
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    out[0], out[1], out[2] = 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)
    out[3], out[4], out[5] = 2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)
    out[6], out[7], out[8] = 2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)


def euler_zxz_to_matrix(psi_deg, theta_deg, phi_deg, parameter='euler'):
    """Return R = Rz(psi) Rx(theta) Rz(phi) for angles in degrees (Merlet's convention)."""
    angles = np.asarray([psi_deg, theta_deg, phi_deg], dtype=float)
    if not np.all(np.isfinite(angles)):
        raise InputError(parameter, f'non-finite angle in {angles.tolist()}')
    psi, theta, phi = np.radians(angles)
    return _rz(psi) @ _rx(theta) @ _rz(phi)


def matrix_to_quaternion(rotation):
    """Return the unit quaternion ``(x, y, z, w)`` with ``w >= 0`` of a rotation matrix."""
    m = np.asarray(rotation, dtype=float)
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, s / 4]
    elif m[0, 0] >= m[1, 1] and m[0, 0] >= m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [s / 4, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif m[1, 1] >= m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 1] + m[1, 0]) / s, s / 4, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, s / 4, (m[1, 0] - m[0, 1]) / s]
    q = np.asarray(q) / np.linalg.norm(q)
    return q if q[3] >= 0.0 else -q


def quaternion_product(a, b):
    """Return the product a b of two quaternions (x, y, z, w): b first, then a."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz])


def rotation_angle_between(first, second):
    """Return the angle in radians of the rotation taking ``first`` to ``second``."""
    relative = np.asarray(first).T @ np.asarray(second)
    x, y, z, w = matrix_to_quaternion(relative)
    return 2.0 * math.atan2(math.sqrt(x * x + y * y + z * z), abs(w))


def _rz(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rx(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
