"""An executor spun in a thread of its own, stopped so that its nodes can then be destroyed."""

import threading


class SpinningThread:
    """
    Spin ``executor`` in a daemon thread, one short wait at a time, until ``stop()``.

    ``Executor.shutdown()`` from another thread does not wait for ``spin()`` to leave its
    wait set (the rclpy 7.1 wheels never wait), and destroying a node that a wait set still
    uses crashed the test process (SIGSEGV in ``Node.destroy_node``). So the thread checks a
    flag between waits and ``stop()`` joins it before the executor is shut down: after it
    returns, nothing of the executor runs any more.
    """

    #: Seconds of one wait: how long ``stop()`` takes at most when nothing arrives.
    WAIT = 0.02

    def __init__(self, executor):
        self.executor = executor
        self._stopping = threading.Event()
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self):
        while not self._stopping.is_set():
            self.executor.spin_once(timeout_sec=self.WAIT)

    def stop(self, timeout=10.0):
        """End the thread, then shut the executor down; fail if the thread does not end."""
        self._stopping.set()
        self._thread.join(timeout)
        assert not self._thread.is_alive(), (
            f'the spinning thread is still in a callback after {timeout:g} s; destroying '
            'its nodes now would crash the process')
        self.executor.shutdown()
