"""
Design sweeps (``wire-interference sweep``) on Dask.

The cases of a sweep file, each case's result against the analysis run by hand, and runs on
Dask: a local cluster, a resumed journal, and a real ``dask scheduler`` with two ``dask
worker`` processes on loopback, one of them killed in the middle, giving the same table as
the local run.
"""

import csv
import dataclasses
import json
import math
import os
import pathlib
import signal
import subprocess
import sys
import time

from conftest import CONFIG, PROCESS_TIMEOUT
import numpy as np
import pytest
from robots import PAPER_FILE

from wire_interference.analysis.orientation_sets import euler_box
from wire_interference.analysis.parameter_file import (DEFAULT_NODE_NAME, load_parameter_file,
                                                       load_robot)
from wire_interference.analysis.robot import WireRobot
from wire_interference.analysis.section import analyse_section
from wire_interference.analysis.total_workspace import analyse_total_workspace
from wire_interference.analysis.workspace import analyse_workspace
from wire_interference.cli.main import main
from wire_interference.errors import InputError
from wire_interference.geometry.rotation import euler_zxz_to_matrix
from wire_interference.sweeps.cases import Job, run_case
from wire_interference.sweeps.spec import load_sweep, MEASURES, sweep_from_mapping
import yaml

BASE = load_parameter_file(PAPER_FILE, DEFAULT_NODE_NAME)
#: A small sweep: 2 orientations x 3 anchor scales of the wires-only workspace, one of them
#: (max_wire_length 0.5, below min_wire_length) an invalid design that must fail alone.
SMALL = {'analysis': 'workspace', 'bodies': False, 'resolution': 0.3,
         'orientations': [[70, 30, 0], [20, 30, 0]],
         'designs': {'anchor_scale': [0.9, 1.0, 1.1], 'max_wire_length': [5.0, 0.5]}}
#: Columns that depend on where and how fast a case ran, not on its inputs.
RUN_COLUMNS = ('seconds', 'worker')


def _spec_file(folder, spec):
    path = pathlib.Path(folder) / 'sweep.yaml'
    path.write_text(yaml.safe_dump({'sweep': spec}))
    return path


def _table(path):
    """Return the rows of a results.csv without the run columns."""
    with open(path, newline='') as stream:
        return [{k: v for k, v in row.items() if k not in RUN_COLUMNS}
                for row in csv.DictReader(stream)]


def test_the_cases_are_every_combination_in_order_with_stable_keys():
    sweep = sweep_from_mapping(SMALL, BASE)
    assert sweep.parameters == ('psi', 'theta', 'phi', 'anchor_scale', 'max_wire_length')
    assert [tuple(c.values.values()) for c in sweep.cases][:3] == [
        (70.0, 30.0, 0.0, 0.9, 5.0), (70.0, 30.0, 0.0, 0.9, 0.5), (70.0, 30.0, 0.0, 1.0, 5.0)]
    assert len(sweep.cases) == 12 and sweep.axis == 'psi' and sweep.measure == 'free'
    again = sweep_from_mapping(dict(SMALL), dict(BASE))
    assert [c.key for c in again.cases] == [c.key for c in sweep.cases]
    assert len({c.key for c in sweep.cases}) == 12
    finer = sweep_from_mapping(dict(SMALL, resolution=0.2), BASE)
    other_robot = sweep_from_mapping(SMALL, dict(BASE, wire_diameter=0.01))
    for changed in (finer, other_robot):
        assert not {c.key for c in changed.cases} & {c.key for c in sweep.cases}


def test_a_grid_of_orientations_and_the_sets_of_a_total_workspace_sweep():
    sweep = sweep_from_mapping({'analysis': 'total-workspace',
                                'orientations': {'psi': [0, 10], 'theta': [30, 40]},
                                'sets': {'tilt': [1, 2], 'yaw_spread': [5]}}, BASE)
    assert sweep.parameters == ('psi', 'theta', 'phi', 'tilt', 'yaw_spread')
    assert len(sweep.cases) == 8 and sweep.cases[-1].values == {
        'psi': 10.0, 'theta': 40.0, 'phi': 0.0, 'tilt': 2.0, 'yaw_spread': 5.0}
    assert sweep.measures == MEASURES['total-workspace']


@pytest.mark.parametrize('change, entry', [
    ({'analysis': 'volume'}, 'sweep.analysis'),
    ({'orientations': 'up'}, 'sweep.orientations'),
    ({'orientations': [[1, 2]]}, 'sweep.orientations[0]'),
    ({'designs': {'anchor_scale': [0.0]}}, 'sweep.designs.anchor_scale'),
    ({'designs': {'colour': [1]}}, 'sweep.designs.colour'),
    ({'designs': {'anchor_move': {'wire': '9', 'direction': [1, 0, 0], 'offsets': [0]}}},
     'sweep.designs.anchor_move.wire'),
    ({'resolution': -1}, 'sweep.resolution'),
    ({'sets': 'wide'}, 'sweep.sets'),
    ({'analysis': 'section', 'sets': {'tilt': [1]}}, 'sweep.sets'),
    ({'z': [0.0]}, 'sweep.z'),
    ({'measure': 'area'}, 'sweep.measure'),
    ({'axis': 'z'}, 'sweep.axis'),
    ({'speed': 1}, 'sweep.speed'),
    ({'bodies': 'no'}, 'sweep.bodies'),
    ({'designs': {'anchor_scale': [1.0, 1.0]}}, 'sweep'),
    ({'designs': {'payload_mass': [100.0]}}, 'sweep.designs.payload_mass'),  # tensions off
    ({'box': [0, 0, 0, 1, 1]}, 'sweep.box'),
    ({'box': [0, 0, 0, 1, -1, 1]}, 'sweep.box'),
    ({'analysis': 'section', 'z': [0.0], 'box': [0, 0, 0, 1, 1, 1]}, 'sweep.box'),
])
def test_a_bad_sweep_file_is_refused_naming_the_entry(change, entry):
    with pytest.raises(InputError) as raised:
        sweep_from_mapping(dict(SMALL, **change), BASE)
    assert raised.value.parameter == entry


def test_a_case_is_the_analysis_of_its_design_and_a_bad_design_fails_alone():
    spec = dict(SMALL, designs={'anchor_scale': [1.2],
                                'anchor_move': {'wire': '2', 'direction': [0, 0, 2],
                                                'offsets': [0.25]},
                                'platform_scale': [1.5]})
    case = sweep_from_mapping(spec, BASE).cases[0]
    record = run_case(Job('workspace', sweep_from_mapping(spec, BASE).settings, BASE,
                          case.index, case.key, case.values))
    assert record['error'] == ''
    # The same design by hand: anchors 1.2 times as far from their centre, anchor 2 raised by
    # 0.25, the attachment points 1.5 times as far from C; wires only.
    anchors = np.array(BASE['anchors'], dtype=float).reshape(-1, 3)
    anchors = anchors.mean(axis=0) + 1.2 * (anchors - anchors.mean(axis=0))
    anchors[1, 2] += 0.25
    robot = WireRobot(anchors, 1.5 * np.array(BASE['attachments'], dtype=float).reshape(-1, 3),
                      np.full(6, 1.0), np.full(6, 5.0), tuple('123456'))
    analysis = analyse_workspace(robot, euler_zxz_to_matrix(70, 30, 0), None, 0.3)
    assert record['free'] == analysis.volumes['free']
    assert record['cells'] == len(analysis.cells)
    broken = sweep_from_mapping(SMALL, BASE).cases[1]
    failed = run_case(Job('workspace', sweep_from_mapping(SMALL, BASE).settings, BASE,
                          broken.index, broken.key, broken.values))
    assert failed['max_wire_length'] == 0.5 and 'min_wire_length' in failed['error']
    assert failed['free'] is None


def test_a_section_case_and_a_total_workspace_case_are_their_analyses():
    section = sweep_from_mapping({'analysis': 'section', 'orientations': [[70, 30, 0]],
                                  'z': [0.0, 0.5], 'bodies': False}, BASE)
    total = sweep_from_mapping({'analysis': 'total-workspace', 'orientations': [[70, 30, 0]],
                                'sets': {'spread': [[1, 1, 1]]}, 'resolution': 0.5,
                                'angle_resolution': 1.0, 'bodies': False}, BASE)
    robot = dataclasses.replace(load_robot(PAPER_FILE), platform=None, obstacles=())
    rotation = euler_zxz_to_matrix(70, 30, 0)
    for case in section.cases:
        record = run_case(Job('section', section.settings, BASE, case.index, case.key,
                              case.values))
        analysis = analyse_section(robot, rotation, case.values['z'])
        assert record['area'] == analysis.workspace.area
        assert record['cells'] == len(analysis.cells)
    case = total.cases[0]
    record = run_case(Job('total-workspace', total.settings, BASE, 0, case.key, case.values))
    analysis = analyse_total_workspace(robot, euler_box((70, 30, 0), (1, 1, 1)), None, 0.5,
                                       math.radians(1.0))
    assert record['error'] == '' and record['free'] == analysis.volumes['free']
    assert record['cells'] == len(analysis.cells)
    assert record['fragments'] == analysis.volumes['fragments']


def test_a_local_sweep_writes_its_table_resumes_and_records_the_failed_cases(
        tmp_path, capsys):
    spec = _spec_file(tmp_path, SMALL)
    arguments = ['sweep', '--params-file', str(PAPER_FILE), '--sweep', str(spec),
                 '--out', str(tmp_path / 'out'), '--workers', '2']
    assert main(arguments) == 1  # the invalid designs failed; the others are in the table
    rows = _table(tmp_path / 'out' / 'results.csv')
    assert [int(row['case']) for row in rows] == list(range(12))
    assert all(bool(row['error']) == (row['max_wire_length'] == '0.5') for row in rows)
    assert (tmp_path / 'out' / 'free.png').stat().st_size > 0
    # Resumed: the finished cases come from the journal (a torn last line is skipped), the
    # failed ones run again, and the table is the same.
    with open(tmp_path / 'out' / 'results.jsonl', 'a') as stream:
        stream.write('{"key": "torn')
    capsys.readouterr()
    assert main(arguments) == 1
    assert '6 cases run and 6 taken from the journal' in capsys.readouterr().out
    assert _table(tmp_path / 'out' / 'results.csv') == rows


@pytest.mark.slow
def test_an_interrupted_sweep_says_so_and_the_same_command_resumes_it(tmp_path):
    spec = _spec_file(tmp_path, dict(SMALL, resolution=0.06, orientations=[[70, 30, 0]],
                                     designs={'anchor_scale': [0.9, 0.95, 1.0, 1.05, 1.1,
                                                               1.15, 1.2, 1.25]}))
    out, journal = tmp_path / 'out', tmp_path / 'out' / 'results.jsonl'
    arguments = ['sweep', '--params-file', str(PAPER_FILE), '--sweep', str(spec), '--out',
                 str(out), '--workers', '1', '--no-figure']
    # The handler Python sets when SIGINT is not ignored: a suite started in the background of
    # a script (test-under-load, nohup ... &) passes SIGINT on ignored, as a shell's job is.
    sweep = subprocess.Popen(
        [sys.executable, '-c', 'import signal; signal.signal(signal.SIGINT, '
         'signal.default_int_handler); from wire_interference.cli.main import console; '
         'console()', *arguments], env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)),
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        _wait(lambda: journal.exists() and journal.read_text().count('\n') >= 1,
              'first record')
        sweep.send_signal(signal.SIGINT)
        output, _ = sweep.communicate(timeout=PROCESS_TIMEOUT)
    finally:
        if sweep.poll() is None:
            sweep.kill()
            sweep.wait(PROCESS_TIMEOUT)
    assert sweep.returncode == 130, output[-3000:]
    assert 'interrupted' in output and 'the same command resumes it' in output
    finished = journal.read_text().count('\n')
    assert 1 <= finished < 8, 'the sweep ended before it was interrupted: it proves nothing'
    # The interrupted run wrote no table; the resumed one runs only the cases left.
    assert not (out / 'results.csv').exists()
    assert main(arguments) == 0
    rows = _table(out / 'results.csv')
    assert [int(row['case']) for row in rows] == list(range(8))
    assert journal.read_text().count('\n') == 8


@pytest.mark.parametrize('options, message', [
    (['--workers', '0'], '--workers: 0 is not at least 1'),
    (['--workers', '2', '--scheduler', 'tcp://127.0.0.1:8786'], '--workers: a local cluster'),
])
def test_the_command_refuses_bad_options_with_exit_code_2(tmp_path, capsys, options, message):
    spec = _spec_file(tmp_path, SMALL)
    with pytest.raises(SystemExit) as raised:
        main(['sweep', '--params-file', str(PAPER_FILE), '--sweep', str(spec), *options])
    assert raised.value.code == 2 and message in capsys.readouterr().err


def test_the_example_sweep_file_is_valid():
    sweep = load_sweep(CONFIG / 'merlet2004_sweep.yaml', BASE)
    assert len(sweep.cases) == 30 and sweep.axis == 'anchor_scale'


def test_a_payload_case_is_the_workspace_of_the_heavier_platform_in_the_sweeps_box():
    """The example of CoGiRo: each case adds its payload to platform_mass, in the file's box."""
    base = load_parameter_file(CONFIG / 'cogiro.yaml', DEFAULT_NODE_NAME)
    sweep = load_sweep(CONFIG / 'cogiro_payload_sweep.yaml', base)
    assert [c.values['payload_mass'] for c in sweep.cases] == [0, 100, 200, 300, 400, 500]
    assert sweep.settings['box'] == (-7.0, -5.0, 0.0, 7.0, 5.0, 5.0)
    assert 'tensions' in sweep.measures
    case = sweep.cases[3]
    record = run_case(Job('workspace', dict(sweep.settings, resolution=0.6), base, case.index,
                          case.key, case.values))
    robot = load_robot(CONFIG / 'cogiro.yaml')
    heavier = dataclasses.replace(robot, statics=dataclasses.replace(
        robot.statics, mass=robot.statics.mass + 300.0))
    analysis = analyse_workspace(heavier, np.eye(3), sweep.settings['box'], 0.6)
    assert record['error'] == '' and record['free'] == analysis.volumes['free']
    assert record['tensions'] == analysis.volumes['tensions'] > 0.0


def _wait(condition, what, timeout=PROCESS_TIMEOUT):
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, f'no {what} within {timeout:g} s'
        time.sleep(0.1)


@pytest.mark.slow
def test_a_real_cluster_with_a_worker_killed_gives_the_local_table(tmp_path):
    spec = _spec_file(tmp_path, dict(SMALL, resolution=0.04,
                                     designs={'anchor_scale': [0.9, 0.95, 1.0, 1.05, 1.1,
                                                               1.15]}))
    local = tmp_path / 'local'
    assert main(['sweep', '--params-file', str(PAPER_FILE), '--sweep', str(spec),
                 '--out', str(local), '--workers', '1', '--no-figure']) == 0
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    address_file, journal = tmp_path / 'scheduler.json', tmp_path / 'remote' / 'results.jsonl'
    daemons, sweep = [], None

    def start(*arguments):
        daemons.append(subprocess.Popen([sys.executable, '-m', 'dask', *arguments], env=env,
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                        start_new_session=True))
        return daemons[-1]

    def lines():
        return journal.read_text().count('\n') if journal.exists() else 0

    try:
        start('scheduler', '--host', '127.0.0.1', '--port', '0', '--no-dashboard',
              '--scheduler-file', str(address_file))
        _wait(lambda: address_file.exists() and address_file.stat().st_size, 'scheduler file')
        address = json.loads(address_file.read_text())['address']
        assert address.startswith('tcp://127.0.0.1:')
        workers = [start('worker', address, '--nthreads', '1', '--no-nanny', '--host',
                         '127.0.0.1', '--no-dashboard') for _ in range(2)]
        sweep = subprocess.Popen(
            [sys.executable, '-c', 'from wire_interference.cli.main import console; console()',
             'sweep', '--params-file', str(PAPER_FILE), '--sweep', str(spec), '--out',
             str(tmp_path / 'remote'), '--scheduler', address, '--no-figure'],
            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        _wait(lambda: lines() >= 1, 'first record')
        workers[0].kill()
        assert lines() < 12, 'the sweep ended before a worker was killed: it proves nothing'
        output, _ = sweep.communicate(timeout=PROCESS_TIMEOUT)
        assert sweep.returncode == 0, output[-3000:]
    finally:
        if sweep is not None and sweep.poll() is None:
            sweep.kill()
            sweep.wait(PROCESS_TIMEOUT)
        for daemon in daemons:
            if daemon.poll() is None:
                os.killpg(daemon.pid, signal.SIGKILL)
            daemon.wait(PROCESS_TIMEOUT)
    assert _table(tmp_path / 'remote' / 'results.csv') == _table(local / 'results.csv')
