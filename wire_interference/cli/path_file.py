"""
The planned path of ``wire-interference path``, read from CSV, YAML or JSON.

A CSV file has a header naming its columns: ``x, y, z`` and either ``qx, qy, qz, qw`` or
``psi, theta, phi`` (z-x-z Euler angles in degrees, as ``--euler``), and optionally ``t``
(seconds, non-decreasing; the check uses the poses only). A YAML or JSON file (by its
suffix ``.yaml``, ``.yml`` or ``.json``) holds a list of records with the same keys.
Anything else is refused naming the line (CSV, the header is line 1) or the record
(0-based) and the reason.
"""

import csv
import io
import json
import math
import pathlib

import numpy as np
from wire_interference.errors import InputError
from wire_interference.geometry.rotation import euler_zxz_to_matrix, matrix_to_quaternion
import yaml

POSITION = ('x', 'y', 'z')
QUATERNION = ('qx', 'qy', 'qz', 'qw')
EULER = ('psi', 'theta', 'phi')
TIME = 't'


def read_path(path):
    """Return (positions (m, 3), quaternions (m, 4), labels) of a path file; see above."""
    try:
        text = pathlib.Path(path).read_text(encoding='utf-8')
    except (OSError, UnicodeDecodeError) as error:
        raise InputError('--path', f'cannot read {path}: {error}') from None
    if pathlib.Path(path).suffix.lower() in ('.yaml', '.yml', '.json'):
        records, labels = _records(text, path)
    else:
        rows = list(csv.reader(io.StringIO(text)))
        if not rows:
            raise InputError('--path', f'{path} is empty')
        header = [name.strip() for name in rows[0]]
        _columns(header, 'the header')
        records, labels = [], []
        for number, row in enumerate(rows[1:], start=2):
            if not row or all(not cell.strip() for cell in row):
                continue
            if len(row) != len(header):
                raise InputError('--path', f'line {number}: {len(row)} values for '
                                           f'{len(header)} columns')
            records.append(dict(zip(header, row)))
            labels.append(f'line {number}')
    positions, quaternions, times = [], [], []
    for record, label in zip(records, labels):
        keys = _columns(list(record), label)
        values = {key: _number(record[key], key, label) for key in keys}
        positions.append([values[key] for key in POSITION])
        if QUATERNION[0] in values:
            quaternions.append([values[key] for key in QUATERNION])
        else:
            quaternions.append(matrix_to_quaternion(euler_zxz_to_matrix(
                *(values[key] for key in EULER))))
        if TIME in values:
            if times and values[TIME] < times[-1]:
                raise InputError('--path', f'{label}: t = {values[TIME]:g} is before the '
                                           f"previous pose's {times[-1]:g}")
            times.append(values[TIME])
    return (np.array(positions, dtype=float).reshape(-1, 3),
            np.array(quaternions, dtype=float).reshape(-1, 4), labels)


def _records(text, path):
    try:
        data = (json.loads(text) if str(path).lower().endswith('.json')
                else yaml.safe_load(text))
    except (ValueError, yaml.YAMLError) as error:
        raise InputError('--path', f'cannot parse {path}: {str(error).splitlines()[0]}') \
            from None
    if not isinstance(data, list) or not all(isinstance(r, dict) for r in data):
        raise InputError('--path', f'{path} must hold a list of records (x, y, z, ...)')
    return [{str(k): v for k, v in record.items()} for record in data], \
        [f'record {k}' for k in range(len(data))]


def _columns(keys, where):
    """Return the keys of a record after checking them (``where`` names it in errors)."""
    known = set(POSITION + QUATERNION + EULER + (TIME,))
    unknown = [key for key in keys if key not in known]
    if unknown:
        raise InputError('--path', f'{where}: unknown column {unknown[0]!r} (expected x, y, '
                                   'z, then qx, qy, qz, qw or psi, theta, phi, optionally t)')
    present = set(keys)
    has_quaternion = present >= set(QUATERNION)
    has_euler = present >= set(EULER)
    missing = [key for key in POSITION if key not in present]
    if missing or has_quaternion == has_euler:
        what = (f'missing {missing[0]!r}' if missing else
                'both a quaternion and Euler angles' if has_quaternion else
                'no complete orientation (qx, qy, qz, qw or psi, theta, phi)')
        raise InputError('--path', f'{where}: {what}')
    partial = [key for key in QUATERNION + EULER if key in present
               and not (has_quaternion and key in QUATERNION or has_euler and key in EULER)]
    if partial:
        raise InputError('--path', f'{where}: {partial[0]!r} without the rest of its '
                                   'orientation')
    return keys


def _number(value, key, label):
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InputError('--path', f'{label}: {key} = {value!r} is not a number') from None
    if not math.isfinite(number):
        raise InputError('--path', f'{label}: {key} = {value!r} is not finite')
    return number


def write_path(path, positions, quaternions):
    """Write poses (positions (m, 3), unit quaternions (m, 4)) as a CSV path file."""
    lines = [','.join(POSITION + QUATERNION)]
    lines += [','.join(repr(float(v)) for v in (*p, *q)) for p, q in zip(positions, quaternions)]
    try:
        pathlib.Path(path).write_text('\n'.join(lines) + '\n', encoding='utf-8')
    except OSError as error:
        raise InputError('--witness', f'cannot write {path}: {error.strerror}') from None
