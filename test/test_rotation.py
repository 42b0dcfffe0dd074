"""Orientation inputs: quaternions (x, y, z, w) and Merlet's z-x-z Euler angles."""

import math

from hypothesis import given
import numpy as np
import pytest
from robots import rotations

from wire_interference.errors import InputError
from wire_interference.geometry.rotation import (euler_zxz_to_matrix, matrix_to_quaternion,
                                                 quaternion_to_matrix, rotation_angle_between)


def test_quaternion_of_a_quarter_turn_about_z():
    s = math.sqrt(0.5)
    np.testing.assert_allclose(quaternion_to_matrix([0, 0, s, s]),
                               [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-15)


def test_quaternions_are_normalised_and_the_zero_quaternion_is_rejected():
    np.testing.assert_allclose(quaternion_to_matrix([0, 0, 2, 2]),
                               quaternion_to_matrix([0, 0, 1, 1]))
    with pytest.raises(InputError, match='zero quaternion'):
        quaternion_to_matrix([0, 0, 0, 0])
    with pytest.raises(InputError, match='non-finite'):
        quaternion_to_matrix([0, 0, math.nan, 1])
    with pytest.raises(InputError, match='norm 2 differs from 1'):
        quaternion_to_matrix([0, 0, 0, 2], max_norm_error=0.01)
    quaternion_to_matrix([0, 0, 0, 1.005], max_norm_error=0.01)


def test_euler_angles_follow_z_x_z():
    psi, theta, phi = 70.0, 30.0, 10.0

    def rz(a):
        a = math.radians(a)
        return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0],
                         [0, 0, 1]])

    def rx(a):
        a = math.radians(a)
        return np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)],
                         [0, math.sin(a), math.cos(a)]])

    np.testing.assert_allclose(euler_zxz_to_matrix(psi, theta, phi),
                               rz(psi) @ rx(theta) @ rz(phi), atol=1e-15)
    with pytest.raises(InputError):
        euler_zxz_to_matrix(math.inf, 0, 0)


@given(rotations())
def test_matrix_to_quaternion_round_trip(rotation):
    quaternion = matrix_to_quaternion(rotation)
    assert quaternion[3] >= 0.0
    np.testing.assert_allclose(quaternion_to_matrix(quaternion), rotation, atol=1e-12)
    assert rotation_angle_between(rotation, rotation) == pytest.approx(0.0, abs=1e-7)


def test_rotation_angle_between():
    assert rotation_angle_between(np.eye(3), euler_zxz_to_matrix(0, 30, 0)) == pytest.approx(
        math.radians(30))
    assert rotation_angle_between(np.eye(3), euler_zxz_to_matrix(180, 0, 0)) == pytest.approx(
        math.pi)
