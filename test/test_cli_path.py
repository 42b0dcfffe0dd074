"""``wire-interference path``: the certified path check from the command line."""

import json

from conftest import CONFIG
import pytest
from robots import PAPER_FILE

from wire_interference.cli.main import main

EXAMPLE = CONFIG / 'merlet2004_path.csv'
PATH = ['path', '--params-file', str(PAPER_FILE), '--no-bodies']
VIOLATION_KEYS = {'segment', 'fraction', 'clear_until', 'position', 'quaternion', 'kind',
                  'subject', 'value'}
#: The example's rows (x, y, z, then z-x-z Euler angles in degrees).
ROWS = [row.split(',') for row in EXAMPLE.read_text().splitlines()[1:]]


def run(capsys, path, *extra):
    """Return (exit code, JSON document) of a path check of ``path``."""
    code = main(PATH + ['--path', str(path), '--json', *extra])
    return code, json.loads(capsys.readouterr().out)


def write_csv(tmp_path, header, rows, name='path.csv'):
    path = tmp_path / name
    path.write_text('\n'.join([header] + [','.join(map(str, row)) for row in rows]) + '\n')
    return path


def test_the_example_crosses_an_interference_line_between_waypoints(capsys, tmp_path):
    code, document = run(capsys, EXAMPLE)
    assert code == 1
    assert {'valid', 'certified', 'violations', 'min_margin', 'min_margin_at',
            'segments_checked', 'pieces'} <= set(document)
    assert document['valid'] is False and document['certified'] is True
    assert document['segments_checked'] == 3 and document['pieces'] >= 3
    first = document['violations'][0]
    assert VIOLATION_KEYS <= set(first)
    assert first['segment'] == 1 and 0.6 < first['fraction'] < 0.75
    assert first['clear_until'] == first['fraction']  # a crossing: the start of its piece
    assert first['kind'] == 'pair_crossing' and first['wires'] == [0, 2]
    assert len(first['position']) == 3 and len(first['quaternion']) == 4
    assert document['min_margin'] == 0.0  # the wires meet where they cross
    assert set(document['min_margin_at']) == {'segment', 'fraction'}
    # The waypoints alone are all clear: no sample of them shows the crossing.
    for row in ROWS:
        assert main(['check', '--params-file', str(PAPER_FILE), '--no-bodies',
                     '--pose', *row[:3], '--euler', *row[3:], '--json']) == 0
        capsys.readouterr()
    figure = tmp_path / 'path.png'
    assert main(PATH + ['--path', str(EXAMPLE), '--figure', str(figure)]) == 1
    text = capsys.readouterr().out
    assert 'NOT VALID' in text and 'wires 1-3' in text
    assert figure.read_bytes().startswith(b'\x89PNG')


def test_a_path_clear_of_every_line_is_valid_with_exit_code_0(capsys, tmp_path):
    path = write_csv(tmp_path, 'x,y,z,psi,theta,phi', ROWS[:2])
    code, document = run(capsys, path)
    assert code == 0
    assert document['valid'] is True and document['certified'] is True
    assert document['violations'] == [] and document['min_margin'] > 0.0


def test_quaternion_csv_yaml_and_json_paths_agree(capsys, tmp_path):
    _, reference = run(capsys, EXAMPLE)
    quaternions = [reference['violations'][0]['quaternion']] * len(ROWS)
    records = [dict(zip(('x', 'y', 'z'), map(float, row[:3])), t=0.5 * k,
                    **dict(zip(('qx', 'qy', 'qz', 'qw'), q)))
               for k, (row, q) in enumerate(zip(ROWS, quaternions))]
    csv_path = write_csv(tmp_path, 'x,y,z,qx,qy,qz,qw,t',
                         [[r[key] for key in ('x', 'y', 'z', 'qx', 'qy', 'qz', 'qw', 't')]
                          for r in records])
    json_path = tmp_path / 'path.json'
    json_path.write_text(json.dumps(records))
    yaml_path = tmp_path / 'path.yaml'
    yaml_path.write_text(''.join(f'- {json.dumps(r)}\n' for r in records))
    documents = [run(capsys, path)[1] for path in (csv_path, json_path, yaml_path)]
    for document in documents:
        assert document['violations'][0]['wires'] == [0, 2]
        assert document['violations'][0]['fraction'] == pytest.approx(
            reference['violations'][0]['fraction'], abs=1e-3)


@pytest.mark.parametrize('header, rows, message', [
    ('x,y,z,psi,theta,phi', [ROWS[0], ROWS[1][:3] + ['nan', 30, 0]],
     "line 3: psi = 'nan' is not finite"),
    ('x,y,z,qx,qy,qz,qw', [[0, 0, 0, 0, 0, 0, 1], [0.1, 0, 0, 0, 0, 0, 0]],
     'line 3: zero quaternion'),
    ('x,y,z,psi,theta,phi', [ROWS[0]], 'at least 2 are needed'),
    ('x,y,z,psi,theta,phi,speed', [ROWS[0] + [1], ROWS[1] + [1]],
     "the header: unknown column 'speed'"),
    ('x,y,psi,theta,phi', [ROWS[0][:2] + ROWS[0][3:]] * 2, "the header: missing 'z'"),
    ('x,y,z,psi,theta,phi', [ROWS[0], ROWS[1][:5]], 'line 3: 5 values for 6 columns'),
    ('x,y,z,psi,theta,phi,t', [ROWS[0] + [1], ROWS[1] + [0]],
     "line 3: t = 0 is before the previous pose's 1"),
    ('x,y,z,psi,theta,phi', [ROWS[0], ['a'] + ROWS[1][1:]], "line 3: x = 'a' is not a number"),
])
def test_bad_path_files_exit_2_with_the_row_and_the_reason(capsys, tmp_path, header, rows,
                                                           message):
    path = write_csv(tmp_path, header, rows)
    with pytest.raises(SystemExit) as raised:
        main(PATH + ['--path', str(path)])
    assert raised.value.code == 2
    error = capsys.readouterr().err
    assert message in error and 'Traceback' not in error


@pytest.mark.parametrize('text, message', [
    ('{x: 1}', 'must hold a list of records'),
    ('[{x: 0, y: 0, z: 0, psi: 0, theta: 0, phi: 0}, {x: 1, y: 0, z: 0}]',
     'record 1: no complete orientation'),
    ('[a, [', 'cannot parse'),
])
def test_bad_yaml_paths_exit_2_with_the_record_and_the_reason(capsys, tmp_path, text, message):
    path = tmp_path / 'path.yaml'
    path.write_text(text)
    with pytest.raises(SystemExit) as raised:
        main(PATH + ['--path', str(path)])
    assert raised.value.code == 2
    assert message in capsys.readouterr().err


def test_a_resolution_that_is_not_positive_exits_2(capsys):
    with pytest.raises(SystemExit) as raised:
        main(PATH + ['--path', str(EXAMPLE), '--resolution', '0'])
    assert raised.value.code == 2
    assert '--resolution: 0 is not positive' in capsys.readouterr().err
