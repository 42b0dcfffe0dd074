"""
Rate limits for the monitor's log lines, per cause, so that no input can flood the log.

A remote client decides how often an update is refused, a pose publisher how often a pose is
refused; one line per event would let either fill the console and ``~/.ros/log``. A cause
(the kind of event and what it names, such as the parameter of a refused update) is logged
at its first occurrence, then at most once per ``period``, with the number of events of that
cause left out since its last line. The counts of every event stay in the diagnostics.
"""

#: Seconds between two lines of one cause.
LOG_PERIOD = 10.0
#: Causes followed one by one; further ones share a single cause (a client inventing new
#: parameter names must not grow the table without bound).
MAX_CAUSES = 64
#: Longest logged message (characters); a longer one is cut, its length said.
MAX_MESSAGE_LENGTH = 400
#: The cause that the causes beyond MAX_CAUSES share.
OTHER_CAUSE = ('other',)


class LogThrottle:
    """Decides which events to log (see the module documentation); ``now`` in seconds."""

    def __init__(self, period=LOG_PERIOD, max_causes=MAX_CAUSES):
        self.period = period
        self.max_causes = max_causes
        self._causes = {}  # cause -> [time of its last line, events left out since]

    def line(self, cause, message, now):
        """Return the line to log for this event of ``cause``, or None to leave it out."""
        if cause not in self._causes and len(self._causes) >= self.max_causes:
            cause = OTHER_CAUSE
        entry = self._causes.get(cause)
        if entry is not None and now - entry[0] < self.period:
            entry[1] += 1
            return None
        left_out = entry[1] if entry is not None else 0
        self._causes[cause] = [now, 0]
        text = shortened(message)
        if left_out:
            text += f' ({left_out} more like it in the last {now - entry[0]:.0f} s)'
        return text


def shortened(text, limit=MAX_MESSAGE_LENGTH):
    """Return ``text`` cut to ``limit`` characters, saying how long it was."""
    if len(text) <= limit:
        return text
    return f'{text[:limit]}... ({len(text)} characters)'
