"""``wire-interference section``: JSON document, figure, exit codes."""

import json
import pathlib
import signal
import subprocess
import sys

from conftest import PROCESS_TIMEOUT
from matplotlib.figure import Figure
import pytest
from robots import PAPER_FILE

from wire_interference.cli.main import main

VENV_BIN = pathlib.Path(sys.executable).parent
FIG1 = ['section', '--params-file', str(PAPER_FILE), '--z', '0', '--euler', '70', '30', '0',
        '--no-bodies']


def run_json(capsys, *extra):
    assert main(FIG1 + ['--json', '-', *extra]) == 0
    return json.loads(capsys.readouterr().out)


def test_section_json_document(capsys):
    document = run_json(capsys, '--point', '0', '0', '--point', '9', '9')
    assert document['frame_id'] == 'world' and document['z'] == 0.0
    assert document['euler_zxz_degrees'] == [70.0, 30.0, 0.0]
    assert len(document['quaternion']) == 4
    xmin, xmax, ymin, ymax = document['extent']
    assert xmin < xmax and ymin < ymax
    assert document['wire_names'] == ['1', '2', '3', '4', '5', '6']
    assert len(document['workspace']) == 1 and document['workspace_holes'] == [[]]
    assert document['workspace'][0][0] == document['workspace'][0][-1]
    entries = document['interference_lines']
    assert [entry['wires'] for entry in entries] == [
        [i, j] for i in range(6) for j in range(i + 1, 6)]
    drawn = {entry['name'] for entry in entries if entry['segments']}
    assert drawn == {'1-3', '3-5', '5-6'}
    for entry in entries:
        assert entry['kind'] == 'general' and entry['everywhere'] is False
        assert len(entry['segments']) == len(entry['segment_is_ray'])
        for (x0, y0), (x1, y1) in entry['segments']:
            for x, y in ((x0, y0), (x1, y1)):
                assert xmin - 1e-9 <= x <= xmax + 1e-9 and ymin - 1e-9 <= y <= ymax + 1e-9
        for exact in entry['exact']:
            assert exact['t_min'] is None or exact['t_max'] is None or \
                exact['t_min'] <= exact['t_max']
    assert len(document['cells']) == 1 and len(document['cells'][0]['barriers']) == 4
    assert document['located'] == [{'point': [0.0, 0.0], 'cell': 0, 'where': 'cell 0'},
                                   {'point': [9.0, 9.0], 'cell': None, 'where': 'outside'}]


def test_section_writes_json_and_figure_files(tmp_path, capsys):
    out, png, svg = tmp_path / 'fig1.json', tmp_path / 'fig1.png', tmp_path / 'fig1.svg'
    assert main(FIG1 + ['--json', str(out), '--figure', str(png)]) == 0
    assert 'interference lines in the extent: 1-3, 3-5, 5-6' in capsys.readouterr().out
    assert json.loads(out.read_text())['z'] == 0.0
    assert png.read_bytes().startswith(b'\x89PNG')
    assert main(FIG1 + ['--figure', str(svg)]) == 0
    assert b'<svg' in svg.read_bytes()[:500]


def test_section_text_and_figure_show_the_cells_barriers_and_points(capsys, monkeypatch,
                                                                    tmp_path):
    drawn = []
    monkeypatch.setattr(Figure, 'savefig', lambda figure, *a, **k: drawn.append(figure))
    on_line = ['0.8609781226714412', '-0.9642649105136578']  # on the line of wires 1-3
    assert main(FIG1 + ['--figure', str(tmp_path / 'f.png'), '--point', '0', '0',
                        '--point', '9', '9', '--point', *on_line]) == 0
    text = capsys.readouterr().out
    assert 'point (0, 0): cell 0' in text and 'point (9, 9): outside' in text
    assert 'point (0.860978, -0.964265): on a line' in text
    [axes] = drawn[0].axes
    labels = {t.get_text() for t in axes.texts}
    assert '0' in labels, 'the cell is numbered'
    assert {'cell 0', 'outside', 'on a line'} <= labels, 'each point says where it lies'
    legend = {t.get_text() for t in axes.get_legend().get_texts()}
    assert {'interference-free cells', 'barriers inside a cell'} <= legend
    widths = {line.get_label(): line.get_linewidth() for line in axes.lines}
    assert widths['barriers inside a cell'] > 1.5 * max(
        line.get_linewidth() for line in axes.lines if line.get_linestyle() == '--')


def test_a_point_in_a_body_region_says_so(capsys):
    assert main(['section', '--params-file', str(PAPER_FILE), '--z', '0', '--euler', '20',
                 '30', '0', '--point', '1', '1']) == 0
    assert 'point (1, 1): in a body region' in capsys.readouterr().out


def test_section_with_the_end_effector_plate(capsys):
    assert main(FIG1[:-1] + ['--json', '-']) == 0
    document = json.loads(capsys.readouterr().out)
    regions = document['platform_regions']
    assert [entry['wire'] for entry in regions] == list(range(6))
    for entry in regions:
        assert entry['name'] == str(entry['wire'] + 1) and entry['area'] > 0.0
        assert len(entry['polygons']) == len(entry['holes'])
    assert document['obstacle_regions'] == []
    assert document['cells'] == [], 'at psi = 70 degrees every wire crosses the plate'
    assert main(FIG1[:-1] + ['--euler', '20', '30', '0', '--json', '-']) == 0
    assert json.loads(capsys.readouterr().out)['cells'], 'at psi = 20 there is room'


def test_check_reports_every_wire_and_pair(capsys):
    argv = ['check', '--params-file', str(PAPER_FILE), '--pose', '0.2', '0', '0', '--euler',
            '0', '30', '0', '--warning-distance', '0.25', '--json']
    assert main(argv) == 0
    document = json.loads(capsys.readouterr().out)
    assert document['position'] == [0.2, 0.0, 0.0] and document['warning_distance'] == 0.25
    assert document['interference'] is False and document['within_limits'] is True
    assert len(document['wires']) == 6 and len(document['pairs']) == 15
    for wire in document['wires']:
        assert wire['min_length'] < wire['length'] < wire['max_length']
        assert wire['length_margin'] == pytest.approx(min(
            wire['length'] - wire['min_length'], wire['max_length'] - wire['length']))
        assert wire['platform']['state'] in ('clear', 'warning')
        assert wire['obstacles'] == []
    states = {pair['state'] for pair in document['pairs']}
    assert states == {'clear', 'warning'}
    for pair in document['pairs']:
        assert pair['margin'] >= pair['distance'] - 1e-12
        assert (pair['state'] == 'warning') == (min(pair['distance'], pair['margin']) < 0.25)
    assert document['min_margin'] == pytest.approx(min(
        [w['length_margin'] for w in document['wires']]
        + [w['platform']['margin'] for w in document['wires']]
        + [p['distance'] for p in document['pairs']]))


def test_check_prints_a_table(capsys):
    argv = ['check', '--params-file', str(PAPER_FILE), '--pose', '0', '0', '0', '--euler',
            '70', '30', '0']
    assert main(argv) == 1  # the plate interferes: a script's `check ... && move` stops
    table = capsys.readouterr().out
    assert table.startswith("pose [0.0, 0.0, 0.0] in 'world': INTERFERENCE")
    assert 'interfering 0' in table and '1-2   general' in table


@pytest.mark.parametrize('pose, interference, within_limits', [
    (['0', '0', '-6'], False, False),
    (['0.8609781226714412', '-0.9642649105136578', '0'], True, True),  # on line 1-3
])
def test_check_exits_1_when_a_pose_interferes_or_a_length_is_outside(capsys, pose,
                                                                     interference,
                                                                     within_limits):
    argv = ['check', '--params-file', str(PAPER_FILE), '--no-bodies', '--pose', *pose,
            '--euler', '70', '30', '0', '--json']
    assert main(argv) == 1
    document = json.loads(capsys.readouterr().out)
    assert document['interference'] == interference
    assert document['within_limits'] == within_limits


def test_quaternion_and_extent_options(capsys):
    argv = ['section', '--params-file', str(PAPER_FILE), '--z', '1.5', '--quaternion', '0',
            '0', '0', '1', '--extent', '-1', '1', '-2', '2', '--json', '-', '--no-bodies']
    assert main(argv) == 0
    document = json.loads(capsys.readouterr().out)
    assert document['extent'] == [-1.0, 1.0, -2.0, 2.0]
    regions = [entry for entry in document['interference_lines'] if entry['regions']]
    assert {entry['name'] for entry in regions} == {'1-2', '1-3', '2-3'}
    for entry in regions:
        for region in entry['regions']:
            for x, y in region['polygon']:
                assert -1 - 1e-9 <= x <= 1 + 1e-9 and -2 - 1e-9 <= y <= 2 + 1e-9


@pytest.mark.parametrize('extra, message', [
    (['--z', 'nan'], '--z: nan is not finite'),
    (['--extent', '1', '0', '0', '1'], '--extent: needs XMIN < XMAX'),
    (['--figure', 'out.jpg'], '--figure: out.jpg does not end in .png or .svg'),
    (['--arc-segments', '3'], '--arc-segments: 3 is below 8'),
])
def test_bad_arguments_exit_2_with_the_reason(capsys, extra, message):
    with pytest.raises(SystemExit) as raised:
        main(FIG1 + extra)
    assert raised.value.code == 2
    error = capsys.readouterr().err
    assert message in error and 'Traceback' not in error


def test_bad_robot_files_exit_2_with_the_parameter_named(tmp_path, capsys):
    path = tmp_path / 'bad.yaml'
    path.write_text(PAPER_FILE.read_text().replace('min_wire_length: 1.0',
                                                   'min_wire_length: 9.0'))
    with pytest.raises(SystemExit) as raised:
        main(['section', '--params-file', str(path), '--z', '0', '--euler', '0', '0', '0'])
    assert raised.value.code == 2
    assert "min_wire_length: 9 for wire '1' exceeds max_wire_length 5" in \
        capsys.readouterr().err


def test_a_wire_name_outside_the_pattern_exits_2_naming_it(tmp_path, capsys):
    path = tmp_path / 'bad.yaml'
    path.write_text(PAPER_FILE.read_text().replace('"5", "6"]', '"5", "6/7"]'))
    with pytest.raises(SystemExit) as raised:
        main(['check', '--params-file', str(path), '--pose', '0', '0', '0',
              '--euler', '0', '0', '0'])
    assert raised.value.code == 2
    assert "wire_names: '6/7' is not a wire name" in capsys.readouterr().err


def test_the_installed_console_script_reports_errors_without_traceback(tmp_path):
    script = VENV_BIN / 'wire-interference'
    assert script.exists(), 'run the tests with `make test`, which installs the package'
    result = subprocess.run([str(script), 'section', '--params-file', str(tmp_path / 'no.yaml'),
                             '--z', '0', '--euler', '0', '0', '0'],
                            capture_output=True, text=True, timeout=PROCESS_TIMEOUT)
    assert result.returncode == 2
    assert '--params-file: cannot read' in result.stderr and 'Traceback' not in result.stderr


def test_a_reader_that_goes_away_ends_the_program_quietly_as_for_any_shell_tool():
    """``wire-interference section ... --json - | head -n 1``: SIGPIPE, no traceback."""
    script = VENV_BIN / 'wire-interference'
    program = subprocess.Popen(
        [str(script), 'section', '--params-file', str(PAPER_FILE), '--z', '0',
         '--euler', '70', '30', '0', '--arc-segments', '4096', '--json', '-'],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert program.stdout.readline().strip() == b'{'
    program.stdout.close()  # the document (180 kB) outgrows a pipe (64 KiB): a write fails
    stderr = program.stderr.read()
    assert program.wait(PROCESS_TIMEOUT) == -signal.SIGPIPE, stderr
    assert stderr == b'', stderr
