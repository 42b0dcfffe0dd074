"""
A straight motion that carries two wires through each other between two samples.

The demo of ``make demo`` and the tests need a motion across an interference line, inside
the workspace, with nothing else interfering near it: the wires of one pair pass through
each other while no sample of the motion shows them close.
"""

import dataclasses

import numpy as np

from wire_interference.analysis.evaluation import PoseEvaluator
from wire_interference.analysis.section import analyse_section, interference_geometry
from wire_interference.errors import InputError


def crossing_path(robot, rotation, z, reach=0.3):
    """
    Return (line name, start, end): a straight motion at height z across an interference line.

    Of the points of the interference lines inside the workspace section, the one with the
    longest stretch along the line's normal, up to ``reach`` on each side, over which no other
    pair, body or length limit interferes.
    """
    wires_only = dataclasses.replace(robot, platform=None, obstacles=())
    analysis = analyse_section(wires_only, rotation, z)
    evaluator = PoseEvaluator(robot)
    best = None
    for section in analysis.pair_sections:
        pair = robot.pairs.index((section.i, section.j))
        for line in interference_geometry([section], analysis.extent)[0]:
            (x0, y0), (x1, y1) = line.coords[0], line.coords[-1]
            normal = np.array([y0 - y1, x1 - x0]) / line.length
            for fraction in np.linspace(0.05, 0.95, 19):
                middle = np.array(line.interpolate(fraction, normalized=True).coords[0])
                free = _free_stretch(evaluator, rotation, z, middle, normal, pair, reach)
                if free and (best is None or free > best[0]):
                    best = (free, robot.pair_name(section.i, section.j), middle, normal)
    if best is None:
        raise InputError('--euler', 'no interference line at this orientation and height '
                                    'has free space around it')
    free, name, middle, normal = best
    return name, np.array([*(middle - free * normal), z]), np.array([*(middle + free * normal),
                                                                     z])


def _free_stretch(evaluator, rotation, z, middle, normal, pair, reach):
    for stretch in np.linspace(reach, 0.05, 6):
        if all(_free(evaluator.evaluate([*(middle + s * normal), z], rotation), pair)
               for s in np.linspace(-stretch, stretch, 9)):
            return stretch
    return 0.0


def _free(report, pair):
    others = np.ones(len(report.pair_interfering), dtype=bool)
    others[pair] = False
    return not (report.body_interfering.any() or report.pair_interfering[others].any()
                or (report.length_margins < 0.0).any())
