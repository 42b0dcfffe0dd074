"""
What the monitor remembers of its published statuses: their levels, and each one's worst.

``live.publication`` decides when statuses go out; this is the memory it decides on, kept in
the monitor's kernel memory (``live.step.MEMORY``) so that each pose's code says at once
whether its levels changed or escalate. Levels are given as the monitor's codes of a moment
(``levels``): the statuses' Levels, or None when the monitor is stale.
"""

import numpy as np

from wire_interference.analysis.states import ERROR_LEVEL
from wire_interference.live.step import escalates

#: What ``published`` records for statuses that went out stale, and before the first.
STALE_PUBLISHED, NOTHING_PUBLISHED = -1, -2
#: Which statuses ``changes`` publishes: the escalations alone, or the rises with the settled
#: falls, or with every fall.
ESCALATIONS, SETTLED, ALL = range(3)


class PublishedLevels:
    """The published levels (``published``) and the window's worst (``worst``), int8 views."""

    def __init__(self, memory):
        self.published, self.worst = memory['published'], memory['worst']
        self.published[:] = NOTHING_PUBLISHED
        self.worst[:] = NOTHING_PUBLISHED

    def carry(self, other):
        """Take over another monitor's memory of the same statuses (a new geometry)."""
        self.published[:] = other.published
        self.worst[:] = other.worst

    def codes(self, levels):
        """Return what ``record`` records for ``levels`` (None: stale), int8 (statuses,)."""
        if levels is None:
            return np.full(len(self.published), STALE_PUBLISHED, dtype=np.int8)
        return np.array(levels, dtype=np.int8)

    def record(self, levels, only=None):
        """Record that the statuses of ``levels`` went out (``only``: those the mask marks)."""
        mask = slice(None) if only is None else only
        self.published[mask] = self.codes(levels)[mask]

    def escalated(self, levels):
        """
        Return whether ``levels`` escalate from those published without a pose telling it.

        The stream went stale while the statuses were published live, or the levels rose
        as a pose's escalation does (``step.escalates``: a callback error's ERROR summary).
        """
        if levels is None:
            return self.published[-1] != STALE_PUBLISHED
        return bool(escalates(self.codes(levels), self.published))

    def changes(self, levels, falls):
        """
        Return which statuses to publish for a change to ``levels``: a mask over all of them.

        ``falls=ESCALATIONS``: the summary, and the statuses that rose to ERROR above their
        published level (stale: the summary alone). Else those above their published level,
        and of those below it: those whose worst level over the window was below it too
        (SETTLED: a status flickering at a threshold keeps its worse level out), or all (ALL);
        stale, those not published stale. The summary's entry (the last) is set with any
        other, or for its own level.
        """
        published = self.published
        if falls == ESCALATIONS:
            if levels is None:
                mask = np.zeros(len(published), dtype=bool)
            else:
                codes = self.codes(levels)
                mask = (codes > published) & (codes >= ERROR_LEVEL)
            mask[-1] = True
            return mask
        if levels is None:
            mask = published != STALE_PUBLISHED
        else:
            codes = self.codes(levels)
            mask = codes > published
            if falls == SETTLED:
                mask |= (codes < published) & (self.worst < published)
            else:
                mask |= codes < published
        mask[-1] = mask.any()
        return mask

    def new_window(self, levels):
        """Begin a window of worst levels: from now on, each status's worst is its level."""
        self.worst[:] = NOTHING_PUBLISHED if levels is None else levels
