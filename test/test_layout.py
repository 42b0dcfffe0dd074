"""
The rooms of the package: imports go one way, and only the ROS room touches ROS.

The table is the design (README, Layout): a room imports itself and the rooms below it,
never one above or beside it; ``errors`` at the package root is below every room, and the
root's ``__init__`` (the Python API) sits on the core rooms, not on the shells.
"""

import ast
import importlib
import pathlib
import re
import subprocess
import sys

from conftest import PROCESS_TIMEOUT
import pytest

import wire_interference

pytestmark = pytest.mark.ros

PACKAGE = pathlib.Path(__file__).resolve().parents[1] / 'wire_interference'
README = PACKAGE.parent / 'README.md'


def layers():
    """Return {room: layer} from the table of the README's Layout section."""
    section = README.read_text().split('\n## Layout\n', 1)[1].split('\n## ', 1)[0]
    rows = re.findall(r'^\| (\d+) \| `(\w+)/` \|', section, flags=re.MULTILINE)
    return {name: int(layer) for layer, name in rows}


#: The rooms each room may import, besides itself and ``errors``: those of a lower layer
#: (the README). The package root names the API of the core, not of the shells.
LAYERS = layers()
ALLOWED = {name: {other for other, below in LAYERS.items() if below < layer}
           for name, layer in LAYERS.items()}
ALLOWED['__init__'] = {name for name, layer in LAYERS.items() if layer <= 3} - {'sweeps'}
ALLOWED['errors'] = set()
#: Top-level names of ROS: rclpy, the interface packages and the launch system.
ROS_PACKAGES = ('rclpy', 'rcl_interfaces', 'builtin_interfaces', 'rosidl_runtime_py',
                'rosidl_parser', 'launch', 'launch_ros', 'ament_index_python')


def modules():
    """Yield (dotted name, path) of every module of the package."""
    for path in sorted(PACKAGE.rglob('*.py')):
        parts = path.relative_to(PACKAGE.parent).with_suffix('').parts
        if parts[-1] == '__init__':
            parts = parts[:-1]
        yield '.'.join(parts), path


def room(module):
    """Return the room of a dotted module name of the package."""
    parts = module.split('.')
    if len(parts) == 1:
        return '__init__'
    return parts[1]


def imported(path):
    """
    Yield the package modules a file imports (dotted names), from its syntax tree.

    The package root imports its API's modules by name when a name is first used: those
    names count as its imports.
    """
    if path == PACKAGE / '__init__.py':
        yield from set(wire_interference._API.values())
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module:
            if node.module == 'wire_interference':
                for alias in node.names:
                    yield f'wire_interference.{alias.name}'
            elif node.module.startswith('wire_interference.'):
                yield node.module
        elif isinstance(node, ast.Import):
            yield from (a.name for a in node.names if a.name.startswith('wire_interference'))


def test_the_readme_puts_geometry_at_the_bottom_and_the_ros_shell_on_top():
    assert LAYERS['geometry'] == 0 and LAYERS['ros'] > max(
        layer for name, layer in LAYERS.items() if name != 'ros')


def test_every_module_is_in_a_room_of_the_table():
    assert {room(name) for name, _ in modules()} == set(ALLOWED)


@pytest.mark.parametrize('name, path', list(modules()), ids=[name for name, _ in modules()])
def test_a_room_imports_only_the_rooms_below_it(name, path):
    for target in imported(path):
        target_room = room(target)
        if target_room in (room(name), 'errors'):
            continue
        assert target_room in ALLOWED[room(name)], f'{name} imports {target}'
        assert target != 'wire_interference', f'{name} imports the package root'


def test_the_modules_import_one_another_without_a_cycle():
    graph = {name: {t for t in imported(path) if t != name} for name, path in modules()}
    done, active = set(), []

    def visit(name):
        if name in active:
            raise AssertionError(' -> '.join(active[active.index(name):] + [name]))
        if name in done or name not in graph:
            return
        active.append(name)
        for target in graph[name]:
            visit(target)
        active.pop()
        done.add(name)

    for name in graph:
        visit(name)


WITHOUT_ROS = """
import importlib, sys

blocked = {blocked!r}

class NoRos:
    def find_spec(self, name, path=None, target=None):
        top = name.split('.')[0]
        if top in blocked or top.endswith(('_msgs', '_srvs')):
            raise ImportError(f'{{name}} is not importable in this test')
        return None

sys.meta_path.insert(0, NoRos())
for name in {names!r}:
    importlib.import_module(name)
try:
    importlib.import_module('wire_interference.ros.node')
except ImportError as error:
    print('blocked:', error)
"""


def test_nothing_outside_the_ros_room_imports_rclpy_or_a_message_package():
    names = [name for name, _ in modules() if room(name) != 'ros']
    script = WITHOUT_ROS.format(blocked=ROS_PACKAGES, names=names)
    result = subprocess.run([sys.executable, '-c', script], capture_output=True, text=True,
                            timeout=PROCESS_TIMEOUT)
    assert result.returncode == 0, result.stderr
    assert 'blocked:' in result.stdout, 'the blocker blocks rclpy and the messages'
    assert len(names) > 30


def defined_layouts(path):
    """Yield the names of the layouts a module defines: ``NAME = Layout(...)`` at its top."""
    for node in ast.parse(path.read_text()).body:
        if (isinstance(node, ast.Assign) and isinstance(node.value, ast.Call)
                and getattr(node.value.func, 'id', None) == 'Layout'):
            yield node.targets[0].id


def test_every_layout_names_the_index_of_each_field_after_it():
    """``NAME = Layout(field=...)``: its module defines FIELD as the field's index."""
    found = 0
    for name, path in modules():
        for layout_name in defined_layouts(path):
            module = importlib.import_module(name)
            layout = getattr(module, layout_name)
            found += 1
            for index, field in enumerate(layout.names):
                assert getattr(module, field.upper(), None) == index, (name, field)
    assert found >= 8


def test_the_analysis_of_wires_and_bodies_knows_no_robot_of_analysis():
    """wires/ and bodies/ take arrays, or a protocol of their own (wires.pair.WireSet)."""
    for name, path in modules():
        if room(name) in ('wires', 'bodies', 'geometry'):
            names = {node.id for node in ast.walk(ast.parse(path.read_text()))
                     if isinstance(node, ast.Name)}
            assert 'WireRobot' not in names, name
