"""
The monitor's settings that are not geometry: their parameter specs, and the settings.

``MONITOR_PARAMETERS`` is the contract (names, kinds, defaults, limits) that the node declares
and validates; ``MonitorSettings`` takes its defaults from it.
"""

from dataclasses import dataclass
import math

from wire_interference.analysis.parameters import checked_value, ParameterSpec
from wire_interference.analysis.path_check import DEFAULT_RESOLUTION
from wire_interference.errors import InputError

#: Largest accepted number of section heights.
MAX_SECTION_HEIGHTS = 16
#: The ~/safe heartbeat's QoS deadline and liveliness lease, in periods ``safe_period``: a
#: consumer that subscribes with this deadline hears within it when the monitor died, hangs
#: or is starved. Two, so that one late period is tolerated and a dead monitor is seen within
#: three periods of its last heartbeat.
SAFE_DEADLINE = 2.0

MONITOR_PARAMETERS = (
    ParameterSpec('warning_distance', 'double',
                  'A pair or wire with a margin below this is in warning (WARN).', 0.05,
                  minimum=0.0),
    ParameterSpec('warning_capacity', 'double',
                  'With the tension analysis on, a capacity margin below this (N) is in '
                  'warning (WARN).', 0.0, minimum=0.0),
    ParameterSpec('pose_timeout', 'double',
                  'Without an accepted pose for this long (s) every status is STALE.', 0.5,
                  minimum=1e-3),
    ParameterSpec('max_stamp_skew', 'double',
                  'Poses stamped further than this (s) from the node clock are rejected; '
                  '0 disables the check.', 1.0, minimum=0.0),
    ParameterSpec('diagnostic_period', 'double',
                  'Period (s) of /diagnostics with every status; level changes come between.',
                  1.0, minimum=1e-2),
    ParameterSpec('status_min_interval', 'double',
                  'Window (s) over which level changes other than escalations are gathered '
                  'into one publication; an escalation is published at once.', 0.1,
                  minimum=1e-3),
    ParameterSpec('marker_period', 'double', 'Period of the pose markers (s).', 0.1,
                  minimum=1e-3),
    ParameterSpec('section_period', 'double',
                  'Shortest interval (s) between two recomputations of the section markers '
                  "(in the node's drawing process: they never hold up a pose).", 1.0,
                  minimum=1e-3),
    ParameterSpec('section_heights', 'double_array',
                  'Heights at which the interference lines and the workspace outline are '
                  'drawn, besides the current Z.', [], max_items=MAX_SECTION_HEIGHTS),
    ParameterSpec('path_resolution', 'double',
                  'Motion (frame units) below which the path check subdivides a piece no '
                  'further: a piece it cannot prove clear at this size is unresolved.',
                  DEFAULT_RESOLUTION, minimum=1e-9),
    ParameterSpec('approach_horizon', 'double',
                  'Seconds of motion at the current twist that the look-ahead proves clear or '
                  'not (~/time_to_interference); 0 turns the look-ahead off.', 0.5,
                  minimum=0.0),
    ParameterSpec('approach_period', 'double',
                  'Shortest interval (s) between two look-aheads, each for the newest pose '
                  '(in a thread of their own: they never hold up a pose).', 0.02,
                  minimum=1e-3),
    ParameterSpec('tension_period', 'double',
                  'Shortest interval (s) between two tension analyses of the newest pose, for '
                  'a robot with too many wires to have them with every pose (in a thread of '
                  'their own: they never hold up a pose).', 0.01, minimum=1e-3),
    ParameterSpec('min_time_to_interference', 'double',
                  '~/safe is false while the time to interference is below this (s); 0: '
                  '~/safe does not look ahead.', 0.0, minimum=0.0),
    ParameterSpec('safe_period', 'double',
                  'Period (s) of the ~/safe heartbeat; its QoS deadline is SAFE_DEADLINE '
                  'periods.', 0.05, minimum=1e-3, read_only=True),
    ParameterSpec('hardware_id', 'string', 'hardware_id of the diagnostic statuses.',
                  'wire_robot'),
    ParameterSpec('lock_geometry', 'bool',
                  'When true the geometry parameters are read-only at runtime.', False,
                  read_only=True),
    ParameterSpec('reliable_pose', 'bool',
                  'Subscribe to pose with RELIABLE instead of BEST_EFFORT QoS (then only '
                  'reliable publishers are received).', False, read_only=True),
)


def _default(name):
    """Return the default of a monitor parameter as a setting (a list becomes a tuple)."""
    value = next(spec.default for spec in MONITOR_PARAMETERS if spec.name == name)
    return tuple(value) if isinstance(value, list) else value


@dataclass(frozen=True)
class MonitorSettings:
    """The value of every monitor parameter, by the same names (defaults: the specs')."""

    warning_distance: float = _default('warning_distance')
    warning_capacity: float = _default('warning_capacity')
    pose_timeout: float = _default('pose_timeout')
    max_stamp_skew: float = _default('max_stamp_skew')
    diagnostic_period: float = _default('diagnostic_period')
    status_min_interval: float = _default('status_min_interval')
    marker_period: float = _default('marker_period')
    section_period: float = _default('section_period')
    section_heights: tuple = _default('section_heights')
    path_resolution: float = _default('path_resolution')
    approach_horizon: float = _default('approach_horizon')
    approach_period: float = _default('approach_period')
    tension_period: float = _default('tension_period')
    min_time_to_interference: float = _default('min_time_to_interference')
    safe_period: float = _default('safe_period')
    hardware_id: str = _default('hardware_id')
    lock_geometry: bool = _default('lock_geometry')
    reliable_pose: bool = _default('reliable_pose')


def monitor_settings_from_parameters(values) -> MonitorSettings:
    """Return the MonitorSettings of a mapping of parameter values (InputError if invalid)."""
    checked = {spec.name: checked_value(spec, values) for spec in MONITOR_PARAMETERS}
    heights = tuple(checked['section_heights'])
    if not all(math.isfinite(z) for z in heights):
        raise InputError('section_heights', f'{list(heights)} has a non-finite height')
    if checked['min_time_to_interference'] > 0.0 and checked['approach_horizon'] == 0.0:
        raise InputError('min_time_to_interference',
                         f"{checked['min_time_to_interference']:g} s needs the look-ahead, "
                         'which approach_horizon 0 turns off')
    return MonitorSettings(**dict(checked, section_heights=heights))
