"""The parameter contract: validation of robot descriptions and reading of parameter files."""

import copy
import math

import pytest
from robots import PAPER_FILE

from wire_interference.analysis.parameter_file import load_parameter_file
from wire_interference.analysis.parameters import robot_from_parameters
from wire_interference.analysis.robot import WireRobot
from wire_interference.errors import InputError
from wire_interference.ros.startup import check_params_files, list_lengths


def paper_parameters():
    return load_parameter_file(PAPER_FILE, 'wire_interference')


def with_changes(**changes):
    values = copy.deepcopy(paper_parameters())
    for name, value in changes.items():
        if value is None:
            values.pop(name, None)
        else:
            values[name] = value
    return values


def test_the_paper_robot_file_is_valid():
    robot = robot_from_parameters(paper_parameters())
    assert robot.wire_count == 6 and robot.frame_id == 'world'
    assert robot.anchors[0].tolist() == [0.0, 2.0, 1.5]
    assert robot.min_lengths.tolist() == [1.0] * 6 and robot.max_lengths.tolist() == [5.0] * 6
    assert robot.wire_names == ('1', '2', '3', '4', '5', '6')


A = paper_parameters()['anchors']
B = paper_parameters()['attachments']


@pytest.mark.parametrize('changes, parameter, problem', [
    ({'anchors': A[:-1]}, 'anchors', 'not a multiple of 3'),
    ({'attachments': B[:-3]}, 'attachments', '5 attachment points for 6 anchors'),
    ({'anchors': A[:3], 'attachments': B[:3]}, 'anchors', 'at least 2'),
    ({'anchors': [math.nan] + A[1:]}, 'anchors', 'A_1 x is nan'),
    ({'attachments': B[:4] + [math.inf] + B[5:]}, 'attachments', 'B_2 y is inf'),
    ({'anchors': A[:3] + A[:3] + A[6:]}, 'anchors', 'A_1 and A_2 coincide'),
    ({'min_wire_length': 6.0}, 'min_wire_length', 'exceeds max_wire_length'),
    ({'min_wire_length': -1.0}, 'min_wire_length', 'finite value >= 0'),
    ({'max_wire_length': [5.0, 5.0]}, 'max_wire_length', '2 values for 6 wires'),
    ({'max_wire_length': [5.0] * 5 + [0.5]}, 'min_wire_length', "wire '6' exceeds"),
    ({'max_wire_length': math.nan}, 'max_wire_length', 'not finite'),
    ({'wire_diameter': -0.01}, 'wire_diameter', 'below 0'),
    ({'wire_names': ['a', 'b']}, 'wire_names', '2 names for 6 wires'),
    ({'wire_names': ['a', 'b', 'c', 'd', 'e', 'a']}, 'wire_names', "'a' is used twice"),
    ({'wire_names': ['a', 'b', 'c', 'd', 'e', ' ']}, 'wire_names', "' ' is not a wire name"),
    ({'wire_names': ['a', 'b', 'c', 'd', 'e', 'f/g']}, 'wire_names', "'f/g' is not a wire name"),
    ({'wire_names': ['a', 'b', 'c', 'd', 'e', '5-6']}, 'wire_names', "'5-6' is not a wire name"),
    ({'wire_names': ['a', 'b', 'c', 'd', 'e', '_f']}, 'wire_names', "'_f' is not a wire name"),
    ({'wire_names': ['a', 'b', 'c', 'd', 'e', 'f' * 33]}, 'wire_names', 'at most 32 characters'),
    ({'frame_id': ''}, 'frame_id', 'non-empty'),
    ({'anchors': None}, 'anchors', 'required parameter is not set'),
    ({'max_wire_length': None}, 'max_wire_length', 'required'),
    ({'min_wire_length': 1}, 'min_wire_length', 'write 1.0'),
    ({'anchors': [0, 2, 1] + A[3:]}, 'anchors', 'write 1.0, not 1'),
    ({'anchors': 'everywhere'}, 'anchors', 'expected a list of doubles'),
    ({'wire_diameter': True}, 'wire_diameter', 'expected a double, got a bool'),
    ({'wire_names': [1, 2, 3, 4, 5, 6]}, 'wire_names', 'list of strings'),
    ({'anchors': [float(k) for k in range(3 * 65)]}, 'anchors', '195 values, more than the 192'),
    ({'platform_facets': [0, 1, 2, -1] * 1_000_000}, 'platform_facets',
     '4000000 values, more than the 8192 accepted'),
    ({'platform_vertices': [0.5] * 3_000_000}, 'platform_vertices', 'more than the 12288'),
    ({'obstacle_names': [f'o{k}' for k in range(65)]}, 'obstacle_names', 'more than the 64'),
    ({'frame_id': 'w' * 257}, 'frame_id', '257 characters, more than the 256 accepted'),
    ({'wire_names': ['1', '2', '3', '4', '5', 'x' * 1000]}, 'wire_names', '1000 characters'),
])
def test_invalid_descriptions_name_the_parameter_and_the_problem(changes, parameter, problem):
    with pytest.raises(InputError) as raised:
        robot_from_parameters(with_changes(**changes))
    assert raised.value.parameter == parameter
    assert problem in raised.value.problem
    assert str(raised.value).startswith(f'{parameter}: ')


def test_wire_names_of_letters_digits_and_underscores_are_accepted():
    names = ['1', 'A', 'front_left', 'W2', '9_b', 'x' * 32]
    assert robot_from_parameters(with_changes(wire_names=names)).wire_names == tuple(names)


def test_per_wire_lengths_are_accepted():
    robot = robot_from_parameters(with_changes(min_wire_length=[0.5, 1.0, 1.0, 1.0, 1.0, 1.5]))
    assert robot.min_lengths.tolist() == [0.5, 1.0, 1.0, 1.0, 1.0, 1.5]


def test_parameter_file_sections_apply_by_precedence(tmp_path):
    path = tmp_path / 'robot.yaml'
    path.write_text(
        '/**:\n  ros__parameters:\n    frame_id: base\n    wire_diameter: 0.001\n'
        'monitor:\n  ros__parameters:\n    frame_id: cell\n    limits:\n      low: 1.0\n'
        '/other:\n  ros__parameters:\n    frame_id: other\n')
    assert load_parameter_file(path, 'monitor') == {
        'frame_id': 'cell', 'wire_diameter': 0.001, 'limits.low': 1.0}
    assert load_parameter_file(path, 'other')['frame_id'] == 'other'
    assert load_parameter_file(path, 'third')['frame_id'] == 'base'


@pytest.mark.parametrize('text, problem', [
    ('monitor:\n  ros__parameters:\n    a: 1.0\n', "no section for node 'wire_interference'"),
    ('[1, 2]\n', 'not a mapping of node names'),
    ('/**:\n  parameters: {}\n', 'no ros__parameters mapping'),
    ('/**: {ros__parameters: [1\n', 'not valid YAML'),
])
def test_unusable_parameter_files_are_reported(tmp_path, text, problem):
    path = tmp_path / 'robot.yaml'
    path.write_text(text)
    with pytest.raises(InputError) as raised:
        load_parameter_file(path, 'wire_interference')
    assert raised.value.parameter == '--params-file' and problem in raised.value.problem


def test_a_missing_parameter_file_is_reported(tmp_path):
    with pytest.raises(InputError, match='cannot read'):
        load_parameter_file(tmp_path / 'absent.yaml', 'wire_interference')


def test_the_core_model_refuses_more_wires_than_it_can_monitor():
    anchors = [[float(k), 0.0, 1.0] for k in range(65)]
    attachments = [[0.001 * k, 0.0, 0.0] for k in range(65)]
    with pytest.raises(InputError, match='anchors: 65 wires, more than the 64 accepted'):
        WireRobot(anchors, attachments, 0.1, 100.0)


def test_list_lengths_of_a_parameter_file_are_counted_with_their_parameter_names():
    text = '\n'.join([
        '/**:', '  ros__parameters:', '    obstacle_names: [screen]', '    obstacles:',
        '      screen:', '        box:', '          - 0.0', '          - 1.0',
        '        vertices: []', '    anchors: [', '      1.0, 2.0,', '      3.0]',
        '    frame_id: world'])
    assert list(list_lengths(text)) == [('obstacle_names', 1), ('obstacles.screen.box', 2),
                                        ('obstacles.screen.vertices', 0), ('anchors', 3)]


def test_a_params_file_with_a_list_longer_than_any_accepted_is_refused_by_name(tmp_path):
    path = tmp_path / 'robot.yaml'
    path.write_text(PAPER_FILE.read_text().replace(
        'platform_facets: [', 'platform_facets: [' + '0, 1, 2, -1, ' * 5000, 1))
    with pytest.raises(InputError, match='platform_facets: 20044 values in .*robot.yaml, more '
                                         'than the 12288 any parameter accepts'):
        check_params_files(['node', '--ros-args', '--params-file', str(path)])
    check_params_files(['node', '--ros-args', '--params-file', str(PAPER_FILE)])
