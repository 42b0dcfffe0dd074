"""
One case of a sweep, as a worker runs it: the robot of its design, its analysis, its record.

``run_case`` is the task a Dask worker runs (``sweeps.engine``); it needs nothing of Dask and
never raises: a case that fails (an invalid design, an analysis that gives up) is recorded
with its error, and the sweep goes on.
"""

import dataclasses
from dataclasses import dataclass
import math
import os
import socket
import time

import numpy as np

from wire_interference.analysis.orientation_sets import euler_box, tilt_cone
from wire_interference.analysis.parameters import robot_from_parameters
from wire_interference.analysis.section import analyse_section
from wire_interference.analysis.total_workspace import analyse_total_workspace
from wire_interference.analysis.workspace import analyse_workspace
from wire_interference.geometry.rotation import euler_zxz_to_matrix
from wire_interference.sweeps.spec import MEASURES


@dataclass(frozen=True)
class Job:
    """What a worker gets for one case: the sweep's inputs and the case (``sweeps.spec``)."""

    analysis: str
    settings: dict
    base: dict
    index: int
    key: str
    values: dict


def case_parameters(base, settings, values):
    """
    Return the robot's parameters with a case's design changes applied.

    ``base`` maps parameter names to values (a parameter file's); ``values`` holds the case's
    ``anchor_scale``, ``anchor_offset`` (along ``settings['anchor_move']``),
    ``min_wire_length``, ``max_wire_length``, ``platform_scale`` and ``payload_mass``, those
    it varies.
    """
    parameters = dict(base)
    anchors = np.asarray(base['anchors'], dtype=float).reshape(-1, 3)
    if 'anchor_scale' in values:
        centre = anchors.mean(axis=0)
        anchors = centre + values['anchor_scale'] * (anchors - centre)
    if 'anchor_offset' in values:
        wire, direction = settings['anchor_move']
        anchors = anchors.copy()
        anchors[wire] += values['anchor_offset'] * np.asarray(direction)
    parameters['anchors'] = anchors.ravel().tolist()
    for name in ('min_wire_length', 'max_wire_length'):
        if name in values:
            parameters[name] = values[name]
    if 'platform_scale' in values:
        for name in ('attachments', 'platform_vertices'):
            if base.get(name):
                parameters[name] = [values['platform_scale'] * float(v) for v in base[name]]
    if 'payload_mass' in values:
        parameters['platform_mass'] = float(base['platform_mass']) + values['payload_mass']
    return parameters


def run_case(job):
    """
    Return the record of one case: its values, its measures (or its error), time, worker.

    A dict: ``case`` (the index), ``key``, the case's values, each measure of the analysis
    (``sweeps.spec.MEASURES``; None after an error), ``seconds``, ``worker`` (host:pid) and
    ``error`` ('' when it succeeded).
    """
    started = time.perf_counter()
    record = blank_record(job.analysis, job.index, job.key, job.values)
    try:
        record.update(_measures(job), error='')
    except Exception as error:  # noqa: B902 (recorded: the sweep goes on without it)
        record['error'] = f'{type(error).__name__}: {error}'
    record['seconds'] = time.perf_counter() - started
    record['worker'] = f'{socket.gethostname()}:{os.getpid()}'
    return record


def blank_record(analysis, index, key, values):
    """Return a case's record before its measures: every measure None, no error yet."""
    return {'case': index, 'key': key, **values, **dict.fromkeys(MEASURES[analysis])}


def _measures(job):
    """Return {measure: value} of a job's analysis."""
    robot = robot_from_parameters(case_parameters(job.base, job.settings, job.values))
    if not job.settings['bodies']:
        robot = dataclasses.replace(robot, platform=None, obstacles=())
    values, resolution = job.values, job.settings['resolution']
    euler = (values['psi'], values['theta'], values['phi'])
    rotation = euler_zxz_to_matrix(*euler)
    if job.analysis == 'section':
        section = analyse_section(robot, rotation, values['z'])
        areas = [cell.polygon.area for cell in section.cells]
        return {'area': section.workspace.area,
                'free_area': math.fsum(areas + [f.polygon.area for f in section.fragments]),
                'cells': len(areas), 'largest_cell': max(areas, default=0.0),
                'fragments': math.fsum(f.polygon.area for f in section.fragments)}
    spreads = [values.get(name, 0.0) for name in ('spread_psi', 'spread_theta', 'spread_phi',
                                                  'tilt', 'yaw_spread')]
    if job.analysis == 'workspace' and not any(spreads):
        analysis = analyse_workspace(robot, rotation, job.settings['box'], resolution)
    elif 'tilt' in values:
        analysis = analyse_total_workspace(robot, tilt_cone(rotation, values['tilt'],
                                                            values['yaw_spread']),
                                           job.settings['box'], resolution,
                                           job.settings['angle_resolution'])
    else:
        analysis = analyse_total_workspace(robot, euler_box(euler, spreads[:3]),
                                           job.settings['box'], resolution,
                                           job.settings['angle_resolution'])
    volumes = [cell.volume for cell in analysis.cells]
    return {**{name: analysis.volumes.get(name) for name in MEASURES[job.analysis][:-3]},
            'cells': len(volumes), 'largest_cell': max(volumes, default=0.0),
            'fragments': analysis.volumes['fragments']}
