"""
``wire-interference``: offline analysis of a robot described by a ROS 2 parameter file.

Commands:

- ``section``: the workspace section and the interference lines at one height and
  orientation (the paper's Fig. 1), as JSON and as a figure;
- ``check``: one pose: is it safe, and how close is it to the limits and to interference?
  Exit code 0 when safe, 1 when a pair or wire interferes or a length is outside its limits.
- ``path``: a planned motion through poses: certified free of interference, or where not
  (``analysis.path_check``); exit code 0 when valid, 1 when not.
- ``workspace``: the certified constant-orientation workspace in 3-D and its
  interference-free cells (``analysis.workspace``), as text, JSON and a figure;
- ``total-workspace``: the positions free for every orientation of a set, certified
  (``analysis.total_workspace``), as text and JSON;
- ``sweep``: many cases of one analysis over orientations, sets and design changes, as tasks
  on Dask (``sweeps``): a table, a journal to resume from, a figure. Exit code 1 when a case
  failed (recorded with its error), 130 when interrupted (run it again to resume).

Invalid input prints ``wire-interference: error: <parameter>: <problem>`` and exits 2.
"""

import argparse
import dataclasses
import json
import math
import pathlib
import signal
import sys

from wire_interference.analysis.evaluation import PoseEvaluator
from wire_interference.analysis.orientation_sets import euler_box, tilt_cone
from wire_interference.analysis.parameter_file import (DEFAULT_NODE_NAME, load_parameter_file,
                                                       load_robot)
from wire_interference.analysis.parameters import robot_from_parameters
from wire_interference.analysis.path_check import check_path, DEFAULT_RESOLUTION, describe
from wire_interference.analysis.section import analyse_section, ARC_SEGMENTS
from wire_interference.analysis.total_workspace import (analyse_total_workspace, ANGLE_FRACTION,
                                                        POSITION_FRACTION)
from wire_interference.analysis.workspace import analyse_workspace, RESOLUTION_FRACTION
from wire_interference.cli.documents import (check_document, path_document, section_document,
                                             total_workspace_document, workspace_document)
from wire_interference.cli.path_file import read_path
from wire_interference.errors import InputError
from wire_interference.geometry.rotation import euler_zxz_to_matrix, quaternion_to_matrix
from wire_interference.sweeps.engine import run_sweep
from wire_interference.sweeps.spec import load_sweep


def console():
    """
    Run ``wire-interference`` as a program: ``main``, ending as a shell tool ends.

    A reader that goes away (``... | head``) ends it as it ends ``cat``: by SIGPIPE, quietly
    (the shell sees 141), instead of a BrokenPipeError traceback.
    """
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    sys.exit(main())


def main(argv=None):
    """Run the CLI; return the exit code (0; 1 for an unsafe pose or path; 2 for bad input)."""
    parser = _parser()
    arguments = parser.parse_args(argv)
    try:
        return arguments.command(arguments)
    except InputError as error:
        parser.exit(2, f'{parser.prog}: error: {error}\n')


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
        print(_section_summary(robot, analysis, document, figure))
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
    document = check_document(robot, report, position, rotation, warning)
    if arguments.json:
        _write_json(document, '-')
    else:
        print(_check_table(document))
    return 1 if document['interference'] or not document['within_limits'] else 0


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
        print(_path_summary(robot, report, document, figure))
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
    _write_json(document, arguments.json)
    if figure is not None:
        from wire_interference.cli.figure import draw_workspace
        draw_workspace(analysis, figure, _orientation_text(euler, document['quaternion']))
    if arguments.json != '-':
        print(_workspace_summary(robot, document, figure))
    return 0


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
    _write_json(document, arguments.json)
    if arguments.json != '-':
        print(_total_workspace_summary(robot, document))
    return 0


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


def _parser():
    parser = argparse.ArgumentParser(
        prog='wire-interference',
        description='Exact wire interference analysis of a wire robot (Merlet 2004).')
    commands = parser.add_subparsers(required=True, metavar='COMMAND')
    section = commands.add_parser(
        'section', help='workspace section and interference lines at Z = z (Fig. 1)',
        description='Workspace section and interference lines at Z = z for a fixed '
                    "orientation, as JSON and as the paper's Fig. 1.")
    _robot_arguments(section)
    section.add_argument('--z', type=float, required=True, help='height of the section')
    _orientation_arguments(section)
    section.add_argument('--extent', type=float, nargs=4,
                         metavar=('XMIN', 'XMAX', 'YMIN', 'YMAX'),
                         help='window of the output (default: the workspace section with a '
                              'margin)')
    section.add_argument('--json', metavar='OUT|-', help='write the JSON document here')
    section.add_argument('--figure', metavar='OUT.png|OUT.svg', help='write the figure here')
    section.add_argument('--point', type=float, nargs=2, action='append', metavar=('X', 'Y'),
                         help='report the cell containing this point (repeatable)')
    section.add_argument('--arc-segments', type=int, default=ARC_SEGMENTS,
                         help=f'polygon vertices per circle (default {ARC_SEGMENTS})')
    _no_bodies_argument(section)
    section.set_defaults(command=run_section)
    check = commands.add_parser(
        'check', help='lengths, distances, margins and states at one pose',
        description='Is this pose safe, and how close is it? Wire lengths against their '
                    "limits, every pair's wire distance and translational margin, every "
                    'wire against the end-effector and the obstacles.')
    _robot_arguments(check)
    check.add_argument('--pose', type=float, nargs=3, required=True, metavar=('X', 'Y', 'Z'),
                       help='position of C in frame_id')
    _orientation_arguments(check)
    check.add_argument('--warning-distance', type=float, default=0.0, metavar='W',
                       help='report "warning" for margins below W (default 0)')
    check.add_argument('--json', action='store_true', help='print the report as JSON')
    _no_bodies_argument(check)
    check.set_defaults(command=run_check)
    path = commands.add_parser(
        'path', help='certified check of a planned path through poses',
        description='Is the whole motion through these poses free of interference? C moves '
                    'on straight segments and the orientation by slerp between consecutive '
                    'poses; exit code 0 when certified valid, 1 when not (a violation, or a '
                    'piece that could not be proved at --resolution), 2 on bad input.')
    _robot_arguments(path)
    path.add_argument('--path', required=True, metavar='FILE',
                      help='CSV with a header (x,y,z,qx,qy,qz,qw or x,y,z,psi,theta,phi, '
                           'optionally t), or YAML/JSON: a list of such records')
    path.add_argument('--resolution', type=float, default=DEFAULT_RESOLUTION, metavar='R',
                      help='motion below which a piece is not subdivided further (default '
                           f'{DEFAULT_RESOLUTION:g}, in frame units)')
    _no_bodies_argument(path)
    path.add_argument('--json', action='store_true', help='print the report as JSON')
    path.add_argument('--figure', metavar='OUT.png|OUT.svg',
                      help='write the margins along the path here')
    path.set_defaults(command=run_path)
    workspace = commands.add_parser(
        'workspace', help='certified 3-D workspace and interference-free cells',
        description='The constant-orientation workspace in 3-D, certified: which boxes of '
                    'positions are outside the length limits, in a body region, free, or '
                    'undecided at --resolution, and the interference-free cells into which '
                    'the wire-wire interference regions cut the free part.')
    _robot_arguments(workspace)
    _orientation_arguments(workspace)
    workspace.add_argument('--box', type=float, nargs=6,
                           metavar=('X0', 'Y0', 'Z0', 'X1', 'Y1', 'Z1'),
                           help='the box of positions (default: one that holds every '
                                'position within the maximum lengths)')
    workspace.add_argument('--resolution', type=float, metavar='R',
                           help='edge below which a box is not split (default: '
                                f"1/{round(1 / RESOLUTION_FRACTION)} of the robot's scale)")
    workspace.add_argument('--point', type=float, nargs=3, action='append',
                           metavar=('X', 'Y', 'Z'),
                           help='report the cell containing this point (repeatable)')
    _no_bodies_argument(workspace)
    workspace.add_argument('--json', metavar='OUT|-', help='write the JSON document here')
    workspace.add_argument('--figure', metavar='OUT.png|OUT.svg',
                           help='write the figure (a stack of Z sections) here')
    workspace.set_defaults(command=run_workspace)
    total = commands.add_parser(
        'total-workspace', help='certified 3-D workspace free for every orientation of a set',
        description='The total orientation workspace, certified: which boxes of positions '
                    'are free for every orientation of the set (an Euler box, or a tilt cone '
                    'with a yaw range around the orientation given), proved out for one '
                    'orientation of it, witnessed not free at their centre, or undecided at '
                    'the resolutions.')
    _robot_arguments(total)
    _orientation_arguments(total)
    kind = total.add_mutually_exclusive_group(required=True)
    kind.add_argument('--spread', type=float, nargs=3, metavar=('DPSI', 'DTHETA', 'DPHI'),
                      help='the Euler box: each angle of --euler within +- this (degrees)')
    kind.add_argument('--tilt', type=float, metavar='MAX',
                      help="the tilt cone: the platform's z axis within MAX degrees of the "
                           "orientation's")
    total.add_argument('--yaw-spread', type=float, default=0.0, metavar='D',
                       help='with --tilt: turns about the platform z axis within +- D degrees '
                            '(default 0)')
    total.add_argument('--box', type=float, nargs=6,
                       metavar=('X0', 'Y0', 'Z0', 'X1', 'Y1', 'Z1'),
                       help='the box of positions (default: one that holds every position '
                            'within the maximum lengths at the centre orientation)')
    total.add_argument('--resolution', type=float, metavar='R',
                       help='edge below which a box of positions is not split (default: '
                            f"1/{round(1 / POSITION_FRACTION)} of the robot's scale)")
    total.add_argument('--angle-resolution', type=float, metavar='DEG',
                       help='angle bound below which a box of orientations is not split '
                            f"(default: 1/{round(1 / ANGLE_FRACTION)} of the set's spread)")
    total.add_argument('--point', type=float, nargs=3, action='append',
                       metavar=('X', 'Y', 'Z'), help='report what this point is (repeatable)')
    _no_bodies_argument(total)
    total.add_argument('--json', metavar='OUT|-', help='write the JSON document here')
    total.set_defaults(command=run_total_workspace)
    sweep = commands.add_parser(
        'sweep', help='many cases of an analysis over orientations and designs, on Dask',
        description='Run every case of a sweep file (what varies: orientations, orientation '
                    'sets, design changes; what each case computes: a workspace, a total '
                    'workspace or a section) as tasks on Dask, on a local cluster or a given '
                    'one. Results go to a journal as they arrive: the same command resumes '
                    'an interrupted sweep.')
    _robot_arguments(sweep)
    sweep.add_argument('--sweep', required=True, metavar='SPEC.yaml',
                       help='the sweep file (docs/cli.md; config/merlet2004_sweep.yaml)')
    sweep.add_argument('--scheduler', metavar='tcp://HOST:8786',
                       help="an existing Dask cluster's scheduler (default: a local cluster "
                            'of one worker process per core)')
    sweep.add_argument('--workers', type=int, metavar='N',
                       help='worker processes of the local cluster (default: one per core)')
    sweep.add_argument('--out', metavar='DIR',
                       help='where the journal, the table and the figure go (default: '
                            '<spec name>-results)')
    sweep.add_argument('--no-figure', action='store_true',
                       help='write no figure of the measure against the axis')
    sweep.set_defaults(command=run_sweep_command)
    return parser


def _robot_arguments(parser):
    parser.add_argument('--params-file', required=True, metavar='FILE',
                        help='ROS 2 parameter YAML file describing the robot')
    parser.add_argument('--node-name', default=DEFAULT_NODE_NAME, metavar='NAME',
                        help=f'node whose parameters to read (default {DEFAULT_NODE_NAME})')


def _no_bodies_argument(parser):
    parser.add_argument('--no-bodies', action='store_true',
                        help="wires only, as in the paper's Fig. 1: leave out the "
                             'end-effector and the obstacles')


def _orientation_arguments(parser):
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument('--euler', type=float, nargs=3, metavar=('PSI', 'THETA', 'PHI'),
                       help='z-x-z Euler angles in degrees: R = Rz(psi) Rx(theta) Rz(phi)')
    group.add_argument('--quaternion', type=float, nargs=4, metavar=('QX', 'QY', 'QZ', 'QW'),
                       help='orientation quaternion (normalised)')


def _robot(arguments):
    robot = load_robot(arguments.params_file, arguments.node_name)
    if getattr(arguments, 'no_bodies', False):
        robot = dataclasses.replace(robot, platform=None, obstacles=())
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


def _section_summary(robot, analysis, document, figure):
    crossing = [entry['name'] for entry in document['interference_lines']
                if entry['segments'] or entry['points'] or entry['regions']]
    everywhere = [entry['name'] for entry in document['interference_lines']
                  if entry['everywhere']]
    lines = [f'section Z = {analysis.z:g} of {robot.wire_count} wires in {robot.frame_id!r}: '
             f'workspace area {analysis.workspace.area:.6g}, '
             f'{len(analysis.cells)} interference-free cell(s)',
             f'pairs with interference lines in the extent: {", ".join(crossing) or "none"}']
    if everywhere:
        lines.append(f'pairs crossing at every position: {", ".join(everywhere)}')
    for key, what in (('platform_regions', 'the end-effector'), ('obstacle_regions', None)):
        for entry in document[key]:
            if entry['area'] > 0.0:
                body = what or f'obstacle {entry["obstacle"]!r}'
                lines.append(f'wire {entry["name"]} meets {body} on an area of '
                             f'{entry["area"]:.4g} of the extent')
    for entry in document.get('located', []):
        x, y = entry['point']
        lines.append(f'point ({x:g}, {y:g}): {entry["where"]}')
    if figure is not None:
        lines.append(f'figure written to {figure}')
    return '\n'.join(lines)


def _total_workspace_summary(robot, document):
    volumes, pieces = document['volumes'], document['pieces']
    lines = [f'total orientation workspace of {robot.wire_count} wires in {robot.frame_id!r}'
             f' over the {document["orientations"]["description"]} at resolutions '
             f'{document["resolution"]:g} and {document["angle_resolution_degrees"]:g} deg: '
             f'{document["seconds"]:.3g} s, {document["leaf_count"]} boxes, '
             f'{document["evaluations"]} poses evaluated',
             f'volumes: box {volumes["box"]:.6g}; free for every orientation '
             f'{volumes["free"]:.6g} to {volumes["free_upper"]:.6g}; proved out '
             f'{volumes["out"]:.6g}; witnessed not free (partly) {volumes["witnessed"]:.6g}; '
             f'undecided {volumes["undecided"]:.6g}',
             f'{len(pieces)} connected piece(s) of the free part']
    for index, piece in enumerate(pieces[:10]):
        lines.append(f'  piece {index}: volume {piece["volume"]:.6g}, point '
                     f'{_point_text(piece["point"])}')
    if len(pieces) > 10:
        lines.append(f'  ... and {len(pieces) - 10} more (all in the JSON)')
    for entry in document.get('located', []):
        lines.append(f'point {_point_text(entry["point"])}: {entry["where"]}')
    return '\n'.join(lines)


def _workspace_summary(robot, document, figure):
    volumes = document['volumes']
    cells = document['cells']
    feasible = volumes['length_feasible']
    lines = [f'workspace of {robot.wire_count} wires in {robot.frame_id!r} at resolution '
             f'{document["resolution"]:g}: {document["seconds"]:.3g} s, '
             f'{document["leaf_count"]} boxes',
             f'volumes: box {volumes["box"]:.6g}; length-feasible {feasible:.6g} to '
             f'{volumes["length_feasible_upper"]:.6g}; in a body region {volumes["body"]:.6g}'
             f'; free {volumes["free"]:.6g} to {volumes["free_upper"]:.6g}; undecided '
             f'{volumes["undecided"]:.6g}, and {volumes["walls_unresolved"]:.6g} free but '
             'near a wall not resolved',
             f'{len(cells)} interference-free cell(s), of which '
             f'{sum(c["volume_upper"] > c["volume"] for c in cells)} touch unproved boxes; '
             'cells might still connect through '
             f'{document["connecting_volume"]:.6g} of unproved volume']
    if cells and volumes['free'] > 0.0:
        small = sum(c['volume'] < 1e-3 * cells[0]['volume'] for c in cells)
        lines.append(f'the largest cell holds {cells[0]["volume"] / volumes["free"]:.1%} of the '
                     f'free volume; {small} hold less than a thousandth of it each')
    undecided, upper = volumes['undecided'], volumes['length_feasible_upper']
    if volumes['body'] > 0.0:
        lines.append(f'the body regions take {volumes["body"] / upper:.1%} to '
                     f'{(volumes["body"] + undecided) / upper:.1%} of the length-feasible '
                     'volume')
    for index, cell in enumerate(cells[:10]):
        lines.append(f'  cell {index}: volume {cell["volume"]:.6g} to '
                     f'{cell["volume_upper"]:.6g}, point {_point_text(cell["point"])}')
    if len(cells) > 10:
        lines.append(f'  ... and {len(cells) - 10} more (all in the JSON)')
    if document['crossing_everywhere']:
        lines.append('pairs crossing at every position: '
                     + ', '.join(document['crossing_everywhere']))
    for entry in document.get('located', []):
        lines.append(f'point {_point_text(entry["point"])}: {entry["where"]}')
    if figure is not None:
        lines.append(f'figure written to {figure}')
    return '\n'.join(lines)


def _point_text(point):
    return '(' + ', '.join(f'{v:.4g}' for v in point) + ')'


def _path_summary(robot, report, document, figure):
    verdict = ('valid (certified)' if document['valid'] else
               'NOT VALID' if document['certified'] else 'NOT VALID (not certified)')
    at = document['min_margin_at']
    lines = [f'path of {document["segments_checked"]} segment(s) in {robot.frame_id!r}: '
             f'{verdict}; {document["pieces"]} pieces checked at resolution '
             f'{document["resolution"]:g}; smallest margin {document["min_margin"]:.6g} at '
             f'segment {at["segment"]}, fraction {at["fraction"]:.4f}']
    lines += [f'  {describe(robot, violation)}' for violation in report.violations]
    if document['violations_left_out']:
        lines.append(f'  ... and {document["violations_left_out"]} more')
    if figure is not None:
        lines.append(f'figure written to {figure}')
    return '\n'.join(lines)


def _check_table(document):
    lines = [f'pose {document["position"]} in {document["frame_id"]!r}: '
             f'{"INTERFERENCE" if document["interference"] else "no interference"}, '
             f'{"lengths within limits" if document["within_limits"] else "LENGTH LIMIT"}'
             f', smallest margin {document["min_margin"]:.6g}',
             'wire  length      margin      state           end-effector        obstacles']
    for wire in document['wires']:
        platform = wire.get('platform')
        body = f'{platform["state"]} {platform["margin"]:.4g}' if platform else '-'
        obstacles = ', '.join(f'{o["obstacle"]}: {o["state"]} {o["margin"]:.4g}'
                              for o in wire['obstacles']) or '-'
        lines.append(f'{wire["name"]:<5} {wire["length"]:<11.6g} {wire["length_margin"]:<11.4g} '
                     f'{wire["length_state"]:<15} {body:<19} {obstacles}')
    lines.append('pair  kind          distance    margin      state')
    for pair in document['pairs']:
        lines.append(f'{pair["name"]:<5} {pair["kind"]:<13} {pair["distance"]:<11.4g} '
                     f'{pair["margin"]:<11.4g} {pair["state"]}')
    return '\n'.join(lines)


if __name__ == '__main__':
    console()
