"""Both readings of the schedule against hand-worked examples (no compiler involved)."""

from fractions import Fraction

import pytest

from aerolang.timing import schedule
from aerolang.timing.analyze import ClockError, parse_clock


def tasks(*pairs):
    return [schedule.Task(f"t{k}", Fraction(t), c) for k, (c, t) in enumerate(pairs)]


def test_rta_three_tasks_liu_layland_inconclusive_rta_schedulable():
    # (C, T) = (1, 4), (2, 6), (3, 12). By hand: R1 = 1; R2: 2 -> 2 + 1 = 3 -> 3;
    # R3: 3 -> 3 + 1 + 2 = 6 -> 3 + 2 + 2 = 7 -> 3 + 2 + 4 = 9 -> 3 + 3 + 4 = 10 -> 10.
    ts = tasks((1, 4), (2, 6), (3, 12))
    assert schedule.response_times(ts) == [1, 3, 10]
    u = schedule.utilisation(ts)
    assert u == Fraction(5, 6)
    assert u > schedule.liu_layland_bound(3)  # the sufficient test fails, the exact one passes


def test_rta_deadline_missed():
    # (2, 4), (3, 6): U = 1. R2: 3 -> 3 + 2 = 5 -> 3 + 4 = 7 > 6: missed.
    assert schedule.response_times(tasks((2, 4), (3, 6))) == [2, None]


def test_rta_exact_at_the_deadline():
    # (2, 5), (4, 10): R2: 4 -> 6 -> 8 -> 8 (ceil(8/5) = 2): meets 10; (5, 10) as the second
    # task: 5 -> 7 -> 9 -> 9... and (6, 10): 6 -> 8 -> 10 -> 10 = T, still met.
    assert schedule.response_times(tasks((2, 5), (4, 10))) == [2, 8]
    assert schedule.response_times(tasks((2, 5), (6, 10))) == [2, 10]
    assert schedule.response_times(tasks((2, 5), (7, 10))) == [2, None]


def test_rate_monotonic_order_is_by_period_ties_stable():
    ts = [
        schedule.Task("slow", Fraction(10), 1),
        schedule.Task("a", Fraction(2), 1),
        schedule.Task("b", Fraction(2), 1),
    ]
    assert [t.name for t in schedule.rate_monotonic(ts)] == ["a", "b", "slow"]


def test_liu_layland_bound():
    assert schedule.liu_layland_bound(1) == 1.0
    assert schedule.liu_layland_bound(2) == pytest.approx(0.828427, abs=1e-6)
    assert schedule.liu_layland_bound(100) == pytest.approx(0.69556, abs=1e-4)


def test_executive_ticks_and_busiest():
    # loops every 1, 2 and 4 ticks with 10, 20, 40 cycles, dispatch 3: hyperperiod 4
    ticks = schedule.executive([("a", 1, 10), ("b", 2, 20), ("c", 4, 40)], 3, None)
    assert [(t.tick, t.loops, t.cycles) for t in ticks] == [
        (0, ("a", "b", "c"), 73),
        (1, ("a",), 13),
        (2, ("a", "b"), 33),
        (3, ("a",), 13),
    ]
    # step()'s own bound caps every tick
    assert [t.cycles for t in schedule.executive([("a", 1, 10), ("b", 2, 20)], 3, 25)] == [25, 13]


@pytest.mark.parametrize(
    "text, hz",
    [
        ("168MHz", 168_000_000),
        ("480 MHz", 480_000_000),
        ("16000000", 16_000_000),
        ("32.768kHz", 32768),
        ("1GHz", 10**9),
        ("72mhz", 72_000_000),
    ],
)
def test_parse_clock(text, hz):
    assert parse_clock(text) == hz


@pytest.mark.parametrize("text", ["", "fast", "-5MHz", "0MHz", "168 MHz MHz", "1e6", "168THz"])
def test_parse_clock_rejects(text):
    with pytest.raises(ClockError):
        parse_clock(text)
