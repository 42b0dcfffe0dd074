"""
Exact wire interference for wire robots (cable-driven parallel robots).

The geometry follows J-P. Merlet, "Analysis of the influence of wires interference on the
workspace of wire robots" (ARK 2004). The rooms, from the bottom up: ``geometry``, ``wires``
(§2–3) and ``bodies`` (§4), ``analysis``, ``live``; the shells ``ros`` (the only room that
imports rclpy) and ``cli`` sit on top. The names below are the Python API::

    from wire_interference import load_robot, analyse_section, Monitor
    robot = load_robot('config/merlet2004_6wire.yaml')
    section = analyse_section(robot, rotation, z=0.0)
    update = Monitor(robot).pose('world', 1.0, 1.0, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0])
"""

from wire_interference.analysis.evaluation import PoseEvaluator, PoseReport
from wire_interference.analysis.parameter_file import load_robot
from wire_interference.analysis.path_check import check_path, PathReport, PathViolation
from wire_interference.analysis.robot import WireRobot
from wire_interference.analysis.section import analyse_section, SectionAnalysis
from wire_interference.errors import InputError
from wire_interference.geometry.rotation import euler_zxz_to_matrix, quaternion_to_matrix
from wire_interference.live.monitor import Monitor, PoseUpdate
from wire_interference.live.settings import MonitorSettings

__all__ = ['analyse_section', 'check_path', 'euler_zxz_to_matrix', 'InputError', 'load_robot',
           'Monitor', 'MonitorSettings', 'PathReport', 'PathViolation', 'PoseEvaluator',
           'PoseReport', 'PoseUpdate', 'quaternion_to_matrix', 'SectionAnalysis', 'WireRobot']
