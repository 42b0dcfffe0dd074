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


def quaternion_to_matrix(quaternion, parameter='quaternion', max_norm_error=None):
    """
    Return R for a quaternion ``(x, y, z, w)``.

    A non-finite or zero quaternion is rejected. Any other is normalised, unless
    ``max_norm_error`` is given: then a quaternion whose norm differs from 1 by more than that
    is rejected too (the monitor uses this to refuse garbage poses).
    """
    try:
        x, y, z, w = (float(v) for v in quaternion)
    except (TypeError, ValueError):
        raise InputError(parameter, 'expected 4 numbers (x, y, z, w)') from None
    if not all(math.isfinite(v) for v in (x, y, z, w)):
        raise InputError(parameter, f'non-finite component in {[x, y, z, w]}')
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if norm == 0.0:
        raise InputError(parameter, 'zero quaternion is not a rotation')
    if max_norm_error is not None and abs(norm - 1.0) > max_norm_error:
        raise InputError(
            parameter, f'norm {norm:.6g} differs from 1 by more than {max_norm_error:g}')
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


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
