"""
The node's heavy work in a thread of its own, so that no pose waits for it.

Markers (the poses', the sections') and path checks take milliseconds to seconds; in the
executor's thread they would hold up the poses that arrive meanwhile. ``Worker`` runs them
one after the other in its thread. A job has a key: a job submitted while another of its key
still waits replaces it (the markers of a pose that a newer one replaced are not worth
drawing), and keys are served in the order they were first submitted. The compiled kernels
release the interpreter lock while they run, and the node shortens the interpreter's switch
interval, so that the executor gets the lock back within a fraction of a millisecond.

An exception of a job is kept for ``errors()``, which the node calls from its own thread to
count and log them; a job that fails because the node is shutting down is no error.
"""

import collections
import threading


class Worker:
    """Runs submitted jobs in one daemon thread (see the module documentation)."""

    def __init__(self, name, shutting_down):
        self._shutting_down = shutting_down
        self._jobs = collections.OrderedDict()
        self._errors = []
        self._condition = threading.Condition()
        self._stopped = False
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)
        self._thread.start()

    def submit(self, key, job):
        """Run ``job()`` in the worker's thread, in place of a waiting job of the same key."""
        with self._condition:
            self._jobs[key] = job
            self._condition.notify()

    def errors(self):
        """Return, and forget, the (key, exception) of the jobs that failed since last asked."""
        with self._condition:
            errors, self._errors = self._errors, []
        return errors

    def waiting(self):
        """Return how many jobs wait (not counting the one that runs)."""
        with self._condition:
            return len(self._jobs)

    def stop(self, timeout=1.0):
        """Stop taking jobs; wait up to ``timeout`` seconds for the one that runs."""
        with self._condition:
            self._stopped = True
            self._jobs.clear()
            self._condition.notify()
        self._thread.join(timeout)

    def _run(self):
        while True:
            with self._condition:
                while not self._jobs and not self._stopped:
                    self._condition.wait()
                if self._stopped:
                    return
                key, job = self._jobs.popitem(last=False)
            try:
                job()
            except Exception as error:  # noqa: B902 (reported to the node, which counts it)
                if not self._shutting_down():
                    with self._condition:
                        self._errors.append((key, error))
