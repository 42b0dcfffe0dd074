"""How the benchmark times things: medians and 99th percentiles of repeated calls."""

import pathlib
import time

import numpy as np


HERE = pathlib.Path(__file__).resolve().parent


def median_and_p99(samples):
    """Return the median and 99th percentile of samples."""
    return float(np.median(samples)), float(np.percentile(samples, 99))


def timed(function, repeats):
    """Return the run times (s) of ``repeats`` calls."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return times
