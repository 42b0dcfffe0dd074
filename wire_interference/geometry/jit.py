"""
Compiled kernels: the one decorator, ``kernel``, and where its machine code is cached.

Every function that runs per pose (or per pair of a section) is a kernel: numba compiles it
in nopython mode, with ``nogil`` so that another thread runs meanwhile, and caches the
machine code on disk so that a second start loads it in a fraction of a second.

Numba checks a cached function against its own source file only, not the kernels it calls
from other files; a change to any module of the package therefore gets a cache directory of
its own, named by a digest of the package's source. The directory is the first writable of
``$NUMBA_CACHE_DIR/wire_interference/<digest>`` (when NUMBA_CACHE_DIR is set) and
``$XDG_CACHE_HOME/wire_interference/numba/<digest>`` (``~/.cache/...`` by default): never the
package's own directory, so the cache works when the package is installed read-only (a colcon
install space, a site-packages owned by root). Where neither is writable the kernels are
compiled at every start, without a cache, rather than cached somewhere shared.

Without numba (a Python for which it has no wheel) the kernels run as the plain Python they
are written in: the same results, about a hundred times slower; ``COMPILED`` says which.
"""

import hashlib
import os
import pathlib
import tempfile

import numpy as np

try:
    import numba
except ImportError:  # pragma: no cover (the pinned venv has numba)
    numba = None

#: Whether the kernels are compiled (numba importable) or run as plain Python.
COMPILED = numba is not None


def _source_digest():
    """Return a digest of every module of the package (names and contents)."""
    root = pathlib.Path(__file__).resolve().parents[1]
    digest = hashlib.sha256()
    for path in sorted(root.rglob('*.py')):
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def cache_directory():
    """Return the writable directory of the kernels' machine code for this source, or None."""
    candidates = []
    if os.environ.get('NUMBA_CACHE_DIR'):
        candidates.append(pathlib.Path(os.environ['NUMBA_CACHE_DIR']) / 'wire_interference')
    home = os.environ.get('XDG_CACHE_HOME') or os.path.join(os.path.expanduser('~'), '.cache')
    candidates.append(pathlib.Path(home) / 'wire_interference' / 'numba')
    digest = _source_digest()
    for base in candidates:
        directory = base / digest
        try:
            directory.mkdir(parents=True, exist_ok=True)
            with tempfile.TemporaryFile(dir=directory):
                pass
        except OSError:
            continue
        return directory
    return None


#: Where the kernels are cached (None: nowhere writable, or not compiled).
CACHE_DIRECTORY = cache_directory() if COMPILED else None


def kernels_note():
    """
    Return one line for a log: whether the kernels are about to be compiled or loaded, and where.

    A first start after an install or an upgrade compiles them (seconds: the bench measures
    it); every later start loads them from the cache.
    """
    if not COMPILED:
        return 'numba is not installed: the kernels run as plain Python, about 100 times slower'
    if CACHE_DIRECTORY is None:
        return 'compiling the kernels (no writable cache directory: at every start)'
    if _CACHED_BEFORE:
        return f'loading the compiled kernels from {CACHE_DIRECTORY}'
    return f'compiling the kernels (first start of this copy; cached in {CACHE_DIRECTORY})'


def _cache_folders():
    """
    Return the folders of CACHE_DIRECTORY where numba files this copy's kernels.

    Numba files a module's cache under a folder per source folder, named by its last part
    and the SHA-1 of its absolute path (its locator for a user-provided cache directory): two
    copies of the same source share CACHE_DIRECTORY but not these folders.
    """
    package = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    sources = [package] + [entry.path for entry in os.scandir(package) if entry.is_dir()]
    return [CACHE_DIRECTORY / '_'.join([os.path.basename(source),
                                        hashlib.sha1(source.encode()).hexdigest()])
            for source in sources]


#: Whether this copy's kernels were cached before it compiled any (some compile on import).
_CACHED_BEFORE = CACHE_DIRECTORY is not None and any(
    any(folder.glob('*.nbi')) for folder in _cache_folders())


def kernel(function=None, *, inline=False, signature=None):
    """
    Return ``function`` compiled by numba (nopython, nogil, cached), or as it is.

    ``@kernel(inline=True)`` marks a small function that hot loops call: numba then copies
    its code into its callers instead of calling it, which saves the call and the reference
    counting of its array arguments (a tenfold difference for a few arithmetic lines).
    ``@kernel(signature='...')`` compiles (or loads) it when it is defined, for those types
    only: a caller's ints and bools are converted to the signature's, never compiled anew
    on the way, and arrays of other types are refused.
    """
    if function is None:
        return lambda decorated: kernel(decorated, inline=inline, signature=signature)
    if not COMPILED:
        return function
    options = {'cache': CACHE_DIRECTORY is not None, 'nogil': True, 'error_model': 'numpy',
               'inline': 'always' if inline else 'never'}
    decorate = numba.njit(signature, **options) if signature else numba.njit(**options)
    if CACHE_DIRECTORY is None:
        return decorate(function)
    # The cache locator reads the directory when the function is decorated, so numba's
    # setting is changed for this moment only and the user's own numba code is unaffected.
    saved = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = str(CACHE_DIRECTORY)
    try:
        return decorate(function)
    finally:
        numba.config.CACHE_DIR = saved


def entry(function):
    """
    Return the machine code's own entry of a kernel compiled for one signature.

    A call through it skips numba's dispatcher, which matches every argument's type against
    the compiled ones (about 0.3 us for the per-pose kernel's 13 arguments). Nothing is
    checked: each argument is converted to the signature's type as if it were of it, so an
    array of another dtype or layout is misread. It is for a caller that passes arrays it
    made itself, of the signature's types. Without numba, the function as it is.
    """
    if not COMPILED:
        return function
    (signature,) = function.signatures
    return function.overloads[signature].entry_point


def pack(tables):
    """
    Return (floats, ints): tables packed into one float64 and one int64 array for a kernel.

    Numba spends about 0.08 us per argument on every call, so a kernel that needs many
    tables takes these two instead. ``tables`` are arrays (or lists), each of floats or of
    integers by its dtype; table k is ``floats_table(floats, ints, k)`` for floats and
    ``ints_table(ints, k)`` for integers, flattened; the first ``2 len(tables)`` ints hold
    the bounds. Another user of the same tables packs them with its own after them: their
    numbers stay the same.
    """
    arrays = [np.asarray(table) for table in tables]
    kinds = [array.dtype.kind == 'f' for array in arrays]
    floats = [np.ascontiguousarray(a, dtype=np.float64).ravel()
              for a, is_float in zip(arrays, kinds) if is_float]
    ints = [np.ascontiguousarray(a, dtype=np.int64).ravel()
            for a, is_float in zip(arrays, kinds) if not is_float]
    header = 2 * len(arrays)
    bounds = np.zeros(header, dtype=np.int64)
    float_offset, int_offset = 0, header
    for k, (array, is_float) in enumerate(zip(arrays, kinds)):
        if is_float:
            bounds[2 * k:2 * k + 2] = float_offset, float_offset + array.size
            float_offset += array.size
        else:
            bounds[2 * k:2 * k + 2] = int_offset, int_offset + array.size
            int_offset += array.size
    return (np.concatenate(floats) if floats else np.zeros(0),
            np.concatenate([bounds] + ints))


@kernel(inline=True)
def floats_table(floats, ints, slot):
    """Return float table ``slot`` of a ``pack``, flat."""
    return floats[ints[2 * slot]:ints[2 * slot + 1]]


@kernel(inline=True)
def ints_table(ints, slot):
    """Return int table ``slot`` of a ``pack``, flat."""
    return ints[ints[2 * slot]:ints[2 * slot + 1]]


@kernel(inline=True)
def rows(flat, width):
    """
    Return a flat table as its rows of ``width`` numbers: a view, (len(flat) // width, width).

    A strided view of the same memory, made in a few nanoseconds; ``reshape`` costs numba
    about 16 ns, a call of a helper written for every layout, and the per-pose kernels made
    some twenty of them per pose.
    """
    size = flat.itemsize
    return np.lib.stride_tricks.as_strided(flat, shape=(len(flat) // width, width),
                                           strides=(width * size, size))
