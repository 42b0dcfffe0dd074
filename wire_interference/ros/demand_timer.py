"""
Timers of work that comes with events: they wake the executor only while there is some.

Each wake of rclpy's executor builds its wait set anew, in Python and in the middleware, for
every entity of the node: a fraction of a millisecond here. The look-ahead, the deferred
tensions and the markers have work only after a pose (or a parameter update); ticking at their
periods regardless, they took 13 to 18 % of a core of an idle monitor.

A ``DemandTimer`` ticks at its period while its callback finds work. The first tick that finds
none cancels it, and ``wake`` (called by the event that makes work) starts it again, its first
tick a period later. So its callback runs no more often than a plain timer's of that period,
and never in the waking event's callback.
"""


class DemandTimer:
    """A timer that stops when its callback finds no work and starts again on ``wake``."""

    def __init__(self, node, period, callback):
        """Tick every ``period`` s; ``callback()`` returns whether there was work (or is more)."""
        self._node, self._callback = node, callback
        self._timer = node.create_timer(period, self._tick)
        self.ticking = True

    def wake(self):
        """Tick again a period from now, unless ticking already (from the executor's thread)."""
        if not self.ticking:
            self.ticking = True
            self._timer.reset()

    def destroy(self):
        """Destroy the timer."""
        self._node.destroy_timer(self._timer)

    def _tick(self):
        if not self._callback():
            self._timer.cancel()
            self.ticking = False
