"""
Where the kernels' machine code is cached, when the package is installed read-only.

A copy of the package, made read-only and run by a user who cannot write it (when the tests
run as root, who writes anywhere, the child gives up its capabilities and so obeys the files'
modes), caches its kernels under that user's ``~/.cache/wire_interference/numba`` and loads
them from there at its next start; where no cache directory is writable it compiles without
a cache and gives the same answers.
"""

import ctypes
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

from conftest import PROCESS_TIMEOUT
import pytest
from robots import PAPER_FILE

import wire_interference
from wire_interference.geometry.jit import COMPILED

pytestmark = [pytest.mark.skipif(not COMPILED, reason='numba is not installed'),
              pytest.mark.slow]

#: prctl's option that removes a capability from the bounding set (linux/prctl.h), and
#: capset's version 3 (linux/capability.h).
PR_CAPBSET_DROP, CAPABILITY_VERSION_3 = 24, 0x20080522
PROGRAM = """
import json, sys
from wire_interference.analysis.parameter_file import load_robot
from wire_interference.geometry import jit
from wire_interference.live.monitor import Monitor
from wire_interference.live.step import monitor_step

note = jit.kernels_note()
monitor = Monitor(load_robot(sys.argv[1]))
monitor.warm_up()
update = monitor.pose('world', 1.0, 1.0, (0.1, 0.2, 0.3), (0.0, 0.0, 0.0, 1.0))
try:
    open(jit.__file__ + '.probe', 'w').close()
    writable = True
except PermissionError:
    writable = False
print(json.dumps({'package_writable': writable, 'directory': None if jit.CACHE_DIRECTORY is None
                  else str(jit.CACHE_DIRECTORY), 'margin': update.min_margin,
                  'hits': sum(monitor_step.stats.cache_hits.values()),
                  'misses': sum(monitor_step.stats.cache_misses.values()), 'note': note}))
"""


class _CapabilityHeader(ctypes.Structure):
    _fields_ = [('version', ctypes.c_uint32), ('pid', ctypes.c_int)]


class _CapabilityData(ctypes.Structure):
    _fields_ = [('effective', ctypes.c_uint32), ('permitted', ctypes.c_uint32),
                ('inheritable', ctypes.c_uint32)]


def _as_unprivileged():
    """In the child before exec: give up every capability, so that root obeys file modes."""
    if os.getuid() != 0:
        return
    libc = ctypes.CDLL(None, use_errno=True)
    for capability in range(64):  # also from the bounding set: exec would restore them
        libc.prctl(PR_CAPBSET_DROP, capability, 0, 0, 0)
    if libc.capset(ctypes.byref(_CapabilityHeader(CAPABILITY_VERSION_3, 0)),
                   (_CapabilityData * 2)()) != 0:
        raise OSError(ctypes.get_errno(), 'capset')


def _run(site, home, **environment):
    """Run PROGRAM on the package in ``site``; return its JSON answer."""
    env = dict(os.environ, PYTHONPATH=str(site), HOME=str(home), PYTHONDONTWRITEBYTECODE='1',
               **environment)
    for name in ('NUMBA_CACHE_DIR', 'XDG_CACHE_HOME'):
        if name not in environment:
            env.pop(name, None)
    result = subprocess.run([sys.executable, '-c', PROGRAM, str(site / 'robot.yaml')],
                            env=env, cwd=str(site),
                            capture_output=True, text=True, timeout=PROCESS_TIMEOUT,
                            preexec_fn=_as_unprivileged)
    assert result.returncode == 0, result.stderr[-3000:]
    return json.loads(result.stdout)


def _files(root):
    return sorted(str(p.relative_to(root)) for p in pathlib.Path(root).rglob('*'))


@pytest.fixture
def read_only_install():
    """Return (site, home): a read-only copy of the package and a home its user may write."""
    # Not under pytest's tmp_path, whose parents only their owner may enter.
    with tempfile.TemporaryDirectory() as folder:
        root = pathlib.Path(folder)
        root.chmod(0o755)
        site = root / 'site'
        shutil.copytree(pathlib.Path(wire_interference.__file__).parent,
                        site / 'wire_interference',
                        ignore=shutil.ignore_patterns('__pycache__'))
        shutil.copy(PAPER_FILE, site / 'robot.yaml')
        home = root / 'home'
        home.mkdir()
        tree = [site, *site.rglob('*')]
        for path in tree:
            path.chmod(0o555 if path.is_dir() else 0o444)
        try:
            yield site, home
        finally:
            for path in tree:
                path.chmod(0o755)


def test_a_read_only_install_caches_in_the_users_home_and_loads_from_there(
        read_only_install):
    site, home = read_only_install
    installed = _files(site)
    first = _run(site, home)
    assert not first['package_writable']
    directory = pathlib.Path(first['directory'])
    assert directory.parent == home / '.cache' / 'wire_interference' / 'numba'
    assert any(name.endswith('.nbi') for name in _files(directory))
    assert first['misses'] > 0 and first['hits'] == 0
    assert first['note'].startswith('compiling the kernels (first start'), first['note']
    second = _run(site, home)
    assert second['directory'] == first['directory']
    assert second['hits'] > 0 and second['misses'] == 0
    assert second['note'].startswith('loading the compiled kernels'), second['note']
    assert second['margin'] == first['margin']
    assert _files(site) == installed


def test_numba_cache_dir_is_honoured_and_nowhere_writable_means_no_cache(read_only_install):
    site, home = read_only_install
    chosen = home / 'chosen'
    first = _run(site, home, NUMBA_CACHE_DIR=str(chosen))
    assert pathlib.Path(first['directory']).parent == chosen / 'wire_interference'
    # A file where the directories would be: nothing can be created under it.
    blocker = home / 'blocker'
    blocker.write_text('')
    uncached = _run(site, blocker, NUMBA_CACHE_DIR=str(blocker / 'numba'),
                    XDG_CACHE_HOME=str(blocker / 'cache'))
    assert uncached['directory'] is None
    assert uncached['hits'] == 0
    assert uncached['margin'] == first['margin']
