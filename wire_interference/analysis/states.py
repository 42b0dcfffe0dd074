"""
States of pairs, wires and lengths, and the levels of the monitor's statuses: the one place.

Codes grow with severity so that the worst of several is their maximum; per-pose arrays hold
codes, ``label`` is the text of the CLI's documents and the statuses' key-values. The ROS
shell maps a Level to a DiagnosticStatus byte (``ros.messages``), nothing else does.
"""

import enum

import numpy as np


class Labelled(enum.IntEnum):
    """Codes whose ``label``, their name in lower case, is their text in documents."""

    @property
    def label(self):
        """Return the code's name in documents and statuses."""
        return self.name.lower()


class State(Labelled):
    """A pair of wires, or a wire against a body."""

    CLEAR = 0
    WARNING = 1
    INTERFERING = 2
    #: Pairs only: the wires passed through each other between two poses (latched).
    CROSSED = 3


class LengthState(enum.IntEnum):
    """A wire's length against its limits."""

    WITHIN = 0
    NEAR_LIMIT = 1
    OUTSIDE = 2

    @property
    def label(self):
        """Return the state's name in documents and statuses."""
        return ('ok', 'near_limit', 'outside_limits')[self]


class Level(enum.IntEnum):
    """Level of a diagnostic status, as diagnostic_msgs/DiagnosticStatus orders them."""

    OK = 0
    WARN = 1
    ERROR = 2
    STALE = 3


#: The codes as plain ints, for the compiled kernels (numba types an IntEnum apart from int).
CLEAR_CODE, WARNING_CODE, INTERFERING_CODE, CROSSED_CODE = (int(state) for state in State)
OK_LEVEL, WARN_LEVEL, ERROR_LEVEL, STALE_LEVEL = (int(level) for level in Level)

#: Level of each State (indexed by code), and of each LengthState.
STATE_LEVELS = np.array([Level.OK, Level.WARN, Level.ERROR, Level.ERROR])
LENGTH_LEVELS = np.array([Level.OK, Level.WARN, Level.ERROR])


def interference_states(interfering, margins, warning_distance):
    """Return codes: INTERFERING, else WARNING when a margin is below ``warning_distance``."""
    margins = np.asarray(margins)
    return np.where(interfering, State.INTERFERING,
                    np.where(margins < warning_distance, State.WARNING, State.CLEAR))


def length_states(length_margins, warning_distance):
    """Return OUTSIDE for a length beyond its limits, NEAR_LIMIT within the warning distance."""
    length_margins = np.asarray(length_margins)
    return np.where(length_margins < 0.0, LengthState.OUTSIDE,
                    np.where(length_margins < warning_distance, LengthState.NEAR_LIMIT,
                             LengthState.WITHIN))
