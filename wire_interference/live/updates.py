"""
A parameter update of the live monitor, checked whole before anything changes.

The node hands over every parameter's value and the update's changes; ``checked_update``
returns the robot and the settings they describe, or raises InputError naming the first
parameter at fault, so that the node refuses the update with that reason and keeps its
geometry and settings. Applying a checked update is ``Monitor.replace``.
"""

from dataclasses import dataclass

from wire_interference.analysis.parameters import (GEOMETRY_PARAMETER_NAMES,
                                                   is_obstacle_parameter, robot_from_parameters)
from wire_interference.analysis.robot import WireRobot
from wire_interference.errors import InputError
from wire_interference.live.settings import monitor_settings_from_parameters, MonitorSettings

#: The settings whose change restarts the node's timers.
PERIODS = ('diagnostic_period', 'marker_period', 'approach_period', 'tension_period')


@dataclass(frozen=True)
class ParameterUpdate:
    """A checked update: the robot and settings after it, and what it changes."""

    robot: WireRobot
    settings: MonitorSettings
    geometry: bool
    periods_changed: bool


def checked_update(values, changes, robot, settings):
    """
    Return the ParameterUpdate of ``changes`` to the parameters ``values``, or raise InputError.

    ``values`` maps every declared parameter to its value; ``changes`` is a list of (name,
    value, declared): the new value (None: the parameter is to be deleted), and whether the
    node declares that name. ``robot`` and ``settings`` are those in force: an update that
    changes no geometry parameter keeps the robot. Refused: an undeclared name other than an
    obstacle's (``obstacles.<name>.box``, ...), a deletion, any geometry parameter while
    ``lock_geometry`` is true, and values the robot or the settings refuse.
    """
    candidate = dict(values)
    geometry = False
    for name, value, declared in changes:
        obstacle = is_obstacle_parameter(name)
        if not declared and not obstacle:
            raise InputError(name, 'not a parameter of this node')
        if value is None:
            raise InputError(name, 'parameters of this node cannot be deleted')
        if name in GEOMETRY_PARAMETER_NAMES or name.startswith('obstacles.'):
            if settings.lock_geometry:
                raise InputError(name, 'lock_geometry is true, the geometry is read-only')
            geometry = True
        candidate[name] = value
    new_settings = monitor_settings_from_parameters(candidate)
    new_robot = robot_from_parameters(candidate) if geometry else robot
    return ParameterUpdate(new_robot, new_settings, geometry, any(
        getattr(new_settings, name) != getattr(settings, name) for name in PERIODS))
