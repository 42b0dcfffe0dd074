"""
States of pairs, wires and lengths, and the levels of the monitor's statuses: the one place.

Codes grow with severity so that the worst of several is their maximum; per-pose arrays hold
codes, ``label`` is the text of the CLI's documents and the statuses' key-values. The ROS
shell maps a Level to a DiagnosticStatus byte (``ros.messages``), nothing else does.
"""

import enum

import numpy as np

from wire_interference.geometry.jit import kernel
from wire_interference.tensions import capacity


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


class TensionState(Labelled):
    """Whether the wires can hold the platform at a pose (``tensions.capacity``)."""

    #: Every required wrench is available: a capacity margin >= 0.
    HELD = capacity.HELD
    #: A required wrench is not: a margin below 0 (a wire would push, or pull too hard).
    NOT_HELD = capacity.NOT_HELD
    #: The structure matrix is rank deficient: no margin is a number.
    SINGULAR = capacity.SINGULAR
    #: Judged on an earlier pose's tensions, neither proved held nor proved not held
    #: (``tensions.capacity.carried_into``: the monitor's deferred tensions).
    UNPROVED = capacity.UNPROVED


class Level(enum.IntEnum):
    """Level of a diagnostic status, as diagnostic_msgs/DiagnosticStatus orders them."""

    OK = 0
    WARN = 1
    ERROR = 2
    STALE = 3


#: The codes as plain ints, for the compiled kernels (numba types an IntEnum apart from int).
CLEAR_CODE, WARNING_CODE, INTERFERING_CODE, CROSSED_CODE = (int(state) for state in State)
WITHIN_CODE, NEAR_LIMIT_CODE, OUTSIDE_CODE = (int(state) for state in LengthState)
OK_LEVEL, WARN_LEVEL, ERROR_LEVEL = (int(level) for level in (Level.OK, Level.WARN, Level.ERROR))
HELD_CODE = int(TensionState.HELD)


# The rules, once: compiled for the per-pose kernels; the numpy functions below them apply
# the same rules to arrays (a test holds the two together on random inputs).


@kernel(inline=True)
def contact_state(interfering, margin, warning_distance):
    """Return the State code of a pair or a wire against a body: contact, warning, clear."""
    if interfering:
        return INTERFERING_CODE
    if margin < warning_distance:
        return WARNING_CODE
    return CLEAR_CODE


@kernel(inline=True)
def length_state(margin, warning_distance):
    """Return the LengthState code of a wire's length margin (negative outside the limits)."""
    if margin < 0.0:
        return OUTSIDE_CODE
    if margin < warning_distance:
        return NEAR_LIMIT_CODE
    return WITHIN_CODE


@kernel(inline=True)
def state_level(state):
    """Return the Level of a status of a State code: WARN in warning, ERROR worse."""
    return min(state, ERROR_LEVEL)


@kernel(inline=True)
def length_level(state):
    """Return the Level of a status of a LengthState code: WARN near a limit, ERROR outside."""
    return state


@kernel(inline=True)
def capacity_level(state, margin, warning_capacity):
    """Return the Level of the tensions: ERROR when not held or singular, WARN below warning."""
    if state != HELD_CODE:
        return ERROR_LEVEL
    return WARN_LEVEL if margin < warning_capacity else OK_LEVEL


@kernel(inline=True)
def summary_level(worst, errors):
    """Return the Level of the summary: the worst of the others, ERROR after a callback error."""
    return max(worst, ERROR_LEVEL) if errors else worst


def interference_states(interfering, margins, warning_distance):
    """Return ``contact_state`` of arrays: INTERFERING, else WARNING below the distance."""
    margins = np.asarray(margins)
    return np.where(interfering, State.INTERFERING,
                    np.where(margins < warning_distance, State.WARNING, State.CLEAR))


def length_states(length_margins, warning_distance):
    """Return ``length_state`` of arrays: OUTSIDE beyond a limit, NEAR_LIMIT near one."""
    length_margins = np.asarray(length_margins)
    return np.where(length_margins < 0.0, LengthState.OUTSIDE,
                    np.where(length_margins < warning_distance, LengthState.NEAR_LIMIT,
                             LengthState.WITHIN))
