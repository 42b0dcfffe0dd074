"""
When the monitor's statuses go out on /diagnostics, and which of them: the rule.

A margin hovering at the warning distance changes levels at every pose; publishing them all
each time would starve the monitor and flood /diagnostics. So:

- **An escalation is published at once**, within the pose (or the watchdog tick) that brings
  it: a status rising to ERROR or STALE above its published level, or the summary rising
  from a published OK (the flag ESCALATION of a pose's code, ``Monitor.escalated``). It
  carries the statuses above their published levels; falls wait for their window.
- **Any other change waits for the end of its window**: windows of ``status_min_interval``
  follow each other; at the end of one, the statuses above their published level are
  published, and those below it only if they stayed below it the whole window (their worst
  level of the window): a status flickering at a threshold shows its worse level until it
  settles. At most one such publication per window, each with the newest levels; nothing
  that settles is left unpublished (at most two windows later).
- **Every ``diagnostic_period`` all of them** (``StatusSnapshot``: the node builds them off
  its executor's thread).

A publication on a change carries the statuses it names and the summary: this hands them to
``publish(statuses)`` and records them with the monitor (``Monitor.published``).
"""

import math

from wire_interference.live.monitor import ALL, ESCALATION, LEVELS_CHANGED, NONE, SETTLED


class StatusPublication:
    """The rule above for one monitor; ``publish(statuses)`` sends what it decides."""

    def __init__(self, monitor, min_interval, publish):
        #: The monitor whose statuses go out (the node replaces it with the geometry).
        self.monitor = monitor
        self.min_interval = min_interval
        self._publish = publish
        self._window = -math.inf

    def after_pose(self, update, now):
        """Publish what the pose's update calls for: an escalation now, a change at its slot."""
        if update.code & ESCALATION:
            self._send(now, NONE)
        elif update.code & LEVELS_CHANGED and now - self._window >= self.min_interval:
            self.end_window(now)

    def watch(self, now):
        """Publish what time calls for: staleness, a latched error, the end of a window."""
        if self.monitor.escalated(now):
            self._send(now, NONE)
        elif now - self._window >= self.min_interval:
            self.end_window(now)

    def end_window(self, now):
        """End the window at ``now``: publish the settled changes, begin the next window."""
        self._send(now, SETTLED)
        self.monitor.new_window()
        self._window = now

    def now(self, now):
        """Publish every change at once, settled or not (after ``~/reset``, say)."""
        self._send(now, ALL)

    def _send(self, now, falls):
        only = self.monitor.changes(now, falls)
        if only.any():
            self._publish(self.monitor.statuses(now, only))
            self.monitor.published(now, only)
