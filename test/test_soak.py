"""The short form of ``make soak`` (soak.py): seconds instead of minutes."""

from soak import soak


def test_a_short_soak_ends_alive_within_its_memory_bound_and_counts_every_refusal():
    report = soak(12.0)
    print(report)
    assert report['updates'] > 50 and 0 < report['refused'] < report['updates']
    assert report['poses_accepted'] > 0 and report['poses_rejected'] > 0
