"""The two readings of a component's schedule (docs/language.md, timing).

(a) The generated executive: `step()` runs every due loop in turn at each base tick; it must
    finish within the base tick at every tick of the hyperperiod (the least common multiple of
    the loops' tick counts). This reading decides E0510.
(b) Rate-monotonic: one preemptive task per LOOP, priorities by period (ties in schedule
    order), deadline = period. The Liu-Layland test U <= n(2^(1/n) - 1) is sufficient; the
    exact verdict is response-time analysis (Joseph and Pandya 1986; Audsley et al. 1993):
    R = C + sum over higher-priority j of ceil(R / T_j) C_j, iterated from R = C to a fixed
    point, schedulable iff R <= T. All arithmetic is exact (fractions of cycles).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction


@dataclass(frozen=True, slots=True)
class Task:
    name: str
    period: Fraction  # cycles (period in seconds times the clock)
    wcet: int  # cycles


def liu_layland_bound(n: int) -> float:
    return n * (2.0 ** (1.0 / n) - 1.0) if n > 0 else 1.0


def utilisation(tasks: list[Task]) -> Fraction:
    return sum((Fraction(t.wcet) / t.period for t in tasks), Fraction(0))


def response_times(tasks: list[Task]) -> list[Fraction | None]:
    """Exact worst-case response time of each task, highest priority first (the order given);
    None when it exceeds the task's period (deadline missed)."""
    out: list[Fraction | None] = []
    for i, task in enumerate(tasks):
        higher = tasks[:i]
        r = Fraction(task.wcet)
        while True:
            nxt = task.wcet + sum(math.ceil(r / h.period) * h.wcet for h in higher)
            if nxt > task.period:
                out.append(None)
                break
            if nxt == r:
                out.append(r)
                break
            r = Fraction(nxt)
    return out


def rate_monotonic(tasks: list[Task]) -> list[Task]:
    """Priority order: shorter period first, ties in the order given (stable sort)."""
    return sorted(tasks, key=lambda t: t.period)


@dataclass(frozen=True, slots=True)
class Tick:
    tick: int
    loops: tuple[str, ...]
    cycles: int


def hyperperiod(every: list[tuple[str, int, int]]) -> int:
    hyper = 1
    for _, k, _ in every:
        hyper = math.lcm(hyper, k)
    return hyper


def executive(
    every: list[tuple[str, int, int]], dispatch: int, step_bound: int | None, limit: int = 100_000
) -> list[Tick]:
    """The load of each tick of the hyperperiod: `every` holds (loop, ticks between runs, wcet
    cycles) in schedule order; `dispatch` bounds step()'s own code on any path (its calls to
    the loops not counted), `step_bound` step()'s whole bound (also an upper bound at every
    tick: the smaller of the two is kept). Every loop runs at tick 0, so tick 0 is the busiest;
    at most `limit` ticks are listed."""
    ticks = []
    for t in range(min(hyperperiod(every), limit)):
        due = [(name, c) for name, k, c in every if t % k == 0]
        load = dispatch + sum(c for _, c in due)
        if step_bound is not None:
            load = min(load, step_bound)
        ticks.append(Tick(t, tuple(n for n, _ in due), load))
    return ticks
