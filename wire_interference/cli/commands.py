"""
The runners of the CLI's commands: from parsed arguments to documents, figures and exit codes.

Each ``run_<command>`` reads the robot and the command's options, runs the analysis, writes
the JSON document (``cli.documents``) and the figure (``cli.figure``) asked for, prints its
summary (``cli.summaries``) and returns the exit code; bad input raises InputError naming
the option, which ``cli.main`` turns into exit code 2.
"""

import dataclasses
import json
import math
import pathlib
import sys

from wire_interference.analysis.connection import connect, CONNECTED, EXIT_CODES
from wire_interference.analysis.evaluation import PoseEvaluator
from wire_interference.analysis.orientation_sets import euler_box, tilt_cone
from wire_interference.analysis.parameter_file import load_parameter_file, load_robot
from wire_interference.analysis.parameters import robot_from_parameters
from wire_interference.analysis.path_check import check_path
from wire_interference.analysis.section import analyse_section
from wire_interference.analysis.states import TensionState
from wire_interference.analysis.total_workspace import analyse_total_workspace
from wire_interference.analysis.workspace import analyse_workspace
from wire_interference.cli.documents import (check_document, path_document, section_document,
                                             total_workspace_document, workspace_document)
from wire_interference.cli.path_file import read_path, write_path
from wire_interference.cli.summaries import (check_table, path_summary, section_summary,
                                             total_workspace_summary, workspace_summary)
from wire_interference.errors import InputError
from wire_interference.geometry.rotation import euler_zxz_to_matrix, quaternion_to_matrix
from wire_interference.sweeps.engine import run_sweep
from wire_interference.sweeps.spec import load_sweep
from wire_interference.tensions.capacity import CapacityEvaluator


def run_section(arguments):
    """Analyse one section and write the requested outputs."""
    robot = _robot(arguments)
    rotation, euler = _rotation(arguments)
    z = _finite(arguments.z, '--z')
    extent = _extent(arguments.extent)
    if arguments.arc_segments < 8:
        raise InputError('--arc-segments', f'{arguments.arc_segments} is below 8')
    figure = _figure_path(arguments.figure)
    analysis = analyse_section(robot, rotation, z, extent, arguments.arc_segments)
    document = section_document(robot, analysis, euler)
    points = arguments.point or []
    if points:
        document['located'] = [{'point': point, 'cell': analysis.locate(point),
                                'where': analysis.place(point)} for point in points]
    _write_json(document, arguments.json)
    if figure is not None:
        from wire_interference.cli.figure import draw_section
        draw_section(robot, analysis, figure, _orientation_text(euler, document['quaternion']),
                     points)
    if arguments.json != '-':
        print(section_summary(robot, analysis, document, figure))
    return 0


def run_check(arguments):
    """Evaluate one pose and print the report (table or JSON); 0 when safe, else 1."""
    robot = _robot(arguments)
    rotation, _ = _rotation(arguments)
    position = [_finite(v, '--pose') for v in arguments.pose]
    warning = _finite(arguments.warning_distance, '--warning-distance')
    if warning < 0.0:
        raise InputError('--warning-distance', f'{warning:g} is negative')
    report = PoseEvaluator(robot).evaluate(position, rotation)
    tensions = CapacityEvaluator.of_robot(robot)
    capacity = None if tensions is None else tensions.evaluate(position, rotation)
    document = check_document(robot, report, position, rotation, warning, capacity)
    if arguments.json:
        _write_json(document, '-')
    else:
        print(check_table(document))
    held = capacity is None or capacity.state == TensionState.HELD
    return 1 if document['interference'] or not document['within_limits'] or not held else 0


def run_path(arguments):
    """Check a planned path; print the report (text or JSON); 0 when valid, else 1."""
    robot = _robot(arguments)
    resolution = _finite(arguments.resolution, '--resolution')
    if resolution <= 0.0:
        raise InputError('--resolution', f'{resolution:g} is not positive')
    figure = _figure_path(arguments.figure)
    positions, quaternions, labels = read_path(arguments.path)
    report = check_path(robot, positions, quaternions, resolution, labels=labels)
    document = path_document(robot, report, resolution)
    if figure is not None:
        from wire_interference.cli.figure import draw_path
        draw_path(robot, positions, quaternions, report, figure)
    if arguments.json:
        _write_json(document, '-')
    else:
        print(path_summary(robot, report, document, figure))
    return 0 if report.valid else 1


def run_workspace(arguments):
    """Analyse the constant-orientation workspace and write the requested outputs."""
    robot = _robot(arguments)
    rotation, euler = _rotation(arguments)
    resolution = arguments.resolution
    if resolution is not None and _finite(resolution, '--resolution') <= 0.0:
        raise InputError('--resolution', f'{resolution:g} is not positive')
    box = None if arguments.box is None else [_finite(v, '--box') for v in arguments.box]
    points = [[_finite(v, '--point') for v in point] for point in arguments.point or []]
    figure = _figure_path(arguments.figure)
    try:
        analysis = analyse_workspace(robot, rotation, box, resolution)
    except InputError as error:
        raise InputError(f'--{error.parameter}', error.problem) from None
    document = workspace_document(robot, analysis, euler)
    if points:
        document['located'] = [{'point': point, 'cell': analysis.locate(point),
                                'where': analysis.place(point)} for point in points]
    connection = _connection(robot, analysis, arguments, document)
    _write_json(document, arguments.json)
    if figure is not None:
        from wire_interference.cli.figure import draw_workspace
        draw_workspace(analysis, figure, _orientation_text(euler, document['quaternion']))
    if arguments.json != '-':
        print(workspace_summary(robot, document, figure))
    return 0 if connection is None else EXIT_CODES[connection.answer]


def run_total_workspace(arguments):
    """Analyse the total orientation workspace of a set and write the requested outputs."""
    robot = _robot(arguments)
    rotation, euler = _rotation(arguments)
    if arguments.spread is not None:
        if euler is None:
            raise InputError('--spread', 'an Euler box needs its centre as --euler')
        spread = [_finite(v, '--spread') for v in arguments.spread]
        orientations = _option(lambda: euler_box(euler, spread))
    else:
        orientations = _option(lambda: tilt_cone(rotation, arguments.tilt, arguments.yaw_spread))
    box = None if arguments.box is None else [_finite(v, '--box') for v in arguments.box]
    angle = arguments.angle_resolution
    angle = None if angle is None else math.radians(_finite(angle, '--angle-resolution'))
    points = [[_finite(v, '--point') for v in point] for point in arguments.point or []]
    analysis = _option(lambda: analyse_total_workspace(robot, orientations, box,
                                                       arguments.resolution, angle))
    document = total_workspace_document(robot, analysis)
    if points:
        document['located'] = [{'point': point, 'where': analysis.place(point)}
                               for point in points]
    connection = _connection(robot, analysis, arguments, document)
    _write_json(document, arguments.json)
    if arguments.json != '-':
        print(total_workspace_summary(robot, document))
    return 0 if connection is None else EXIT_CODES[connection.answer]


def _connection(robot, analysis, arguments, document):
    """Answer ``--connect`` into the document, write ``--witness``; return the Connection."""
    if arguments.connect is None:
        if arguments.witness is not None:
            raise InputError('--witness', 'goes with --connect')
        return None
    values = [_finite(v, '--connect') for v in arguments.connect]
    connection = connect(robot, analysis, values[:3], values[3:])
    entry = {'start': values[:3], 'end': values[3:], 'answer': connection.answer,
             'reason': connection.reason, 'witness': None}
    if connection.answer == CONNECTED:
        entry['witness'] = [[*map(float, p), *map(float, q)] for p, q in
                            zip(connection.positions, connection.quaternions)]
        if arguments.witness is not None:
            write_path(arguments.witness, connection.positions, connection.quaternions)
            entry['witness_file'] = arguments.witness
    document['connection'] = entry
    return connection


def run_sweep_command(arguments):
    """Run a design sweep on Dask; write its journal, table and figure."""
    base = load_parameter_file(arguments.params_file, arguments.node_name)
    robot_from_parameters(base)  # the robot as described must be valid, its variants may fail
    sweep = load_sweep(arguments.sweep, base)
    if arguments.workers is not None and arguments.workers < 1:
        raise InputError('--workers', f'{arguments.workers} is not at least 1')
    if arguments.workers is not None and arguments.scheduler:
        raise InputError('--workers', "a local cluster's; a given cluster has its own workers")
    out = pathlib.Path(arguments.out or f'{pathlib.Path(arguments.sweep).stem}-results')
    where = arguments.scheduler or 'a local cluster'
    print(f'sweep: {len(sweep.cases)} cases of {sweep.analysis} on {where}; results in {out}',
          flush=True)
    try:
        result = run_sweep(sweep, out, arguments.scheduler, arguments.workers,
                           _progress_bar(sys.stderr))
    except KeyboardInterrupt:
        print(f'\nsweep: interrupted; the finished cases are in {out}; the same command '
              'resumes it', file=sys.stderr)
        return 130
    figure = None
    if not arguments.no_figure and any(not record['error'] for record in result.records):
        from wire_interference.cli.figure import draw_sweep
        figure = out / f'{sweep.measure}.png'
        draw_sweep(sweep, result.records, figure)
    print(f'{result.computed} cases run and {result.resumed} taken from the journal in '
          f'{result.seconds:.1f} s; {result.failed} failed; table {result.table}'
          + ('' if figure is None else f'; figure {figure}'))
    for record in [r for r in result.records if r['error']][:5]:
        print(f'  case {record["case"]}: {record["error"]}')
    return 1 if result.failed else 0


def _progress_bar(stream, width=30):
    """Return a progress callback that draws a bar on ``stream`` (one line per case if no tty)."""
    terminal = stream.isatty()

    def show(done, total, failed, elapsed, left):
        filled = round(width * done / total)
        estimate = 'estimating the time left' if left is None else f'about {_clock(left)} left'
        text = (f'[{"#" * filled}{"." * (width - filled)}] {done}/{total} cases, {failed} '
                f'failed, {_clock(elapsed)} elapsed, {estimate}')
        stream.write(f'\r{text}' + ('\n' if done == total else '') if terminal else text + '\n')
        stream.flush()

    return show


def _clock(seconds):
    minutes, seconds = divmod(round(seconds), 60)
    return f'{minutes // 60}:{minutes % 60:02d}:{seconds:02d}'


def _option(make):
    """Return ``make()``, an InputError naming the command-line option of its parameter."""
    try:
        return make()
    except InputError as error:
        raise InputError(f'--{error.parameter.replace("_", "-")}', error.problem) from None


def _robot(arguments):
    robot = load_robot(arguments.params_file, arguments.node_name)
    if getattr(arguments, 'no_bodies', False):
        robot = dataclasses.replace(robot, platform=None, obstacles=())
    payload = getattr(arguments, 'payload', None)
    if payload is not None:
        if robot.statics is None:
            raise InputError('--payload', 'the robot has no tension analysis: set '
                                          'platform_mass and max_tension')
        if not (math.isfinite(payload) and payload >= 0.0):
            raise InputError('--payload', f'{payload:g} kg is not a finite mass >= 0')
        robot = dataclasses.replace(robot, statics=dataclasses.replace(
            robot.statics, mass=robot.statics.mass + payload))
    return robot


def _rotation(arguments):
    if arguments.euler is not None:
        return euler_zxz_to_matrix(*arguments.euler, parameter='--euler'), arguments.euler
    return quaternion_to_matrix(arguments.quaternion, parameter='--quaternion'), None


def _finite(value, name):
    if not math.isfinite(value):
        raise InputError(name, f'{value} is not finite')
    return value


def _extent(extent):
    if extent is None:
        return None
    xmin, xmax, ymin, ymax = (_finite(v, '--extent') for v in extent)
    if not (xmin < xmax and ymin < ymax):
        raise InputError('--extent', 'needs XMIN < XMAX and YMIN < YMAX')
    return (xmin, xmax, ymin, ymax)


def _figure_path(path):
    if path is None:
        return None
    from wire_interference.cli.figure import FIGURE_SUFFIXES
    if pathlib.Path(path).suffix.lower() not in FIGURE_SUFFIXES:
        raise InputError('--figure', f'{path} does not end in {" or ".join(FIGURE_SUFFIXES)}')
    return path


def _write_json(document, destination):
    if destination is None:
        return
    text = json.dumps(document, indent=1, allow_nan=False)
    if destination == '-':
        sys.stdout.write(text + '\n')
        return
    try:
        pathlib.Path(destination).write_text(text + '\n', encoding='utf-8')
    except OSError as error:
        raise InputError('--json', f'cannot write {destination}: {error.strerror}') from None


def _orientation_text(euler, quaternion):
    if euler is not None:
        return 'ψ = {:g}°, θ = {:g}°, φ = {:g}°'.format(*euler)
    return 'q = ({:.4g}, {:.4g}, {:.4g}, {:.4g})'.format(*quaternion)
