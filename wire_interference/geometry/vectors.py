"""Small vector helpers for the per-pose path, where numpy's per-call overhead dominates."""

import numpy as np

_NEXT = np.array([1, 2, 0])
_LAST = np.array([2, 0, 1])


def cross(a, b):
    """Return the cross products of arrays of 3-vectors (last axis), like ``numpy.cross``."""
    return a.take(_NEXT, axis=-1) * b.take(_LAST, axis=-1) - \
        a.take(_LAST, axis=-1) * b.take(_NEXT, axis=-1)


def _einsum_dot(a, b):
    return np.einsum('...i,...i->...', a, b)


#: Dot products along the last axis: the ufunc ``numpy.vecdot`` (numpy 2), else einsum.
dot = getattr(np, 'vecdot', _einsum_dot)


def clip(values, low, high):
    """Return values clipped to [low, high] (cheaper than ``numpy.clip`` on small arrays)."""
    return np.minimum(np.maximum(values, low), high)
