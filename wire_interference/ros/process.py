"""
The ``interference_monitor`` process: its start-up, its signals, its spin and its end.

``main`` runs the node (``ros.node.InterferenceMonitor``) in a process of its own, as
``ros2 run`` starts it: the console through a relay that never blocks (``ros.console``),
stack dumps on SIGUSR1, the command line checked before rcl reads it (``ros.startup``), and
SIGINT and SIGTERM ending the process at once during start-up and the spin afterwards. The
module imports nothing heavy: ``main`` sets the signal handlers first, then imports rclpy
and the node, so that a Ctrl-C right after launch ends the start-up without a traceback.
"""

import faulthandler
import os
import signal
import sys

from wire_interference.errors import InputError
from wire_interference.ros.console import ConsoleRelay
from wire_interference.ros.offload import OffloadError

#: The signal on which the node writes the Python stack of every thread to its stderr.
STACK_DUMP_SIGNAL = signal.SIGUSR1
#: The interpreter's switch interval in the node (s; Python's default is 5 ms).
SWITCH_INTERVAL = 1e-4


class Terminated(BaseException):
    """SIGTERM arrived: unwinds whatever runs, as KeyboardInterrupt does for SIGINT."""


#: The signals that stop the node, and what they raise once it runs.
STOP_SIGNALS = {signal.SIGINT: KeyboardInterrupt, signal.SIGTERM: Terminated}


class _StopSignals:
    """
    Ends the process at once during start-up, and the spin afterwards, on SIGINT or SIGTERM.

    Installed before ``rclpy.init``, whose own handler then runs first on every signal and
    calls this one: rclpy shuts the context down and wakes the executor, and this handler
    raises the stop in the main thread at its next Python instruction, which ends a long
    callback. Installing a handler after ``rclpy.init`` would replace rclpy's and leave the
    stop to that raise alone, which is lost where Python drops exceptions (a finaliser such
    as rclpy's ``Future.__del__``): the node would spin on. Here the shut-down context ends
    the spin even then (``ExternalShutdownException``).

    Start-up is mostly the kernels' compilation or load, seconds on an empty cache, where an
    exception raised inside one of numba's ctypes callbacks is printed and dropped, and
    start-up would go on into a context that rclpy has already shut down. Nothing has been
    published yet and nothing needs undoing (numba writes each cache file whole, the drawing
    process dies with the node): until ``started``, a stop flushes the console and exits 0.
    """

    def __init__(self, relay):
        self._relay = relay
        self._started = False
        for number in STOP_SIGNALS:
            signal.signal(number, self._stop)

    def _stop(self, signal_number, frame):
        if self._started:
            raise STOP_SIGNALS[signal_number]()
        sys.stderr.flush()
        self._relay.close(timeout=0.2)
        os._exit(0)

    def started(self):
        """Start-up is over: from now on a stop signal raises (``STOP_SIGNALS``)."""
        self._started = True


def _stop_in(error):
    """Return the stop (SIGINT, SIGTERM) that ``error`` wraps, or None."""
    while error is not None:
        if isinstance(error, (KeyboardInterrupt, Terminated)):
            return error
        error = error.__cause__ or error.__context__
    return None


def spin_until_shutdown(node):
    """
    Spin ``node`` until its context is shut down (SIGINT, SIGTERM).

    A signal shuts the context down while a callback may still run; rclpy's own code after
    it (the parameter event of an update, a service response) then raises on the invalid
    context. That only says the node is stopping: it ends the spin quietly. A stop raised
    while rclpy's C code runs Python (a message class imported on a service's first request)
    comes back as a ``SystemError`` caused by it: the stop is raised again, unwrapped.
    """
    import rclpy
    try:
        rclpy.spin(node)
    except Exception as error:  # noqa: B902 (re-raised unless the node is stopping)
        stop = _stop_in(error)
        if stop is not None:
            raise stop from None
        if node.context.ok():
            raise


def main(args=None):
    """
    Run the node until shut down; return 2 when it cannot start.

    It cannot when the robot description is invalid or its status process does not start.
    """
    relay = ConsoleRelay()
    stacks = open(relay.original(2), 'w', closefd=False)
    faulthandler.enable(stacks)
    faulthandler.register(STACK_DUMP_SIGNAL, stacks, all_threads=True)
    stops = _StopSignals(relay)
    # The executor's thread gets the interpreter back from the worker's within 0.1 ms.
    sys.setswitchinterval(SWITCH_INTERVAL)
    # Imported only now, when a stop signal ends the start-up quietly: rclpy, numba and the
    # rest of the package take the better part of a second to import.
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from wire_interference.ros.node import InterferenceMonitor
    from wire_interference.ros.startup import check_params_files, held_stderr, init_problem
    node = None
    try:
        check_params_files(sys.argv if args is None else args)
        try:
            with held_stderr():
                rclpy.init(args=args)
        except RuntimeError as error:  # rcl's errors: RCLError, UnknownROSArgsError
            problem = init_problem(error)
            if problem is None:
                raise
            raise problem from None
        node = InterferenceMonitor()
        stops.started()
        spin_until_shutdown(node)
    except (InputError, OffloadError) as error:
        print(f'interference_monitor: error: {error}', file=sys.stderr)
        return 2
    except (KeyboardInterrupt, Terminated, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
        sys.stderr.flush()
        relay.close()
    return 0


if __name__ == '__main__':
    sys.exit(main())
