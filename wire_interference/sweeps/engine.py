"""
A sweep's cases as tasks on Dask (``dask.distributed``): a local cluster, or one given.

With no scheduler address, a ``LocalCluster`` on this machine: worker processes (one per
core, or ``workers``), one thread each, on loopback. With ``tcp://HOST:PORT``, the cluster
of that scheduler. The cases go out with ``Client.map`` under their keys, and come back in
the order they finish (``as_completed``): each record goes to the journal at once
(``sweeps.table``), so that nothing finished is lost. A worker that dies takes its running
case with it, and Dask runs that case again elsewhere; a case that raises, or that Dask gives
up on, is recorded with its error. The results depend on the cases only: the same table
whatever the cluster and its size (but for ``seconds`` and ``worker``).
"""

import contextlib
from dataclasses import dataclass
import logging
import os
import pathlib
import time

from wire_interference.errors import InputError
from wire_interference.sweeps.cases import blank_record, Job, run_case
from wire_interference.sweeps.table import (append_record, JOURNAL, read_journal, TABLE,
                                            write_table)

#: Seconds a client waits for a given scheduler before the sweep is refused.
CONNECT_TIMEOUT = 30.0


@dataclass(frozen=True)
class SweepRun:
    """
    What a run of a sweep did: the records of its cases, in order, and its counts.

    ``records`` (one per case; every case has one at the end) come from this run or, for
    ``resumed`` cases, from the journal; ``failed`` counts the cases recorded with an error.
    """

    records: tuple
    computed: int
    resumed: int
    failed: int
    seconds: float
    table: pathlib.Path


def run_sweep(sweep, out, scheduler=None, workers=None, progress=None):
    """
    Run every case of ``sweep`` not yet in ``out``'s journal; return the SweepRun.

    ``progress(done, total, failed, elapsed, left)`` is called as each case finishes (left:
    seconds at the pace since the first case of this run finished; None at the first).
    Raise InputError for an unreachable scheduler (``--scheduler``), a Python without Dask
    (``sweep``) or an output directory that cannot be written (``--out``).
    """
    started = time.perf_counter()
    out = pathlib.Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
        journal = open(out / JOURNAL, 'a', encoding='utf-8')
    except OSError as error:
        raise InputError('--out', f'cannot write {out}: {error.strerror}') from None
    with journal:
        known = read_journal(out / JOURNAL)
        done = {case.key: known[case.key] for case in sweep.cases
                if case.key in known and not known[case.key]['error']}
        pending = [case for case in sweep.cases if case.key not in done]
        resumed, failed, total = len(done), 0, len(sweep.cases)
        if pending:
            with _client(scheduler, workers or min(len(pending), os.cpu_count() or 1)) as client:
                failed = _run(client, sweep, pending, journal, done, progress, started)
    records = tuple(done[case.key] for case in sweep.cases)
    write_table(out / TABLE, sweep, records)
    return SweepRun(records, total - resumed, resumed, failed,
                    time.perf_counter() - started, out / TABLE)


def _run(client, sweep, pending, journal, done, progress, started):
    """Submit the pending cases, record each as it finishes; return how many failed."""
    from distributed import as_completed

    cases = {f'wire-interference-{case.key}': case for case in pending}
    futures = client.map(run_case, [Job(sweep.analysis, sweep.settings, sweep.base,
                                        case.index, case.key, case.values)
                                    for case in pending], key=list(cases))
    failed, finished, total, resumed = 0, 0, len(sweep.cases), len(done)
    for future in as_completed(futures):
        case = cases[future.key]
        try:
            record = future.result()
        except Exception as error:  # noqa: B902 (Dask gave up on it: recorded, the rest go on)
            record = dict(blank_record(sweep.analysis, case.index, case.key, case.values),
                          seconds=None, worker='', error=f'{type(error).__name__}: {error}')
        future.release()
        append_record(journal, record)
        done[case.key] = record
        failed += bool(record['error'])
        finished += 1
        now = time.perf_counter()
        if finished == 1:
            first = now  # the pace is taken from here: the first case pays for the start-up
        if progress is not None:
            left = None if finished == 1 else (
                (now - first) / (finished - 1) * (len(pending) - finished))
            progress(resumed + finished, total, failed, now - started, left)
    return failed


@contextlib.contextmanager
def _client(scheduler, workers):
    """Yield a Dask client of the given scheduler, or of a new local cluster of ``workers``."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise InputError('sweep', 'needs the Python packages dask and distributed (pinned in '
                         'requirements/venv.txt; docs/install.md)') from None
    if scheduler:
        try:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as error:
            raise InputError('--scheduler', f'{scheduler}: {error}') from None
        with client:
            yield client
        return
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      host='127.0.0.1', dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        yield client
