"""Special values: signed zeros, infinities, NaN, subnormals and the C99 Annex F cases, in
the C build and in the Python mirror (NaNs compared by class)."""

import math

import numpy as np
import pytest
from aerolang.ir import portable_math as pm

INF = math.inf
NAN = math.nan
TINY = 5e-324  # smallest subnormal
SUB = 1e-310
PI = math.pi  # pi rounded to binary64
PIO2 = math.pi / 2
DBL_MAX = 1.7976931348623157e308

CASES = [
    ("sin", (0.0,), 0.0),
    ("sin", (-0.0,), -0.0),
    ("sin", (INF,), NAN),
    ("sin", (-INF,), NAN),
    ("sin", (NAN,), NAN),
    ("sin", (TINY,), TINY),
    ("sin", (-SUB,), -SUB),
    ("sin", (2.0**-30,), 2.0**-30),
    ("cos", (0.0,), 1.0),
    ("cos", (-0.0,), 1.0),
    ("cos", (INF,), NAN),
    ("cos", (NAN,), NAN),
    ("cos", (TINY,), 1.0),
    ("tan", (0.0,), 0.0),
    ("tan", (-0.0,), -0.0),
    ("tan", (-INF,), NAN),
    ("tan", (NAN,), NAN),
    ("tan", (-SUB,), -SUB),
    ("asin", (0.0,), 0.0),
    ("asin", (-0.0,), -0.0),
    ("asin", (1.0,), PIO2),
    ("asin", (-1.0,), -PIO2),
    ("asin", (1.0000000000000002,), NAN),
    ("asin", (-INF,), NAN),
    ("asin", (NAN,), NAN),
    ("asin", (SUB,), SUB),
    ("acos", (1.0,), 0.0),
    ("acos", (-1.0,), PI),
    ("acos", (0.0,), PIO2),
    ("acos", (-0.0,), PIO2),
    ("acos", (1.0000000000000002,), NAN),
    ("acos", (INF,), NAN),
    ("acos", (NAN,), NAN),
    ("acos", (TINY,), PIO2),
    ("atan", (0.0,), 0.0),
    ("atan", (-0.0,), -0.0),
    ("atan", (INF,), PIO2),
    ("atan", (-INF,), -PIO2),
    ("atan", (NAN,), NAN),
    ("atan", (-TINY,), -TINY),
    ("atan", (2.0**70,), PIO2),
    ("atan2", (0.0, 0.0), 0.0),
    ("atan2", (-0.0, 0.0), -0.0),
    ("atan2", (0.0, -0.0), PI),
    ("atan2", (-0.0, -0.0), -PI),
    ("atan2", (0.0, -1.0), PI),
    ("atan2", (-0.0, -1.0), -PI),
    ("atan2", (0.0, 1.0), 0.0),
    ("atan2", (-0.0, 1.0), -0.0),
    ("atan2", (1.0, 0.0), PIO2),
    ("atan2", (-1.0, -0.0), -PIO2),
    ("atan2", (1.0, -INF), PI),
    ("atan2", (-1.0, -INF), -PI),
    ("atan2", (1.0, INF), 0.0),
    ("atan2", (-1.0, INF), -0.0),
    ("atan2", (INF, 1.0), PIO2),
    ("atan2", (-INF, -5.0), -PIO2),
    ("atan2", (INF, INF), PI / 4),
    ("atan2", (-INF, INF), -PI / 4),
    ("atan2", (INF, -INF), 3 * PI / 4),
    ("atan2", (-INF, -INF), -3 * PI / 4),
    ("atan2", (NAN, 1.0), NAN),
    ("atan2", (1.0, NAN), NAN),
    ("atan2", (1.0, 1.0), PI / 4),
    ("atan2", (TINY, TINY), PI / 4),
    ("atan2", (DBL_MAX, DBL_MAX), PI / 4),
    ("exp", (0.0,), 1.0),
    ("exp", (-0.0,), 1.0),
    ("exp", (INF,), INF),
    ("exp", (-INF,), 0.0),
    ("exp", (NAN,), NAN),
    ("exp", (710.0,), INF),
    ("exp", (-746.0,), 0.0),
    ("exp", (TINY,), 1.0),
    ("exp", (-TINY,), 1.0),
    ("exp", (-745.0,), 5e-324),
    ("exp", (709.782712893384,), 1.7976931348622732e308),
    ("log", (0.0,), -INF),
    ("log", (-0.0,), -INF),
    ("log", (1.0,), 0.0),
    ("log", (-1.0,), NAN),
    ("log", (-INF,), NAN),
    ("log", (INF,), INF),
    ("log", (NAN,), NAN),
    ("log", (TINY,), -744.4400719213812),
    ("log", (DBL_MAX,), 709.782712893384),
    ("log", (2.0,), 0.6931471805599453),
    ("hypot", (INF, NAN), INF),
    ("hypot", (NAN, -INF), INF),
    ("hypot", (NAN, 1.0), NAN),
    ("hypot", (1.0, NAN), NAN),
    ("hypot", (-3.0, 4.0), 5.0),
    ("hypot", (5.0, -0.0), 5.0),
    ("hypot", (-0.0, 0.0), 0.0),
    ("hypot", (-SUB, 0.0), SUB),
    ("hypot", (DBL_MAX, DBL_MAX), INF),
    ("hypot", (3 * TINY, 4 * TINY), 5 * TINY),
    ("hypot", (-INF, -INF), INF),
    ("hypot", (3e300, 4e300), 5e300),
    ("hypot", (6e-320, 8e-320), 1e-319),
    # binary32 variants: the binary64 result rounded once
    ("sinf", (-0.0,), -0.0),
    ("cosf", (INF,), NAN),
    ("expf", (89.0,), INF),
    ("expf", (-104.0,), 0.0),
    ("expf", (-103.0,), 1.401298464324817e-45),
    ("logf", (0.0,), -INF),
    ("logf", (1.401298464324817e-45,), -103.2789306640625),
    ("hypotf", (3.4028234663852886e38, 3.4028234663852886e38), INF),
    ("atan2f", (-0.0, -1.0), -3.1415927410125732),
    ("atanf", (INF,), 1.5707963705062866),
    ("asinf", (1.0,), 1.5707963705062866),
]


def _same(expected: float, got: float) -> bool:
    if math.isnan(expected):
        return math.isnan(got)
    return np.float64(expected).view(np.uint64) == np.float64(got).view(np.uint64)


@pytest.mark.parametrize(("name", "args", "expected"), CASES, ids=[f"{c[0]}{c[1]}" for c in CASES])
def test_special_value(host_math, name, args, expected):
    c_got = getattr(host_math.lib, f"aero_{name}")(*args)
    py_got = getattr(pm, name)(*args)
    assert _same(expected, c_got), f"C aero_{name}{args} = {c_got!r}, expected {expected!r}"
    assert _same(expected, py_got), f"Python {name}{args} = {py_got!r}, expected {expected!r}"


def test_binary32_results_are_binary32_values():
    for fn in (pm.sinf, pm.expf, pm.logf, pm.atanf):
        for x in (0.1, 1.7, 12.5, 3e38):
            y = fn(x)
            assert math.isinf(y) or float(np.float32(y)) == y


def test_builtin_tables_cover_every_function():
    assert (
        set(pm.F64)
        == set(pm.F32)
        == {"sin", "cos", "tan", "asin", "acos", "atan", "atan2", "exp", "log", "hypot"}
    )
    assert pm.F64["atan2"] is pm.atan2 and pm.F32["hypot"] is pm.hypotf
