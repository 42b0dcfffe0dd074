"""Log lines per cause: the first at once, then at most one per period with a count."""

from wire_interference.live.log_throttle import LogThrottle, MAX_MESSAGE_LENGTH, shortened


def test_a_cause_is_logged_first_then_once_per_period_with_what_was_left_out():
    throttle = LogThrottle(period=10.0)
    assert throttle.line(('update', 'anchors'), 'refused 1', 0.0) == 'refused 1'
    assert all(throttle.line(('update', 'anchors'), f'refused {k}', 0.1 * k) is None
               for k in range(2, 50))
    assert throttle.line(('update', 'anchors'), 'refused 50', 10.0) == (
        'refused 50 (48 more like it in the last 10 s)')
    assert throttle.line(('update', 'anchors'), 'refused 51', 10.5) is None


def test_causes_are_throttled_apart():
    throttle = LogThrottle(period=10.0)
    assert throttle.line(('update', 'anchors'), 'a', 0.0) == 'a'
    assert throttle.line(('update', 'frame_id'), 'b', 0.1) == 'b'
    assert throttle.line(('pose', 'frame'), 'c', 0.2) == 'c'
    assert throttle.line(('update', 'anchors'), 'a', 0.3) is None


def test_invented_causes_cannot_grow_the_table_or_the_log():
    throttle = LogThrottle(period=10.0, max_causes=8)
    lines = [throttle.line(('update', f'name_{k}'), f'refused {k}', 0.001 * k)
             for k in range(10_000)]
    assert sum(line is not None for line in lines) == 8 + 1, 'the eight, then one shared'
    assert throttle.line(('update', 'name_3'), 'again', 5.0) is None
    assert throttle.line(('update', 'name_9999'), 'again', 11.0).endswith(
        '(9991 more like it in the last 11 s)'), 'the shared cause counts them all'


def test_long_messages_are_cut_and_say_how_long_they_were():
    text = 'x' * 5000
    assert shortened(text) == 'x' * MAX_MESSAGE_LENGTH + '... (5000 characters)'
    throttle = LogThrottle()
    assert len(throttle.line(('update', 'x'), text, 0.0)) < MAX_MESSAGE_LENGTH + 30
