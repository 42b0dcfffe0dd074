"""
A sweep's results on disk: the journal its records go to as they arrive, and its table.

``results.jsonl`` gets one JSON line per finished case, flushed at once: an interrupted sweep
keeps every case that finished, and the next run of the same sweep reads them back and runs
only the others (and those that failed). ``results.csv`` is the table of the sweep's cases in
their order, written when it ends: the case, its key, the varied parameters, the measures,
``seconds``, ``worker`` and ``error``.
"""

import csv
import json

JOURNAL, TABLE = 'results.jsonl', 'results.csv'


def read_journal(path):
    """
    Return {key: record} of a journal, the last record of each key (empty if none).

    A line that does not parse (the end of a run killed while writing it) is skipped.
    """
    records = {}
    try:
        with open(path, encoding='utf-8') as stream:
            for line in stream:
                try:
                    record = json.loads(line)
                except ValueError:
                    continue
                if isinstance(record, dict) and 'key' in record:
                    records[record['key']] = record
    except FileNotFoundError:
        pass
    return records


def append_record(stream, record):
    """Write one record as a JSON line and flush it."""
    stream.write(json.dumps(record, allow_nan=True) + '\n')
    stream.flush()


def table_columns(sweep):
    """Return the columns of a sweep's table."""
    return ('case', 'key', *sweep.parameters, *sweep.measures, 'seconds', 'worker', 'error')


def write_table(path, sweep, records):
    """Write the records (one per case, in the cases' order; None: not run) as CSV."""
    columns = table_columns(sweep)
    with open(path, 'w', encoding='utf-8', newline='') as stream:
        writer = csv.writer(stream)
        writer.writerow(columns)
        for record in records:
            if record is not None:
                writer.writerow(['' if record.get(name) is None else record[name]
                                 for name in columns])
