"""Symmetry, range and monotonicity properties, where the mathematical functions have them:
hypothesis on the Python mirror, dense sorted sweeps (and runs of consecutive doubles across
every approximation switch-over point) on the C build, which has the same bits."""

import math

import numpy as np
import pytest
from aerolang.ir import portable_math as pm
from hypothesis import given, settings
from hypothesis import strategies as st

finite = st.floats(allow_nan=False, allow_infinity=False)
unit = st.floats(min_value=-1.0, max_value=1.0)
PI_R = math.pi  # binary64 pi, slightly below pi: results may reach it by rounding
PIO2_R = math.pi / 2


def _bits(x: float) -> int:
    return int(np.float64(x).view(np.uint64))


@settings(max_examples=400, deadline=None)
@given(finite)
def test_odd_functions_are_exactly_odd(x):
    for fn in (pm.sin, pm.tan, pm.atan):
        assert _bits(fn(-x)) == _bits(-fn(x)), fn.__name__


@settings(max_examples=400, deadline=None)
@given(unit)
def test_asin_odd_and_acos_reflection(x):
    assert _bits(pm.asin(-x)) == _bits(-pm.asin(x))
    # acos(-x) = pi - acos(x): within the rounding of both sides
    assert math.isclose(pm.acos(-x), PI_R - pm.acos(x), rel_tol=0, abs_tol=4 * 2.0**-52)


@settings(max_examples=400, deadline=None)
@given(finite)
def test_cos_is_exactly_even(x):
    assert _bits(pm.cos(-x)) == _bits(pm.cos(x))


@settings(max_examples=400, deadline=None)
@given(finite, finite)
def test_atan2_and_hypot_symmetries(y, x):
    assert _bits(pm.atan2(-y, x)) == _bits(-pm.atan2(y, x))
    h = pm.hypot(x, y)
    assert _bits(h) == _bits(pm.hypot(y, x)) == _bits(pm.hypot(-x, y)) == _bits(pm.hypot(x, -y))
    assert h >= max(abs(x), abs(y))
    assert -PI_R <= pm.atan2(y, x) <= PI_R


@settings(max_examples=400, deadline=None)
@given(finite)
def test_ranges(x):
    assert -1.0 <= pm.sin(x) <= 1.0 and -1.0 <= pm.cos(x) <= 1.0
    assert -PIO2_R <= pm.atan(x) <= PIO2_R
    assert pm.exp(x) >= 0.0
    if -1.0 <= x <= 1.0:
        assert -PIO2_R <= pm.asin(x) <= PIO2_R and 0.0 <= pm.acos(x) <= PI_R


@settings(max_examples=400, deadline=None)
@given(finite, finite)
def test_monotone_pairs(a, b):
    lo, hi = min(a, b), max(a, b)
    assert pm.exp(lo) <= pm.exp(hi)
    assert pm.atan(lo) <= pm.atan(hi)
    if lo > 0.0:
        assert pm.log(lo) <= pm.log(hi)


@settings(max_examples=200, deadline=None)
@given(st.floats(min_value=1e-300, max_value=1e300))
def test_exp_log_round_trip(x):
    assert math.isclose(pm.exp(pm.log(x)), x, rel_tol=2.0**-52 * (1 + abs(math.log(x))) * 2)


# ---- dense sweeps on the C build ------------------------------------------------------------


def _consecutive(center: float, count: int) -> np.ndarray:
    """count consecutive doubles around center (center > 0)."""
    start = np.float64(center).view(np.int64) - count // 2
    return np.arange(start, start + count, dtype=np.int64).view(np.float64)


MONOTONE = [
    # (function, increasing?, interval, switch-over points of the implementation inside it)
    (
        "exp",
        True,
        (-745.5, 709.782712893384),
        [0.5 * math.log(2), 1.5 * math.log(2), 2.0**-28, -708.3964185322641],
    ),
    ("log", True, (1e-300, 1e300), [1.0, math.sqrt(0.5), math.sqrt(2.0), 1.0 + 2.0**-20]),
    ("atan", True, (-1e20, 1e20), [7 / 16, 11 / 16, 19 / 16, 39 / 16, 2.0**-27, 2.0**66]),
    ("asin", True, (-1.0, 1.0), [0.5, 0.975, 2.0**-26]),
    ("acos", False, (-1.0, 1.0), [0.5, 2.0**-57]),
    ("sin", True, (-math.pi / 2, math.pi / 2), [math.pi / 4, 2.0**-26, 0.6744]),
    ("cos", False, (0.0, math.pi), [math.pi / 4, 3 * math.pi / 4, math.pi / 2]),
    ("tan", True, (-1.5707963267948963, 1.5707963267948963), [0.6744, math.pi / 4, 2.0**-27]),
]


@pytest.mark.parametrize(
    ("name", "increasing", "interval", "switches"), MONOTONE, ids=[m[0] for m in MONOTONE]
)
def test_monotone_dense(host_math, name, increasing, interval, switches):
    rng = np.random.default_rng(3)
    lo, hi = interval
    parts = [rng.uniform(lo, hi, 400_000)]
    if lo > 0:
        parts.append(np.exp(rng.uniform(math.log(lo), math.log(hi), 200_000)))
    for s in switches:
        for v in (s, -s):
            if lo <= v <= hi:
                parts.append(_consecutive(abs(v), 1 << 16) * math.copysign(1.0, v))
    x = np.unique(np.concatenate(parts))
    x = x[(x >= lo) & (x <= hi)]
    y = host_math.unary(name, np.ascontiguousarray(x))
    assert np.all(np.isfinite(y))
    steps = np.diff(y) if increasing else -np.diff(y)
    bad = np.flatnonzero(steps < 0)
    assert len(bad) == 0, f"{name} not monotone at {[float(x[i]).hex() for i in bad[:5]]}"
