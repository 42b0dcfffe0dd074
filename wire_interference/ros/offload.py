"""
The node's heavy work in a process of its own, at a lower priority than the node.

Drawing markers means thousands of small Python objects and their serialisation: done in a
thread of the node, it would hold the interpreter lock, and take a core, while poses wait.
``Offload`` runs an object in a child process instead and calls its methods from the node's
worker thread (``worker.Worker``), which waits for the answer without the lock.

The child is a fresh interpreter (not a fork, which would copy the state of the node's DDS
threads) in a session of its own, so that a terminal's Ctrl-C or a signal to the node's
process group reaches the node alone, which then ends the child; it runs in the idle
scheduling class (SCHED_IDLE: only on a core that nothing else wants, so that the node and
the controller beside it always come first), and dies with the node however the node ends
(``PR_SET_PDEATHSIG``, and its pipe's end).

A session of its own is also an autogroup of its own where Linux has them (the default for
processes outside a cgroup of their own), and the scheduler shares a core between autogroups
by their nice values alone, whatever the classes of their tasks: a child at idle priority in
an autogroup of nice 0 takes as much of a core as the node's whole session. So the parent
puts the idle child's autogroup at ``OFFLOAD_AUTOGROUP_NICE`` (a weight of 15 against the
1024 of nice 0), and raises it to the node's own autogroup's nice value, a peer as before,
while a call has waited longer than ``patience``: on a machine whose other sessions take
every core, the child still gets through its work, a patience late. A child with a
``niceness`` works on a stream that must keep up: its autogroup is left a peer of the node's.

A child that dies is started again at the next call, which raises OffloadError meanwhile;
an exception in the child is raised in the caller as OffloadError with the child's message.
"""

import errno
import multiprocessing.connection
import os
import subprocess
import sys
import threading
import time

#: How much lower than the node's the child's priority is (``nice`` steps), where the idle
#: scheduling class (run only on a core nobody else wants) is not available.
OFFLOAD_NICENESS = 19
#: The nice value of an idle child's autogroup while no call has waited longer than its patience.
OFFLOAD_AUTOGROUP_NICE = 19
#: How long (s) a call to an idle child waits before the child's autogroup is raised.
OFFLOAD_PATIENCE = 1.0
#: How often (s) a waiting call looks at its patience, and retries an autogroup change that
#: the kernel refused for now (one change in 100 ms system-wide, unless privileged).
_TICK = 0.1
#: prctl's option that signals a process when its parent ends (linux/prctl.h).
_PR_SET_PDEATHSIG = 1
#: What the child runs, with the descriptor and the parent's pid as arguments: it asks to die
#: with its parent before it imports anything of the package (a second or more on a loaded
#: machine, through which it would outlive a node killed meanwhile), leaves if the parent
#: has already gone, then ``serve``s.
_CHILD = f"""
import ctypes, os, signal, sys
try:
    ctypes.CDLL(None, use_errno=True).prctl({_PR_SET_PDEATHSIG}, signal.SIGKILL)
except (AttributeError, OSError):  # not linux: the pipe's end still ends it
    pass
if os.getppid() == int(sys.argv[2]):
    from wire_interference.ros.offload import serve
    serve(int(sys.argv[1]), None if sys.argv[3] == 'idle' else int(sys.argv[3]))
"""


class OffloadError(RuntimeError):
    """A call to the child failed: it raised, or it died."""


class Offload:
    """
    An object made by ``factory()`` in a child process; ``call`` runs its methods.

    The child runs in the idle scheduling class, its autogroup lowered until a call waits
    longer than ``patience`` seconds, or with ``niceness`` (``nice`` steps below the node, its
    autogroup a peer of the node's) for work that must go on when other processes take every
    core.
    """

    def __init__(self, factory, name, niceness=None, patience=OFFLOAD_PATIENCE):
        self._factory, self._name, self._niceness = factory, name, niceness
        self._patience = patience
        # The nice values of the child's autogroup: while calls wait within their patience
        # and beyond it (None: no autogroups here), and the one it has (a new session's, 0).
        self._nices, self._autogroup = None, 0
        node = autogroup_nice(os.getpid())
        if node is not None:
            self._nices = (OFFLOAD_AUTOGROUP_NICE if niceness is None else node), node
        # _lock: one call at a time; _state: the child's start and end (close takes only it).
        self._lock, self._state = threading.Lock(), threading.Lock()
        self._process = self._connection = None
        self._closed = False
        self._configured = None  # the robot the child has, with the child's pid

    def start(self):
        """Start the child now rather than at the first call (its imports take a second)."""
        with self._lock:
            if self._process is None:
                self._start()

    def call(self, method, *args):
        """Return ``method(*args)`` of the child's object (starting the child if need be)."""
        with self._lock:
            if self._closed:
                raise OffloadError(f'{self._name}: closed')
            if self._process is None:
                self._start()
            try:
                self._connection.send((method, args))
                ok, result = self._answer()
            except (EOFError, OSError) as error:
                code = self._stop()
                raise OffloadError(f'{self._name}: the process ended (exit code {code})'
                                   ) from error
        if not ok:
            raise OffloadError(f'{self._name}: {result}')
        return result

    def call_for(self, robot, method, *args):
        """
        Return ``method(*args)`` of the child's object, configured for ``robot`` first.

        The child's ``configure(robot)`` is called when the robot is not the one it has (or
        the child is new): once per geometry, not with every call.
        """
        if self._configured != (robot, self.pid()) or self.pid() is None:
            self.call('configure', robot)
            self._configured = robot, self.pid()
        return self.call(method, *args)

    def pid(self):
        """Return the child's process id, None when it is not running."""
        process = self._process
        return None if process is None else process.pid

    def close(self):
        """End the child (a call that waits on it raises OffloadError); calls are refused."""
        with self._state:
            self._closed = True
            process = self._process
        if process is not None:
            process.kill()
            process.wait(5.0)

    def _start(self):
        with self._state:
            if self._closed:
                raise OffloadError(f'{self._name}: closed')
            self._connection, child = multiprocessing.connection.Pipe()
            try:
                self._process = subprocess.Popen(
                    [sys.executable, '-c', _CHILD, str(child.fileno()), str(os.getpid()),
                     'idle' if self._niceness is None else str(self._niceness)],
                    pass_fds=(child.fileno(),),
                    start_new_session=True,
                    env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
            finally:
                child.close()
        # The first message: what the child is to make (pickled by reference).
        self._connection.send(self._factory)
        self._autogroup = 0
        self._autogroup_low(True)

    def _answer(self):
        """Wait for the answer to the call just sent: see the module's note on autogroups."""
        sent = time.monotonic()
        self._autogroup_low(True)
        while not self._connection.poll(_TICK):
            self._autogroup_low(time.monotonic() - sent < self._patience)
        answer = self._connection.recv()
        self._autogroup_low(True)
        return answer

    def _autogroup_low(self, low):
        """Put the child's autogroup at its nice value within patience (``low``) or beyond."""
        pid = self.pid()
        if self._nices is not None and pid is not None:
            nice = self._nices[0 if low else 1]
            if self._autogroup != nice and set_autogroup_nice(pid, nice):
                self._autogroup = nice

    def _stop(self):
        """Forget a child that ended; return its exit code."""
        with self._state:
            process, self._process = self._process, None
        self._connection.close()
        process.kill()
        process.wait(5.0)
        return process.returncode


def autogroup_nice(pid):
    """Return the nice value of process ``pid``'s autogroup, None where there is none."""
    try:
        with open(f'/proc/{pid}/autogroup') as autogroup:
            return int(autogroup.read().split()[-1])
    except (OSError, ValueError, IndexError):
        return None


def set_autogroup_nice(pid, nice):
    """
    Set the nice value of process ``pid``'s autogroup; return False if the kernel said later.

    Where the change is not allowed (a value below 0, unprivileged), there is nothing to
    retry: True as well.
    """
    try:
        with open(f'/proc/{pid}/autogroup', 'w') as autogroup:
            autogroup.write(str(nice))
    except OSError as error:
        return error.errno != errno.EAGAIN
    return True


def serve(descriptor, niceness):
    """
    Run in the child: make the object, answer (method, args) calls until the pipe ends.

    At idle priority (``niceness`` None), else ``niceness`` steps below the node.
    """
    if niceness is not None:
        os.nice(niceness)
    else:
        try:
            os.sched_setscheduler(0, os.SCHED_IDLE, os.sched_param(0))
        except (AttributeError, OSError):  # pragma: no cover (not linux)
            os.nice(OFFLOAD_NICENESS)
    connection = multiprocessing.connection.Connection(descriptor)
    try:
        target = connection.recv()()
    except EOFError:
        return
    while True:
        try:
            method, args = connection.recv()
        except EOFError:
            return
        try:
            answer = True, getattr(target, method)(*args)
        except Exception as error:  # noqa: B902 (sent to the caller, which raises it)
            answer = False, f'{type(error).__name__}: {error}'
        connection.send(answer)
