"""Constants mean the same in every engine: a CONST, the same expression folded inside a LOOP, the
IR text, the reference interpreter, the generated Python (both modes) and the generated C.

The I32 cases are the edges of wrap-around (section 4: I32 arithmetic wraps modulo 2^32 in every
backend, constants included); issue 13 found `abs(-2147483647 - 1)` read as 2147483648 in a CONST
while the LOOP gave AERO_I32_MIN.
"""

import math
import subprocess
import sys
from pathlib import Path

import pytest
from aerolang.ir.printer import print_module
from aerolang.ir.verify import verify_module

from aerolang.compiler import compile_source
from aerolang.fuzz.differential import InterpreterEngine, c_engine, python_engine

I32_MIN = -(2**31)
I32_CASES = [
    ("abs(-2147483647 - 1)", I32_MIN),
    ("-(-2147483647 - 1)", I32_MIN),
    ("(-2147483647 - 1) / -1", I32_MIN),
    ("2147483647 + 1", I32_MIN),
    ("-2147483647 - 2", 2**31 - 1),
    ("65536 * 65536", 0),
    ("65535 * 65537", -1),
    ("-7 % 3", 2),
    ("7 % -3", -2),
    ("-7 / 2", -4),
    ("7 / 0", 0),
    ("7 % 0", 0),
    ("I32(3.0e9)", 2**31 - 1),
    ("I32(-3.0e9)", I32_MIN),
    ("I32(-2.9)", -2),
    ("abs(min(-2147483647 - 1, 0))", I32_MIN),
    ("clamp(2147483647 + 1, -5, 5)", -5),
]
FLOAT_CASES = [
    # (expression, type, exact CONST value rounded once, the LOOP's value rounded per operation)
    ("0.1 + 0.2", "F64", 0.3, 0.1 + 0.2),
    ("1.0 / 0.0", "F64", float("inf"), float("inf")),
    ("abs(-2.5)", "F32", 2.5, 2.5),
    ("sqrt(2.25)", "F64", 1.5, 1.5),
]


def program(cases: list[tuple[str, str]]) -> str:
    consts = "".join(f"CONST K{k}: {t} = {e}\n" for k, (e, t) in enumerate(cases))
    fields = "".join(
        f"  OUTPUT c{k}: {t} = 0\n  OUTPUT l{k}: {t} = 0\n" for k, (_, t) in enumerate(cases)
    )
    body = "".join(f"    c{k} = K{k}\n    l{k} = {e}\n" for k, (e, _) in enumerate(cases))
    return f"MODULE k\n{consts}COMPONENT C\n{fields}  LOOP l PERIOD 10[ms]\n{body}  END\nEND\n"


def engines(source: str, tmp_path: Path):
    result = compile_source(source.encode(), "k.aero", "c")
    assert result.ok, [(d.code, d.message) for d in result.diagnostics.items]
    module = result.module
    verify_module(module)
    yield module, InterpreterEngine(module)
    yield module, python_engine(module, tmp_path / "exact")
    yield module, c_engine(module, "-O2", tmp_path / "c")


def after_one_step(engine) -> object:
    obj = engine.new("C")
    engine.step(obj)
    return obj


def test_i32_constants_wrap_in_every_engine(tmp_path):
    source = program([(e, "I32") for e, _ in I32_CASES])
    ir = print_module(compile_source(source.encode(), "k.aero").module)
    for k, (_, expected) in enumerate(I32_CASES):
        assert f"const @K{k}: I32 = {expected}\n" in ir
    for _, engine in engines(source, tmp_path):
        obj = after_one_step(engine)
        for k, (text, expected) in enumerate(I32_CASES):
            const, folded = engine.read(obj, (f"c{k}",)), engine.read(obj, (f"l{k}",))
            assert (const, folded) == (expected, expected), (engine.name, text)


def test_float_constants_round_once_in_every_engine(tmp_path):
    source = program([(e, t) for e, t, _, _ in FLOAT_CASES])
    for _, engine in engines(source, tmp_path):
        obj = after_one_step(engine)
        for k, (text, _, const_value, loop_value) in enumerate(FLOAT_CASES):
            assert engine.read(obj, (f"c{k}",)) == const_value, (engine.name, text)
            assert engine.read(obj, (f"l{k}",)) == loop_value, (engine.name, text)


def test_generated_c_spells_the_minimum_with_the_runtime_macro(tmp_path):
    from aerolang.backends import generate

    source = program([("abs(-2147483647 - 1)", "I32")])
    generate(compile_source(source.encode(), "k.aero").module, "c", tmp_path)
    text = (tmp_path / "k.c").read_text() + (tmp_path / "k.h").read_text()
    assert "2147483648" not in text
    assert "AERO_I32_MIN" in text


@pytest.mark.parametrize("text", ["2147483647 + 1", "abs(-2147483647 - 1)"])
def test_python_module_constant_is_in_range(tmp_path, text):
    from aerolang.backends import generate

    module = compile_source(f"MODULE k\nCONST X: I32 = {text}\n".encode(), "k.aero").module
    (py_file,) = generate(module, "py", tmp_path)
    assert "X = -2147483648" in py_file.read_text()


# --- bounded exact arithmetic (issue 12, finding 7) ----------------------------------------------
HANG_GUARD = 120  # seconds: each of these took minutes or gigabytes before; now well under one


def check_in_fresh_process(tmp_path: Path, source: str) -> subprocess.CompletedProcess:
    path = tmp_path / "big.aero"
    path.write_text(source)
    return subprocess.run(
        [sys.executable, "-m", "aerolang.cli", path.name, "--emit", "ir"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=HANG_GUARD,
    )


@pytest.mark.parametrize(
    "const",
    [
        "CONST X: F64 = 1.0000001 ^ 100000000",
        "CONST X: F64 = 2.0 ^ 2147483647",
        "CONST X: F64 = (1.0[ft^300] TO m^300) / 1.0[m^300]",
        "CONST X: I32 = 3 ^ 2147483647",
    ],
)
def test_huge_constants_are_evaluated_in_bounded_time_and_memory(tmp_path, const):
    done = check_in_fresh_process(tmp_path, f"MODULE m\n{const}\n")
    assert done.returncode == 0, done.stderr
    assert "const @X" in done.stdout


@pytest.mark.parametrize(
    "const",
    [
        "CONST X: F64@m^1000000 = 1.0[ft^1000000] TO m^1000000",
        "UNIT big = 1e300*m\nCONST X: F64@m^1000 = 1.0[big^1000] TO m^1000",
    ],
)
def test_unit_scales_beyond_the_documented_range_are_refused_at_once(tmp_path, const):
    done = check_in_fresh_process(tmp_path, f"MODULE m\n{const}\n")
    assert done.returncode == 1
    assert "error[E0107]" in done.stderr


def const_value(source: str):
    result = compile_source(source.encode(), "m.aero")
    assert result.ok, [(d.code, d.message) for d in result.diagnostics.items]
    verify_module(result.module)
    return result.module.consts[-1].value.value


@pytest.mark.parametrize(
    ("expression", "exponent"),
    [("1.0000001", 100000000), ("1.1", 7000), ("(1.0 / 3.0)", 600), ("0.999", 1000000)],
)
def test_constants_past_the_exact_size_are_still_correctly_rounded(expression, exponent):
    mpmath = pytest.importorskip("mpmath")
    with mpmath.workprec(600):
        base = mpmath.mpf(1) / 3 if expression == "(1.0 / 3.0)" else mpmath.mpf(expression)
        expected = float(base**exponent)  # mpmath rounds to nearest binary64
    assert float(const_value(f"MODULE m\nCONST X: F64 = {expression} ^ {exponent}\n")) == expected


def test_wide_evaluation_keeps_values_that_come_back_into_range():
    # each power alone is far beyond binary64; their quotient is 2, not inf / inf = NaN
    value = const_value("MODULE m\nCONST X: F64 = (2.0 ^ 2147483647) / (2.0 ^ 2147483646)\n")
    assert float(value) == 2.0
    assert const_value("MODULE m\nCONST X: F64 = 2.0 ^ 2147483647\n") == math.inf
    assert const_value("MODULE m\nCONST X: F64 = -(2.0 ^ 2147483647)\n") == -math.inf
    assert const_value("MODULE m\nCONST X: F32 = 0.5 ^ 2147483647\n") == 0


def test_a_unit_factor_of_thousands_of_bits_is_taken_to_100_digits():
    # ft^300 is 0.3048^300 exactly, 6,900 bits: the factor goes on as a 100-digit decimal and the
    # result is still the correctly rounded binary64 of the exact value
    mpmath = pytest.importorskip("mpmath")
    value = const_value("MODULE m\nCONST X: F64 = (1.0[ft^300] TO m^300) / 1.0[m^300]\n")
    with mpmath.workprec(600):
        expected = float(mpmath.mpf("0.3048") ** 300)
    assert float(value) == expected


@pytest.mark.parametrize(
    ("value", "type_name"),
    [(2**31, "I32"), (-(2**31) - 1, "I32"), (True, "I32"), (1, "BOOL"), (1.5, "I32")],
)
def test_the_verifier_refuses_a_constant_outside_its_type(value, type_name):
    import dataclasses

    from aerolang.ir import nodes
    from aerolang.ir.types import BOOL, I32
    from aerolang.ir.verify import VerifyError

    t = {"I32": I32, "BOOL": BOOL}[type_name]
    initial = "0" if type_name == "I32" else "FALSE"
    source = f"MODULE m\nCONST X: {type_name} = {initial}\n"
    module = compile_source(source.encode(), "m.aero").module
    (const,) = module.consts
    broken = dataclasses.replace(
        module, consts=(dataclasses.replace(const, value=nodes.Const(value, t)),)
    )
    with pytest.raises(VerifyError, match="is not a value of type"):
        verify_module(broken)
