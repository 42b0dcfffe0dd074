"""
The states of pairs and wires, shared by ``wire-interference check`` and the monitor node.

Codes grow with severity so that the worst of several is their maximum.
"""

import numpy as np

CLEAR, WARNING, INTERFERING, CROSSED = 0, 1, 2, 3
#: Names of the states, indexed by code.
STATE_NAMES = ('clear', 'warning', 'interfering', 'crossed')

OK, NEAR_LIMIT, OUTSIDE = 0, 1, 2
#: Names of the wire length states, indexed by code.
LENGTH_STATE_NAMES = ('ok', 'near_limit', 'outside_limits')


def interference_states(interfering, margins, warning_distance):
    """Return codes: INTERFERING, else WARNING when a margin is below ``warning_distance``."""
    margins = np.asarray(margins)
    return np.where(interfering, INTERFERING,
                    np.where(margins < warning_distance, WARNING, CLEAR))


def length_states(length_margins, warning_distance):
    """Return OUTSIDE for a length beyond its limits, NEAR_LIMIT within the warning distance."""
    length_margins = np.asarray(length_margins)
    return np.where(length_margins < 0.0, OUTSIDE,
                    np.where(length_margins < warning_distance, NEAR_LIMIT, OK))
