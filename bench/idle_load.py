"""
Work placed as the node places its path checks, without the paths: the path bench's control.

``Offload(IdleLoad, ...)`` (``wire_interference.ros.offload``) runs it in a child process
the way the node runs its path process: a session of its own, the idle scheduling class, its
autogroup lowered while a call waits within its patience. ``spin(seconds)`` keeps a core busy
in pure Python as long as a path check does. Beside it the poses pay what any work at the
path process's priority costs them on this machine, with no DDS traffic and no hand-off.
"""

import time


class IdleLoad:
    """Keeps a core busy for as long as it is asked."""

    def spin(self, seconds):
        """Run a pure-Python loop for ``seconds``, then return."""
        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            pass
