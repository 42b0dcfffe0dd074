"""The command line of ``wire-interference``: its commands, their options and their help."""

import argparse

from wire_interference.analysis.parameter_file import DEFAULT_NODE_NAME
from wire_interference.analysis.path_check import DEFAULT_RESOLUTION
from wire_interference.analysis.section import ARC_SEGMENTS
from wire_interference.analysis.total_workspace import ANGLE_FRACTION, POSITION_FRACTION
from wire_interference.analysis.workspace import RESOLUTION_FRACTION
from wire_interference.cli.commands import (run_check, run_path, run_section, run_sweep_command,
                                            run_total_workspace, run_workspace)


def parser():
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
    _payload_argument(check)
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
    _payload_argument(path)
    path.set_defaults(command=run_path)
    workspace = commands.add_parser(
        'workspace', help='certified 3-D workspace and interference-free cells',
        description='The constant-orientation workspace in 3-D, certified: which boxes of '
                    'positions are outside the length limits, in a body region, where the '
                    'wires cannot hold the platform (tensions on), free, or undecided at '
                    '--resolution, and the interference-free cells into which the wire-wire '
                    'interference regions cut the free part.')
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
    _connect_arguments(workspace)
    _no_bodies_argument(workspace)
    _payload_argument(workspace)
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
    _connect_arguments(total)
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


def _connect_arguments(parser):
    parser.add_argument('--connect', type=float, nargs=6,
                        metavar=('X0', 'Y0', 'Z0', 'X1', 'Y1', 'Z1'),
                        help='can C get from the first point to the second? connected (a '
                             'certified witness path; exit code 0), separated (1) or '
                             'undecided (3)')
    parser.add_argument('--witness', metavar='PATH.csv',
                        help='with --connect: write the witness path here, as a path file')


def _payload_argument(parser):
    parser.add_argument('--payload', type=float, metavar='KG',
                        help='add this mass (kg) to platform_mass, at its centre of mass '
                             '(the tension analysis on)')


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
