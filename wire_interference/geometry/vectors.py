"""
3-vectors for the kernels, as tuples (or (3,) arrays): products and sums that make no array.

A kernel that built small arrays per pair would allocate at every pose; in compiled code a
tuple of three floats is a value, not an allocation.
"""

from wire_interference.geometry.jit import kernel


@kernel(inline=True)
def vector(a):
    """Return a (3,) array's components as a tuple."""
    return a[0], a[1], a[2]


@kernel(inline=True)
def cross(a, b):
    """Return a x b."""
    return a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]


@kernel(inline=True)
def dot(a, b):
    """Return a . b."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@kernel(inline=True)
def difference(a, b):
    """Return a - b."""
    return a[0] - b[0], a[1] - b[1], a[2] - b[2]


@kernel(inline=True)
def sum_of(a, b):
    """Return a + b."""
    return a[0] + b[0], a[1] + b[1], a[2] + b[2]


@kernel(inline=True)
def scaled(a, s):
    """Return s a."""
    return s * a[0], s * a[1], s * a[2]


@kernel(inline=True)
def rotated(r, b):
    """Return R b for R as a row-major (9,) array."""
    return (r[0] * b[0] + r[1] * b[1] + r[2] * b[2], r[3] * b[0] + r[4] * b[1] + r[5] * b[2],
            r[6] * b[0] + r[7] * b[1] + r[8] * b[2])


@kernel(inline=True)
def turned_bound(g, chord, axes, remainder):
    """
    Return a bound of |g . sin(a) k| over turns by a about k: of chord at most ``chord``.

    At most ``chord |g|``; and, where the turns are those of a box of parameters with
    first-order ``axes`` (3, 3) and ``remainder`` (``analysis.orientation_sets``), at most
    ``sum_k |g . axes[k]| + remainder |g|``: the less of the two.
    """
    size = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) ** 0.5
    bound = remainder * size
    for k in range(3):
        bound += abs(g[0] * axes[k, 0] + g[1] * axes[k, 1] + g[2] * axes[k, 2])
    return min(chord * size, bound)
