"""
The monitor's full DiagnosticArray, built and serialised in a process of its own.

Every ``diagnostic_period`` the node takes a ``live.snapshot.StatusSnapshot`` (arrays: some
tens of microseconds of its executor's thread) and hands it to its status worker; this
child (``offload.Offload``, a few ``nice`` steps below the node, not at idle priority, so
that the statuses go out when other processes take every core) builds every status
(``live.statuses``), the message and its serialisation, which the node publishes as it
comes back. For 32 wires that is some 2500 key-values: milliseconds that no pose waits for.
The changes of a window (``live.publication``) are built here too, from a snapshot that
names them.
"""

from wire_interference.analysis.evaluation import PoseEvaluator
from wire_interference.live.monitor import Monitor
from wire_interference.live.statuses import monitor_statuses
from wire_interference.ros import messages as ros_messages


class StatusPrinter:
    """Serialised DiagnosticArrays of the monitor's statuses, for one robot at a time."""

    def __init__(self):
        self._evaluator = None

    def configure(self, robot):
        """Build the statuses of ``robot`` from now on (sent once per geometry)."""
        self._evaluator = PoseEvaluator(robot)

    def warm_up(self):
        """Compile, or load from the cache, the kernels of the statuses (nothing is built)."""
        Monitor(self._evaluator.robot).warm_up()

    def statuses(self, snapshot, stamp, hardware_id):
        """Return the serialised DiagnosticArray of every status of a snapshot (stamp in ns)."""
        return ros_messages.diagnostic_bytes(monitor_statuses(snapshot, self._evaluator),
                                             stamp, hardware_id)
