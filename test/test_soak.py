"""The short form of ``make soak`` (soak.py): a minute instead of minutes."""

import pytest
from soak import soak

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def test_a_soak_of_a_minute_ends_alive_within_its_memory_bound_and_counts_every_refusal():
    """A minute: some 10 000 poses and 500 updates, enough for the per-event leak bound."""
    report = soak(60.0)
    print(report)
    assert report['updates'] > 100 and 0 < report['refused'] < report['updates']
    assert report['poses_accepted'] > 0 and report['poses_rejected'] > 0
