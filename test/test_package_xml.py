"""package.xml declares every third-party module that the installed files and the tests import."""

import ast
import pathlib
import sys
import xml.etree.ElementTree as ElementTree

ROOT = pathlib.Path(__file__).resolve().parents[1]
#: The rosdep keys of the Python modules that are not ROS packages (rosdistro's python.yaml).
PYTHON_KEYS = {'numpy': 'python3-numpy', 'numba': 'python3-numba',
               'shapely': 'python3-shapely', 'matplotlib': 'python3-matplotlib',
               'yaml': 'python3-yaml', 'pytest': 'python3-pytest',
               'hypothesis': 'python3-hypothesis', 'scipy': 'python3-scipy'}
#: Python modules that rosdistro's python.yaml has no key for (checked 2026-12: no
#: python3-distributed, python3-dask nor a -pip key): pinned in requirements/venv.txt (with
#: dask, which distributed needs at its own version), declared nowhere in package.xml (rosdep
#: fails on an unknown key), installed by pip for a ROS install (docs/install.md). Only the
#: sweeps' engine imports distributed.
WITHOUT_ROSDEP_KEY = {'distributed'}
#: ROS packages are imported under their own name, which is their rosdep key.
ROS_PACKAGES = {'rclpy', 'std_msgs', 'std_srvs', 'geometry_msgs', 'sensor_msgs',
                'visualization_msgs', 'nav_msgs', 'diagnostic_msgs', 'rcl_interfaces',
                'builtin_interfaces', 'launch', 'launch_ros', 'ament_index_python',
                'ament_flake8', 'ament_pep257'}
INSTALLED = sorted((ROOT / 'wire_interference').rglob('*.py')) + sorted(
    (ROOT / 'launch').glob('*.py'))
TESTS = sorted((ROOT / 'test').glob('*.py'))
#: The tests' own helper modules, imported by their file names.
LOCAL = {path.stem for path in TESTS}


def imported(paths):
    """Return {top-level module: first file importing it} of every import in ``paths``."""
    found = {}
    for path in paths:
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module]
            else:
                continue
            for name in names:
                found.setdefault(name.split('.')[0], path.relative_to(ROOT))
    return found


def dependencies(*tags):
    root = ElementTree.parse(ROOT / 'package.xml').getroot()
    return {element.text.strip() for tag in tags for element in root.iter(tag)}


def third_party(modules, local=()):
    """Return the modules that are neither the standard library, this package nor local."""
    return {name: path for name, path in modules.items()
            if name not in sys.stdlib_module_names and name != 'wire_interference'
            and name not in local}


def key(module):
    assert module in PYTHON_KEYS or module in ROS_PACKAGES, \
        f'{module}: no known rosdep key; add it here and to package.xml'
    return PYTHON_KEYS.get(module, module)


def keyed(modules):
    """Return the modules that have a rosdep key ({module: path})."""
    return {name: path for name, path in modules.items() if name not in WITHOUT_ROSDEP_KEY}


def test_every_import_of_the_installed_files_is_an_exec_depend():
    declared = dependencies('exec_depend', 'depend')
    for module, path in keyed(third_party(imported(INSTALLED))).items():
        assert key(module) in declared, f'{path} imports {module}: declare {key(module)}'


def test_every_import_of_the_tests_is_declared():
    declared = dependencies('exec_depend', 'depend', 'test_depend')
    for module, path in keyed(third_party(imported(TESTS), LOCAL)).items():
        assert key(module) in declared, f'{path} imports {module}: declare {key(module)}'


def test_every_declared_dependency_is_imported():
    used = {key(module) for module in keyed(third_party(imported(INSTALLED + TESTS), LOCAL))}
    declared = dependencies('exec_depend', 'depend', 'test_depend')
    assert declared - used == set(), 'declared but never imported'


def test_the_modules_without_a_rosdep_key_are_pinned_in_the_venv_and_imported():
    pinned = {line.split('==')[0].strip().lower() for line in
              (ROOT / 'requirements' / 'venv.txt').read_text().splitlines()
              if '==' in line and not line.startswith('#')}
    used = third_party(imported(INSTALLED + TESTS), LOCAL)
    for module in WITHOUT_ROSDEP_KEY:
        assert module in pinned, f'{module}: pin it in requirements/venv.txt'
        assert module in used, f'{module} is imported nowhere: drop it'
