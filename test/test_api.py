"""The Python API at the package root, the README's example of it, and the documents' links."""

import inspect
import pathlib
import re
import subprocess
import sys

from conftest import PROCESS_TIMEOUT
import numpy as np
from robots import PAPER_FILE

import wire_interference
from wire_interference import (analyse_section, load_robot, Monitor, MonitorSettings, PoseUpdate,
                               SectionAnalysis, WireRobot)
from wire_interference.analysis.parameter_file import load_parameter_file
from wire_interference.analysis.parameters import robot_from_parameters
from wire_interference.live.settings import MONITOR_PARAMETERS

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_load_robot_reads_the_nodes_file_as_the_node_does():
    robot = load_robot(PAPER_FILE)
    same = robot_from_parameters(load_parameter_file(PAPER_FILE, 'wire_interference'))
    assert isinstance(robot, WireRobot)
    assert np.array_equal(robot.anchors, same.anchors) and robot.wire_names == same.wire_names
    assert np.array_equal(robot.platform.vertices, same.platform.vertices)


def test_the_api_has_type_hints_on_its_entry_points():
    for function, returned in ((load_robot, WireRobot), (analyse_section, SectionAnalysis)):
        assert inspect.signature(function).return_annotation is returned
    pose = inspect.signature(Monitor.pose)
    assert pose.return_annotation == PoseUpdate | None
    assert pose.parameters['frame_id'].annotation is str
    assert inspect.signature(Monitor).parameters['settings'].annotation is MonitorSettings


def test_monitor_settings_are_the_monitor_parameters_with_their_defaults():
    defaults = MonitorSettings()
    names = list(MonitorSettings.__dataclass_fields__)
    assert names == [spec.name for spec in MONITOR_PARAMETERS]
    for spec in MONITOR_PARAMETERS:
        expected = tuple(spec.default) if isinstance(spec.default, list) else spec.default
        assert getattr(defaults, spec.name) == expected


def test_every_name_the_root_exports_is_documented_and_importable():
    assert set(wire_interference.__all__) <= set(dir(wire_interference))
    for name in wire_interference.__all__:
        assert getattr(wire_interference, name).__doc__, name


def test_the_readme_python_example_runs():
    readme = (ROOT / 'README.md').read_text()
    section = readme.split('## Python API', 1)[1].split('\n## ', 1)[0]
    code = '\n'.join(line[4:] for line in section.split('\n\n')[1].split('\n'))
    assert len(code.strip().split('\n')) == 5, 'five lines'
    result = subprocess.run([sys.executable, '-c', code], cwd=ROOT, capture_output=True,
                            text=True, timeout=PROCESS_TIMEOUT)
    assert result.returncode == 0, result.stderr
    cells, interference, margin = result.stdout.split()
    assert int(cells) >= 1 and interference == 'False' and float(margin) > 0.0


def test_the_documents_link_to_files_that_exist():
    for document in [ROOT / 'README.md', *sorted((ROOT / 'docs').glob('*.md'))]:
        for target in re.findall(r'\]\(([^)#]+)(?:#[^)]*)?\)', document.read_text()):
            if not target.startswith('http'):
                assert (document.parent / target).exists(), f'{document.name}: {target}'


def test_the_pair_objects_of_the_api_carry_the_papers_section_3():
    """wire_pairs: P, the constraint planes, S1-S3 and the region of each pair, by name."""
    from wire_interference import euler_zxz_to_matrix, wire_pairs
    robot = load_robot(PAPER_FILE)
    rotation = euler_zxz_to_matrix(70, 30, 0)
    pairs = wire_pairs(robot, rotation)
    assert [(pair.i, pair.j) for pair in pairs] == list(robot.pairs)
    pair = pairs[robot.pairs.index((0, 2))]
    assert pair.kind.value == 'general' and len(pair.region.wedges) == 2
    apex = pair.region.wedges[0].apex
    assert abs(pair.plane.signed_distance(apex)) < 1e-12
    assert len(pair.constraint_planes.functions()) == 5
    assert len(pair.separating_planes.planes()) == 5
    # A point of the region is one where the two wires meet.
    wedge = pair.region.wedges[0]
    point = wedge.apex + 0.3 * wedge.first + 0.2 * wedge.second
    lengths = pair.constraint_planes.wire_parameters(point)
    assert all(0.0 <= value <= 1.0 for value in lengths)
