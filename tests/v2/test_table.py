"""TABLE (docs/language.md, "TABLE"): constant, strictly increasing breakpoints (E0208 otherwise),
linear interpolation in a fixed order, end values held, NaN in gives NaN; the interpreter, the
Python backend with --exact and the C backend give the same bits, which an independent step by
step binary32 computation (numpy.float32) also gives."""

import math
from pathlib import Path

import numpy as np
import pytest
from engines import bits, runs

from aerolang.compiler import compile_source

ROOT = Path(__file__).resolve().parents[2]
TABLES = (ROOT / "tests" / "programs" / "py" / "tables.aero").read_text()
KP_X = [60.0, 90.0, 120.0, 180.0, 250.0]
KP_Y = [2.0, 1.6, 1.2, 0.8, 0.5]


def kp_by_hand(v: float) -> float:
    """The documented rule in numpy.float32, each operation rounded to binary32."""
    f = np.float32
    x = f(v)
    if math.isnan(x):
        return math.nan
    xs, ys = [f(a) for a in KP_X], [f(b) for b in KP_Y]
    if x <= xs[0]:
        return float(ys[0])
    if x >= xs[-1]:
        return float(ys[-1])
    i = max(k for k in range(len(xs) - 1) if xs[k] <= x)
    t = f(f(x - xs[i]) / f(xs[i + 1] - xs[i]))
    return float(f(ys[i] + f(t * f(ys[i + 1] - ys[i]))))


SPEEDS = [
    0.0,
    -0.0,
    59.99,
    60.0,
    60.000004,
    75.0,
    89.99999,
    90.0,
    100.3,
    119.5,
    150.0,
    200.0,
    249.99998,
    250.0,
    1e30,
    math.inf,
    -math.inf,
    math.nan,
    *np.random.default_rng(16).uniform(40.0, 270.0, 200).tolist(),
]


@pytest.fixture(scope="module")
def schedule(tmp_path_factory):
    return runs(TABLES, "Schedule", tmp_path_factory.mktemp("tables"))


def test_f32_table_bit_identical_in_every_engine_and_by_hand(schedule):
    for v in SPEEDS:
        got = []
        for e in schedule:
            e["airspeed"] = v
            e["alpha"] = 0.0
            e.step()
            got.append(bits(e["gain"]))
        assert got == [bits(kp_by_hand(v))] * 3, (v, got)


def test_end_values_held_and_nan_gives_nan(schedule):
    for e in schedule:
        for v, expected in ((-1e9, 2.0), (1e9, 0.5), (math.inf, 0.5), (-math.inf, 2.0)):
            e["airspeed"] = v
            e.step()
            assert e["gain"] == float(np.float32(expected)), e.engine
        e["airspeed"] = math.nan
        e.step()
        assert math.isnan(e["gain"]), e.engine


def test_f64_table_and_two_point_table(schedule):
    for alpha in (-20.0, -10.0, -6.25, -1.0, 0.0, 3.0, 7.5, 11.0, 15.0, 40.0, math.nan):
        got = set()
        for e in schedule:
            e["airspeed"] = 50.0
            e["alpha"] = alpha
            e.step()
            got.add((bits(e["limit"]), bits(e["two_point"])))
        assert len(got) == 1, (alpha, got)
    for e in schedule:
        e["alpha"] = -6.25  # halfway between -10 and -2.5: 4.0 + 0.5 * (2.0 - 4.0)
        e["airspeed"] = 25.0
        e.step()
        assert e["limit"] == 3.0 and e["two_point"] == 250.0


def _errors(table: str) -> list[tuple[str, int, int]]:
    text = (
        "MODULE t\nCOMPONENT C\n  PARAM P: F32 = 1\n  INPUT x: F32@m\n  OUTPUT y: F32 = 0\n"
        f"  {table}\n  LOOP l PERIOD 1[s]\n    y = f(x)\n  END\nEND\n"
    )
    result = compile_source(text.encode(), "t.aero")
    return [
        (d.code, d.span.line, d.span.col) for d in result.diagnostics.items if d.severity == "error"
    ]


@pytest.mark.parametrize(
    "table, at",
    [
        ("TABLE f(x: F32@m) -> F32 = [0, 2, 1][m] -> [0, 1, 2]", "1][m]"),  # not increasing
        ("TABLE f(x: F32@m) -> F32 = [0, 1, 1][m] -> [0, 1, 2]", "1][m]"),  # equal
        ("TABLE f(x: F32@m) -> F32 = [1, 1.00000001][m] -> [0, 1]", "1.0000"),  # equal in F32
        ("TABLE f(x: F32@m) -> F32 = [0, 1, 2][m] -> [0, 1]", "[0, 1]"),  # lengths differ
        ("TABLE f(x: F32@m) -> F32 = [0][m] -> [1]", "[0]"),  # one point
        ("TABLE f(x: F32@m) -> F32 = [0, P][m] -> [1, 2]", "P]"),  # not a constant
        ("TABLE f(x: F32@m) -> F32 = [0, 1][m] -> [1, x]", "x]"),  # not a constant
        ("TABLE f(x: F32@m) -> F32 = [0, 1[m]][m] -> [1, 2]", "1[m]]"),  # a unit inside
        ("TABLE f(x: F32@m) -> F64 = [0, 1][m] -> [1, 2]", "F64"),  # two precisions
        ("TABLE f(x: I32) -> F32 = [0, 1] -> [1, 2]", "I32"),  # not a float
    ],
)
def test_malformed_table_is_E0208(table, at):
    assert _errors(table) == [("E0208", 6, 3 + table.index(at))]


def test_table_units_convert_exactly_and_mismatches_are_unit_errors():
    assert _errors("TABLE f(x: F32@m) -> F32 = [0, 1][km] -> [0, 1]") == []
    assert _errors("TABLE f(x: F32@m) -> F32 = [0, 1][s] -> [0, 1]") == [("E0101", 6, 37)]
    assert _errors("TABLE f(x: F32@m) -> F32 = [0, 1] -> [0, 1]") == [("E0101", 6, 30)]
    # the argument's unit is checked at the call
    assert _errors("TABLE f(x: F32@s) -> F32 = [0, 1][s] -> [0, 1]") == [("E0101", 8, 11)]


def test_km_breakpoints_are_converted_to_the_declared_unit(tmp_path):
    text = (
        "MODULE t\nCOMPONENT C\n  INPUT x: F32@m\n  OUTPUT y: F32 = 0\n"
        "  TABLE f(x: F32@m) -> F32 = [0, 0.5][km] -> [0, 1]\n"
        "  LOOP l PERIOD 1[s]\n    y = f(x)\n  END\nEND\n"
    )
    for e in runs(text, "C", tmp_path):
        e["x"] = 250.0
        e.step()
        assert e["y"] == 0.5, e.engine


def test_a_table_gives_the_bounds_proof_its_range():
    """I32() of a TABLE whose values lie in 0..7 indexes a POOL of 8 in @EMBEDDED code; one whose
    values reach 8 does not (E0304)."""
    template = (
        "@EMBEDDED\nMODULE t\nCOMPONENT C\n  INPUT x: F32\n  OUTPUT y: F32 = 0\n"
        "  STATE buf: POOL<F32, 8> = 1\n"
        "  TABLE slot(x: F32) -> F32 = [0, 1, 2] -> [0, {top}, 3]\n"
        "  LOOP l PERIOD 1[s]\n    y = buf[I32(slot(x))]\n  END\nEND\n"
    )
    ok = compile_source(template.format(top="7.0").encode(), "t.aero")
    assert ok.ok, [d.message for d in ok.diagnostics.items]
    bad = compile_source(template.format(top="8.0").encode(), "t.aero")
    assert [(d.code, d.span.line) for d in bad.diagnostics.items] == [("E0304", 9)]
