"""
The node's console output through a relay that never blocks the node.

rcutils writes each log line to stderr with a blocking ``write()`` from the thread that logs,
holding the interpreter lock. When nobody reads the other end (a supervisor's pipe that is
never drained, a terminal stopped with Ctrl-S), that write blocks, and with it every callback
of the node, its timers and its shutdown. ``ConsoleRelay`` puts pipes of its own in place of
the standard streams and forwards what arrives to the real ones from a thread, writing only
what they accept without blocking. Output they do not take is kept up to ``BUFFER_BYTES`` per
stream, then the oldest is dropped and counted, and a note says so once the stream flows
again; ``~/.ros/log`` still has every line. Nothing here imports rclpy.
"""

import os
import select
import stat
import threading

#: Bytes of output kept per stream while the real stream does not accept them.
BUFFER_BYTES = 256 * 1024
#: Bytes written to a real stream at once (a pipe takes this much without blocking).
_CHUNK = 4096
#: Size asked for the relay's own pipes (Linux ``F_SETPIPE_SZ``; the default is 64 KiB).
_PIPE_BYTES = 1024 * 1024
_F_SETPIPE_SZ = 1031


class _Stream:
    """One relayed stream: its number, the saved original, the relay pipe and the backlog."""

    def __init__(self, fd):
        self.fd = fd
        self.original = os.dup(fd)
        self.sink = _non_blocking_writer(fd)
        self.source, write_end = os.pipe()
        try:
            import fcntl
            fcntl.fcntl(write_end, _F_SETPIPE_SZ, _PIPE_BYTES)
        except OSError:
            pass  # a smaller pipe only makes the relay wake more often
        os.set_blocking(self.source, False)
        os.dup2(write_end, fd)
        os.close(write_end)
        self.pending = bytearray()
        self.dropped = 0
        self.unreported = 0
        self.open = True


class ConsoleRelay:
    """Relays file descriptors ``fds`` (see the module documentation) until ``close``."""

    def __init__(self, fds=(1, 2), buffer_bytes=BUFFER_BYTES):
        self.buffer_bytes = buffer_bytes
        self._streams = [_Stream(fd) for fd in fds]
        self._thread = threading.Thread(target=self._run, name='console relay', daemon=True)
        self._thread.start()

    @property
    def dropped(self):
        """Return the number of bytes of output dropped so far, over all streams."""
        return sum(stream.dropped for stream in self._streams)

    def original(self, fd):
        """Return a descriptor of the real stream behind ``fd`` (for a fault handler)."""
        return next(stream.original for stream in self._streams if stream.fd == fd)

    def close(self, timeout=1.0):
        """Put the real streams back, forward what is left for up to ``timeout`` seconds."""
        for stream in self._streams:
            os.dup2(stream.original, stream.fd)  # closes the relay pipe's last write end
        self._thread.join(timeout)

    def _run(self):
        streams = list(self._streams)
        while any(stream.open or stream.pending for stream in streams):
            poller = select.poll()
            for stream in streams:
                if stream.open:
                    poller.register(stream.source, select.POLLIN)
                if stream.pending and stream.sink is not None:
                    poller.register(stream.sink, select.POLLOUT)
            if not poller.poll(None if any(s.open for s in streams) else 200):
                return  # nothing open, and the real streams take nothing more
            for stream in streams:
                self._read(stream)
                _write(stream)

    def _read(self, stream):
        while stream.open:
            try:
                data = os.read(stream.source, 65536)
            except BlockingIOError:
                return
            if not data:
                stream.open = False
                os.close(stream.source)
                return
            stream.pending += data
            excess = len(stream.pending) - self.buffer_bytes
            if excess > 0:
                del stream.pending[:excess]
                stream.dropped += excess
                stream.unreported += excess


def _write(stream):
    """Write what the real stream takes without blocking."""
    while stream.pending and stream.sink is not None:
        if stream.unreported:
            note = (f'[console relay: {stream.unreported} bytes of output dropped while the '
                    'stream took nothing]\n').encode()
            stream.pending[:0] = note
            stream.unreported = 0
        try:
            written = os.write(stream.sink, stream.pending[:_CHUNK])
        except BlockingIOError:
            return
        except OSError:
            stream.dropped += len(stream.pending)
            stream.pending.clear()
            stream.sink = None  # the reader is gone: drop from now on
            return
        del stream.pending[:written]


def _non_blocking_writer(fd):
    """
    Return a descriptor that writes to the same place as ``fd`` without ever blocking.

    A pipe or a terminal is opened anew through /proc with O_NONBLOCK, a description of its
    own, so that the flag does not reach the other processes that share the stream (a shell
    on the terminal). Other kinds (a regular file, a socket) are duplicated: a file write
    does not wait for a reader.
    """
    mode = os.fstat(fd).st_mode
    if stat.S_ISFIFO(mode) or stat.S_ISCHR(mode):
        try:
            return os.open(f'/proc/self/fd/{fd}',
                           os.O_WRONLY | os.O_NONBLOCK | os.O_NOCTTY | os.O_CLOEXEC)
        except OSError:
            pass
    return os.dup(fd)
