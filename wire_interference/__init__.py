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

Each name is imported from its module when first used: importing the package itself costs
nothing, so that the node's process can set its signal handlers before numba and the
kernels load (a second or more).
"""

import importlib

#: The Python API: each name and the module that defines it.
_API = {
    'analyse_section': 'wire_interference.analysis.section',
    'analyse_workspace': 'wire_interference.analysis.workspace',
    'check_path': 'wire_interference.analysis.path_check',
    'euler_zxz_to_matrix': 'wire_interference.geometry.rotation',
    'InputError': 'wire_interference.errors',
    'load_robot': 'wire_interference.analysis.parameter_file',
    'Monitor': 'wire_interference.live.monitor',
    'MonitorSettings': 'wire_interference.live.settings',
    'PathReport': 'wire_interference.analysis.path_check',
    'PathViolation': 'wire_interference.analysis.path_check',
    'PoseEvaluator': 'wire_interference.analysis.evaluation',
    'PoseReport': 'wire_interference.analysis.evaluation',
    'PoseUpdate': 'wire_interference.live.monitor',
    'quaternion_to_matrix': 'wire_interference.geometry.rotation',
    'SectionAnalysis': 'wire_interference.analysis.section',
    'time_to_interference': 'wire_interference.analysis.approach',
    'WorkspaceAnalysis': 'wire_interference.analysis.workspace',
    'WireRobot': 'wire_interference.analysis.robot',
    'wire_pairs': 'wire_interference.wires.pair',
}

__all__ = sorted(_API, key=str.lower)


def __getattr__(name):
    """Return an API name, importing its module on first use."""
    if name not in _API:
        raise AttributeError(f'module {__name__!r} has no attribute {name!r}')
    value = getattr(importlib.import_module(_API[name]), name)
    globals()[name] = value
    return value


def __dir__():
    """Return the module's names, the API's among them."""
    return sorted(set(globals()) | set(__all__))
