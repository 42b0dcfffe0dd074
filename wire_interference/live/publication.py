"""
When the monitor's statuses go out on /diagnostics, and which of them: the rule.

A margin hovering at the warning distance changes levels at every pose; publishing them all
each time would starve the monitor and flood /diagnostics. So:

- **An escalation is published at once**, within the pose (or the watchdog tick) that brings
  it: a status rising to ERROR above its published level, the summary rising from a
  published OK, or the stream going stale (the flag ESCALATION of a pose's code,
  ``Monitor.escalated``). It carries the summary and the statuses that rose to ERROR: a few
  statuses however many wires, though a stream's start or end changes every status. The
  other rises, the falls and the other statuses going stale wait for their window.
- **Any other change waits for the end of its window**: windows of ``status_min_interval``
  follow each other; at the end of one, the statuses above their published level go out,
  and those below it only if they stayed below it the whole window (their worst level of the
  window): a status flickering at a threshold shows its worse level until it settles. At
  most one such publication per window, each with the newest levels; nothing that settles is
  left unpublished (at most two windows, and the time to build them, later).
- **Every ``diagnostic_period`` all of them.**

An escalation is rendered where it is decided (the node's executor: a few statuses, and rare,
since a status only escalates again after its fall was published). The changes of a window
and the full arrays are handed off as a ``StatusSnapshot`` (``hand_off(snapshot)``: the node
builds them in its status process), at most one of each kind away at a time (changes away
for a window or more are not waited for: the next are published at once), and recorded as
published when handed off, so that the next poses are judged against what goes out. One
rule keeps the order: a snapshot that comes back (``arrived``) after statuses taken later
went out (an escalation, say) is dropped, as is one that could not be built (``lost``), and
its statuses go out with the next window's changes. Nothing old overwrites newer levels.

A publication carries the statuses it names and the summary.
"""

import math

from wire_interference.live.published import ALL, ESCALATIONS, SETTLED
from wire_interference.live.step import ESCALATION, LEVELS_CHANGED


class StatusPublication:
    """
    The rule above for one monitor.

    ``publish(statuses)`` sends statuses at once; ``hand_off(snapshot)`` has a snapshot's built
    elsewhere, and whoever builds them calls ``arrived`` (or ``lost``) with it.
    """

    def __init__(self, monitor, min_interval, publish, hand_off):
        #: The monitor whose statuses go out (``replace`` follows a new geometry).
        self.monitor = monitor
        self.min_interval = min_interval
        self._publish, self._hand_off = publish, hand_off
        self._window = -math.inf
        # Statuses taken (sent at once or handed off) are numbered in the order taken.
        self._taken, self._newest = 0, 0  # the last number given, the newest one published
        self._away = {}  # every status (True) or a window's (False): (snapshot, its number)
        self._owed = None  # the statuses of snapshots dropped: a mask, True (all) or None

    def replace(self, monitor, min_interval):
        """
        Follow a new monitor (new parameters): what is away for the old one is dropped.

        The statuses of what was dropped are owed: the new monitor may remember them as
        published (``Monitor.replace``), and the next publication (``now``) sends them. Owed
        statuses of other statuses than the new monitor's (another geometry) are all of its.
        """
        same = monitor.same_statuses(self.monitor)
        self.monitor, self.min_interval = monitor, min_interval
        for snapshot, _ in self._away.values():
            self._owe(snapshot)
        self._away.clear()
        if not same and self._owed is not None:
            self._owed = True

    def after_pose(self, update, now):
        """Publish what the pose's update calls for: an escalation now, a change at its slot."""
        if update.code & ESCALATION:
            self._send(now, self.monitor.changes(now, ESCALATIONS))
        elif update.code & LEVELS_CHANGED and now - self._window >= self.min_interval:
            self.end_window(now)

    def watch(self, now):
        """Publish what time calls for: staleness, a latched error, the end of a window."""
        if self.monitor.escalated(now):
            self._send(now, self.monitor.changes(now, ESCALATIONS))
        elif now - self._window >= self.min_interval:
            self.end_window(now)

    def end_window(self, now):
        """
        End the window at ``now``: hand off its settled changes, begin the next window.

        While the last window's changes are away, the window goes on. Away for a window or
        more (the status process is behind), they are not waited for: dropped, they go with
        these changes, which are published at once. So do the statuses of a snapshot dropped
        since.
        """
        away = self._away.get(False)
        if away is not None:
            if now - away[0].now < self.min_interval:
                return
            self._away.pop(False)
            self._owe(away[0])
        only = self.monitor.changes(now, SETTLED)
        if self._owed is not None:
            only |= self._owed
            self._owed = None
        if away is not None:
            self._send(now, only)
        elif only.any():
            self._take(now, only)
        self.monitor.new_window()
        self._window = now

    def every(self, now):
        """Hand off every status of ``now`` (the period's array), unless the last is away."""
        if True not in self._away:
            self._take(now, None)

    def now(self, now):
        """Publish every change at once, settled or not, and what is owed (after ``~/reset``)."""
        only = self.monitor.changes(now, ALL)
        if self._owed is not None:
            only |= self._owed
            self._owed = None
        self._send(now, only)

    def arrived(self, snapshot):
        """
        Return whether the statuses of a snapshot handed off, now built, are to be published.

        They are unless statuses taken after it went out first (an escalation, say): it is
        then dropped. A snapshot of a monitor replaced since is dropped too.
        """
        if not self._back(snapshot):
            return False
        number = self._away.pop(snapshot.only is None)[1]
        if number > self._newest:
            self._newest = number
            return True
        self._owe(snapshot)
        return False

    def lost(self, snapshot):
        """Forget a snapshot handed off whose statuses could not be built."""
        if self._back(snapshot):
            del self._away[snapshot.only is None]
            self._owe(snapshot)

    def _back(self, snapshot):
        away = self._away.get(snapshot.only is None)
        return away is not None and away[0] is snapshot

    def _owe(self, snapshot):
        """Have the statuses of a snapshot that never went out go with the next changes."""
        only = True if snapshot.only is None else snapshot.only  # True: every status
        self._owed = only if self._owed is None else self._owed | only

    def _take(self, now, only):
        """Hand off the statuses of ``now`` that ``only`` marks (None: all of them)."""
        snapshot = self.monitor.snapshot(now, only)
        self.monitor.published(now, only)
        self._taken += 1
        self._away[only is None] = (snapshot, self._taken)
        self._hand_off(snapshot)

    def _send(self, now, only):
        """Publish the statuses of ``now`` that ``only`` marks, at once."""
        if only.any():
            self._publish(self.monitor.statuses(now, only))
            self.monitor.published(now, only)
            self._taken += 1
            self._newest = self._taken
