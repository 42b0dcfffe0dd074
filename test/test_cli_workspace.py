"""``wire-interference workspace``: the summary, the JSON document, the figure, exit codes."""

import json

import pytest
from robots import PAPER_FILE

from wire_interference.cli.main import main

WORKSPACE = ['workspace', '--params-file', str(PAPER_FILE), '--euler', '70', '30', '0',
             '--no-bodies', '--resolution', '0.3']


def test_the_json_document_and_the_summary_agree(tmp_path, capsys):
    figure = tmp_path / 'workspace.png'
    assert main(WORKSPACE + ['--json', str(tmp_path / 'w.json'), '--figure', str(figure),
                             '--point', '0', '0', '0', '--point', '0', '0', '9']) == 0
    text = capsys.readouterr().out
    document = json.loads((tmp_path / 'w.json').read_text())
    assert figure.stat().st_size > 0
    assert document['euler_zxz_degrees'] == [70.0, 30.0, 0.0]
    volumes = document['volumes']
    assert volumes['out'] + volumes['length_feasible_upper'] == pytest.approx(volumes['box'])
    assert volumes['body'] == 0.0 and volumes['free'] > 0.0
    assert sum(document['leaf_counts'].values()) == document['leaf_count']
    cells = document['cells']
    assert cells and all(c['volume'] <= c['volume_upper'] for c in cells)
    assert [c['volume'] for c in cells] == sorted((c['volume'] for c in cells), reverse=True)
    located = document['located']
    assert located[0]['cell'] == 0 and located[0]['where'] == 'cell 0'
    assert located[1]['cell'] is None and located[1]['where'] == 'outside the box'
    assert f'{len(cells)} interference-free cell(s), proved separate' in text
    assert 'the largest holds ' in text
    fragments = document['fragments']
    assert volumes['fragments'] == pytest.approx(sum(f['volume'] for f in fragments))
    if fragments:
        assert f'{len(fragments)} fragment(s), not proved separate from a cell' in text
    assert 'point (0, 0, 0): cell 0' in text and 'point (0, 0, 9): outside the box' in text


def test_with_the_plate_the_summary_gives_the_share_of_the_body_regions(capsys):
    arguments = [a for a in WORKSPACE if a != '--no-bodies']
    arguments[arguments.index('70')] = '20'
    assert main(arguments) == 0
    assert 'the body regions take ' in capsys.readouterr().out


@pytest.mark.parametrize('extra, message', [
    (['--box', '0', '0', '0', '0', '1', '1'], '--box: each of X0 Y0 Z0 must be below'),
    (['--box', '0', '0', '0', '1', '1', 'nan'], '--box: nan is not finite'),
    (['--resolution', '-1'], '--resolution: -1 is not positive'),
    (['--resolution', '1e-9'], '--resolution: 1e-09 needs'),
    (['--figure', 'w.pdf'], '--figure: w.pdf does not end in .png or .svg'),
])
def test_bad_arguments_exit_2_with_the_reason(capsys, extra, message):
    with pytest.raises(SystemExit) as stop:
        main(WORKSPACE + extra)
    assert stop.value.code == 2
    error = capsys.readouterr().err
    assert error.startswith('wire-interference: error: ') and message in error, error


TOTAL = ['total-workspace', '--params-file', str(PAPER_FILE), '--euler', '0', '0', '0',
         '--spread', '1', '1', '1', '--no-bodies', '--resolution', '0.3']


def test_the_total_workspace_document_and_summary_agree(tmp_path, capsys):
    assert main(TOTAL + ['--json', str(tmp_path / 't.json'), '--point', '0', '0', '0',
                         '--point', '0', '0', '9']) == 0
    text = capsys.readouterr().out
    document = json.loads((tmp_path / 't.json').read_text())
    assert document['orientations']['kind'] == 'euler_box'
    assert document['orientations']['lower_degrees'] == pytest.approx([-1.0, -1.0, -1.0])
    assert document['orientations']['spread_degrees'] == pytest.approx(3.0)
    volumes = document['volumes']
    assert volumes['free'] > 0.0
    assert volumes['free'] + volumes['out'] + volumes['witnessed'] + volumes[
        'undecided'] == pytest.approx(volumes['box'])
    assert sum(document['leaf_counts'].values()) == document['leaf_count']
    parts = document['cells'] + document['fragments']
    assert sum(p['volume'] for p in parts) <= volumes['free'] + 1e-9
    assert document['located'][0]['where'].startswith(('cell', 'fragment'))
    assert document['located'][1]['where'] == 'outside the box'
    assert f'{len(document["cells"])} interference-free cell(s)' in text
    assert f'point (0, 0, 0): {document["located"][0]["where"]}' in text


def test_a_tilt_cone_is_centred_on_the_orientation_given(capsys):
    arguments = TOTAL[:TOTAL.index('--spread')] + ['--tilt', '2', '--yaw-spread', '3'] + TOTAL[
        TOTAL.index('--no-bodies'):]
    assert main(arguments + ['--json', '-']) == 0
    document = json.loads(capsys.readouterr().out)
    assert document['orientations']['kind'] == 'tilt_cone'
    assert document['orientations']['upper_degrees'] == pytest.approx([2.0, 2.0, 3.0])


@pytest.mark.parametrize('extra, message', [
    (['--quaternion', '0', '0', '0', '1', '--spread', '1', '1', '1'],
     '--spread: an Euler box needs its centre as --euler'),
    (['--euler', '0', '0', '0', '--spread', '1', '-1', '1'], '--spread: '),
    (['--euler', '0', '0', '0', '--tilt', '190'], '--tilt: 190.0 is not in [0, 180)'),
    (['--euler', '0', '0', '0', '--tilt', '5', '--yaw-spread', '-1'], '--yaw-spread: '),
    (['--euler', '0', '0', '0', '--tilt', '5', '--angle-resolution', '-1'],
     '--angle-resolution: '),
    (['--euler', '0', '0', '0', '--tilt', '5', '--resolution', '0'], '--resolution: '),
])
def test_bad_total_workspace_arguments_exit_2_with_the_reason(capsys, extra, message):
    with pytest.raises(SystemExit) as stop:
        main(['total-workspace', '--params-file', str(PAPER_FILE)] + extra)
    assert stop.value.code == 2
    error = capsys.readouterr().err
    assert error.startswith('wire-interference: error: ') and message in error, error


@pytest.mark.parametrize('command', [WORKSPACE, TOTAL], ids=['workspace', 'total-workspace'])
def test_two_points_of_a_cell_are_connected_by_a_certified_witness(tmp_path, capsys, command):
    """Exit code 0, the witness in the JSON and in a path file that ``path`` certifies."""
    witness = tmp_path / 'witness.csv'
    code = main(command + ['--connect', '-1', '0.5', '0', '1', '-0.5', '0.5', '--witness',
                           str(witness), '--json', str(tmp_path / 'c.json')])
    text = capsys.readouterr().out
    entry = json.loads((tmp_path / 'c.json').read_text())['connection']
    assert code == 0 and entry['answer'] == 'connected', entry['reason']
    assert 'CONNECTED' in text and entry['witness'][0][:3] == [-1.0, 0.5, 0.0]
    path = ['path', '--params-file', str(PAPER_FILE), '--path', str(witness), '--no-bodies']
    assert main(path) == 0, 'the path check certifies the witness'


def test_a_point_outside_the_limits_is_separated_from_any_other(capsys):
    assert main(WORKSPACE + ['--connect', '0', '0', '0', '0', '0', '9']) == 1
    assert 'SEPARATED' in capsys.readouterr().out


def test_witness_goes_with_connect(capsys):
    with pytest.raises(SystemExit) as stop:
        main(WORKSPACE + ['--witness', 'w.csv'])
    assert stop.value.code == 2
    assert '--witness: goes with --connect' in capsys.readouterr().err
