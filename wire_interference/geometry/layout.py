"""
Named layouts of the flat arrays that the kernels read and write.

A kernel takes a few flat arrays rather than many small ones: numba spends about 0.1 us per
argument on every call. A ``Layout`` names the fields of such an array, each with a shape
in the sizes of a robot (``n`` wires, ``p`` pairs, ``b`` bodies, or a number):

- ``offsets(sizes)`` (the ``(fields + 1,)`` int64 starts of the fields, built once per
  geometry) is what a kernel gets, and ``field(array, offsets, index)`` slices a field;
- ``views(array, sizes)`` gives every field as a numpy view of its shape, by name, for
  Python.

The module that owns an array defines its layout and names the fields' indices right beside
it; adding a figure to an array means adding a field there and the line of the kernel that
fills it.
"""

import math

import numpy as np

from wire_interference.geometry.jit import kernel


class Layout:
    """
    The fields of a flat array, in order: ``name=shape`` (a tuple of sizes, or one size).

    A size is a number or the name of one of the robot's sizes (``n``, ``p``, ``b``);
    ``Layout(points=('n', 3), lengths='n', min_margin=1)``.
    """

    def __init__(self, **fields):
        self.shapes = {name: shape if isinstance(shape, tuple) else (shape,)
                       for name, shape in fields.items()}
        #: The field names, in order; field k is ``names[k]``.
        self.names = tuple(self.shapes)
        self._sizes = sorted({size for shape in self.shapes.values() for size in shape
                              if isinstance(size, str)})
        self._slices = {}  # by the values of the sizes it uses: see _fields

    def index(self, name):
        """Return the index of a field (what the kernels pass to ``field``)."""
        return self.names.index(name)

    def shape(self, name, sizes):
        """Return a field's shape for ``sizes`` (a mapping of the size names)."""
        return tuple(sizes[size] if isinstance(size, str) else size
                     for size in self.shapes[name])

    def offsets(self, sizes):
        """Return the start of each field and the array's length, (fields + 1,) int64."""
        counts = [math.prod(self.shape(name, sizes)) for name in self.names]
        return np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)

    def size(self, sizes):
        """Return the length of an array of this layout for ``sizes``."""
        return self._fields(sizes)[-1][2]

    def views(self, array, sizes):
        """Return {name: view of ``array`` in the field's shape} for an array of this layout."""
        return {name: array[start:end].reshape(shape)
                for name, start, end, shape in self._fields(sizes)}

    def _fields(self, sizes):
        """Return (name, start, end, shape) of each field, worked out once per geometry."""
        key = tuple(sizes[size] for size in self._sizes)
        fields = self._slices.get(key)
        if fields is None:
            offsets = self.offsets(sizes)
            fields = self._slices[key] = [
                (name, int(offsets[k]), int(offsets[k + 1]), self.shape(name, sizes))
                for k, name in enumerate(self.names)]
        return fields


class FieldViews(dict):
    """
    {name: view} of the fields of some arrays, each view made when first read.

    ``places`` maps a name to (k, start, end, shape): the field is
    ``arrays[k][start:end].reshape(shape)`` (``Layout.places``).
    """

    __slots__ = ('_arrays', '_places')

    def __init__(self, arrays, places):
        super().__init__()
        self._arrays, self._places = arrays, places

    def __missing__(self, name):
        k, start, end, shape = self._places[name]
        view = self[name] = self._arrays[k][start:end].reshape(shape)
        return view


def places(layouts, sizes):
    """Return the ``FieldViews`` places of arrays laid out by ``layouts``, for ``sizes``."""
    return {name: (k, start, end, shape) for k, layout in enumerate(layouts)
            for name, start, end, shape in layout._fields(sizes)}


@kernel(inline=True)
def field(array, offsets, index):
    """Return field ``index`` of a flat array laid out by ``offsets`` (a view, flat)."""
    return array[offsets[index]:offsets[index + 1]]
