"""Bugs found by the robustness work (random programs, mutation, front-end fuzzing), each pinned
by the smallest input found. A test marked xfail(strict=True) is a bug still open: it fails
today, and once the owner fixes the bug it passes, which strict mode turns into a failure so the
marker is removed. Shrunk fuzz programs saved under regressions/ are run by test_saved_programs.
"""

import subprocess
import sys
from pathlib import Path

import pytest

from aerolang.compiler import compile_source
from aerolang.fuzz.differential import run_program

HERE = Path(__file__).resolve().parent
# A hang guard, not a speed test: generous enough for a loaded 2-core machine. The speed goal (any
# 1 MB input answered in 5 s) is measured by `make bench` (aerolang/bench/bench_compiler.py).
HANG_GUARD = 120.0  # seconds


def check(tmp_path: Path, data: bytes | str, timeout: float = HANG_GUARD) -> tuple[int | None, str]:
    """`aerolangc check` in a fresh process: (exit status or None on timeout, output)."""
    path = tmp_path / "input.aero"
    path.write_bytes(data.encode() if isinstance(data, str) else data)
    try:
        done = subprocess.run(
            [sys.executable, "-m", "aerolang.cli", "check", str(path)],
            capture_output=True,
            text=True,
            timeout=timeout,
        )
    except subprocess.TimeoutExpired:
        return None, ""
    return done.returncode, done.stdout + done.stderr


def errors(text: str) -> list[tuple[int, str]]:
    result = compile_source(text.encode(), "t.aero")
    return [(d.span.line, d.code) for d in result.diagnostics.sorted() if d.severity == "error"]


def loop(body: str, fields: str = "") -> str:
    return f"MODULE t\nCOMPONENT C\n{fields}  LOOP l PERIOD 10[ms]\n{body}  END\nEND\n"


# --- Python backend (backends/python) -----------------------------------------------------------------

DISCARDED_CALL = """MODULE t
COMPONENT Main
  INPUT go: BOOL
  OUTPUT hits: I32 = 0
  PROC touch() -> I32
    hits = hits + 1
    RETURN hits
  END
  LOOP l PERIOD 10[ms]
    touch()
    IF go
    END
  END
END
"""


def test_python_keeps_a_discarded_proc_call_before_an_if():
    """Found by the differential runner (seed 11): the Python backend dropped the call, so step_l() was
    only `if self.go: pass` and hits stayed 0. Fixed in the Python backend during this session."""
    outcome = run_program(DISCARDED_CALL, seed=1, steps=3, engines=("py",))
    assert outcome.engines == ("py",)
    assert not outcome.mismatches, [m.describe() for m in outcome.mismatches]


def step_once(source: str, engine: str, tmp_path: Path, inputs: dict) -> dict:
    """Fields of a fresh instance of C after one step with `inputs`, in one engine."""
    from aerolang.fuzz.differential import InterpreterEngine, c_engine, python_engine

    module = compile_source(source.encode(), "t.aero", "c").module
    runner = (
        InterpreterEngine(module)
        if engine == "interpreter"
        else python_engine(module, tmp_path)
        if engine == "py"
        else c_engine(module, engine[1:], tmp_path / "c")
    )
    obj = runner.new("C")
    for name, value in inputs.items():
        runner.write(obj, name, value)
    runner.step(obj)
    return {f.name: runner.read(obj, (f.name,)) for f in module.components[0].fields}


COMPARE_BOOLS = loop(
    "    o = (a >= b) != FALSE\n    p = (a < b) == (b < a)\n",
    "  INPUT a: I32\n  INPUT b: I32\n  OUTPUT o: BOOL = FALSE\n  OUTPUT p: BOOL = TRUE\n",
)


@pytest.mark.parametrize("engine", ["interpreter", "py", "c-O0"])
def test_comparing_comparison_results(tmp_path, engine):
    """Found by the differential runner (seeds 55, 59): the Python backend emitted
    `self.o = self.a >= self.b != False`, a Python chained comparison ((a >= b) and (b != False)).
    Fixed in the Python backend during this session."""
    assert step_once(COMPARE_BOOLS, engine, tmp_path, {"a": 1, "b": 0})["o"] is True
    assert step_once(COMPARE_BOOLS, engine, tmp_path, {"a": 0, "b": 0})["p"] is True


def test_c_keeps_a_discarded_proc_call_before_an_if():
    outcome = run_program(DISCARDED_CALL, seed=1, steps=3, engines=("c-O0",))
    assert outcome.engines == ("c-O0",)
    assert not outcome.mismatches, [m.describe() for m in outcome.mismatches]


def nested(kind: str, depth: int) -> str:
    opener = {"FOR": "FOR i{k} IN 0..1", "IF": "IF o >= 0.0"}[kind]
    body = (
        "".join(f"    {opener.format(k=k)}\n" for k in range(depth))
        + "    o = o + 1.0\n"
        + "    END\n" * depth
    )
    return loop(body, "  OUTPUT o: F64 = 0\n")


def test_python_runs_20_nested_for_loops():
    outcome = run_program(nested("FOR", 20), seed=1, steps=2, engines=("py", "c-O0"))
    assert outcome.engines == ("py", "c-O0")
    assert not outcome.mismatches, [m.describe() for m in outcome.mismatches]


def test_more_nested_loops_than_cpython_compiles_is_a_diagnostic():
    """CPython refuses more than 20 statically nested loops: E0400 for --target py, fine in C."""
    source = nested("FOR", 25).encode()
    (d,) = compile_source(source, "t.aero", "py").diagnostics.items
    assert d.code == "E0400" and "nest loops 21 deep" in d.message
    assert compile_source(source, "t.aero", "c").ok


def test_python_nesting_limit_is_a_diagnostic(tmp_path):
    path = tmp_path / "deep.aero"
    path.write_text(nested("IF", 120))
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "aerolang.cli",
            str(path),
            "--target",
            "py",
            "-o",
            str(tmp_path / "o"),
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 1 and "error[E" in done.stderr, done.stderr


# --- the compiler never shows an internal error or hangs (frontend/, ir/) --------------------------------


@pytest.mark.parametrize("value", ["floor(1.0 / 0.0)", "floor(sqrt(-1.0))"])
def test_constant_floor_of_inf_and_nan(tmp_path, value):
    code, out = check(tmp_path, f"MODULE t\nCONST X: F32 = {value}\n")
    assert code == 0, out


@pytest.mark.parametrize("literal", ["9" * 5000, "1." + "9" * 5000, "1e" + "9" * 5000])
def test_very_long_number_literals(tmp_path, literal):
    code, out = check(tmp_path, f"MODULE t\nCONST X: F64 = {literal}\n")
    assert code in (0, 1) and "internal compiler error" not in out, out
    assert code == 0 or "error[E" in out


def test_very_long_unit_exponent(tmp_path):
    code, out = check(tmp_path, "MODULE t\nCONST X: F64 = 1.0[m^(1/" + "9" * 5000 + ")]\n")
    assert code == 1 and "error[E" in out, out


@pytest.mark.parametrize(
    "program", ["MODULE t\nUNIT u = 1e-99999999 * m\nCONST X: F64 = 1e99999999\n"]
)
def test_huge_decimal_exponents_answer_quickly(tmp_path, program):
    code, out = check(tmp_path, program)
    assert code in (0, 1), "no answer within the time limit" if code is None else out


@pytest.mark.parametrize("program", [loop("    o = o ^ 1000000\n", "  OUTPUT o: F64 = 0\n")])
def test_large_integer_powers_are_bounded(tmp_path, program):
    code, out = check(tmp_path, program)
    assert code in (0, 1), "no answer within the time limit" if code is None else out


def test_one_megabyte_program_is_checked(tmp_path):
    """Was 48 s: Lark's parse tree with propagated positions, then a transformer over it, and the
    cycle collector rescanning the growing heap (docs/compiler.md has today's figure)."""
    from aerolang.fuzz.frontend import big_input

    code, out = check(tmp_path, big_input(1 << 20))
    assert code == 0, "no answer within the hang guard" if code is None else out


def test_a_million_newlines_cost_no_memory_per_line():
    """The newline terminal was a repeated group; the regex engine kept a backtracking record per
    repetition (330 MB for 1 MB of blank lines)."""
    import tracemalloc

    tracemalloc.start()
    try:
        result = compile_source(b"MODULE m\n" + b"\n" * (1 << 20), "t.aero")
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert result.ok and peak < 64 << 20, f"{peak >> 20} MB"


def test_a_conversion_on_its_own_line_is_an_error():
    """Found by `make fuzz` (a mutated program): an internal compiler error, exit 3."""
    assert errors(loop("    F64(x)\n", "  INPUT x: F32\n")) == [(5, "E0203")]


def test_indices_of_a_state_in_a_long_body_are_checked_in_bounded_time(tmp_path):
    """Was quadratic (1 MB: 337 s): every `buf[clamp(k - 1, 0, 63)]` bounded the STATE `k` again
    by joining all of its assignments. 256 KB took about 20 s."""
    chunk = (
        "    FOR i IN 0..64\n      p[i] = p[(i + 1) % 64] * 0.5 + x\n    END\n"
        "    k = (k + 1) % 64\n    y = p[k] + p[clamp(k - 1, 0, 63)]\n"
    )
    head = (
        "@EMBEDDED\nMODULE q\nCOMPONENT C\n  INPUT x: F32@m\n  STATE p: POOL<F32@m, 64>\n  STATE k: I32 = 0\n"
        "  OUTPUT y: F32@m = 0\n  LOOP l PERIOD 10[ms]\n"
    )
    code, out = check(tmp_path, head + chunk * ((256 << 10) // len(chunk)) + "  END\nEND\n")
    assert code == 0, "no answer within the hang guard" if code is None else out


def test_a_long_flat_sum_is_refused_at_once(tmp_path):
    """Was refused only after the whole parse tree was built (13 s for 170,000 terms)."""
    code, out = check(tmp_path, "MODULE m\nCONST A: F32 = " + " + ".join(["1.0"] * 170_000) + "\n")
    assert code == 1 and "E0002" in out


def test_one_megabyte_of_comments_or_bytes_is_answered(tmp_path):
    import random

    rng = random.Random(7)
    for data in (
        b"MODULE t\n" + (b"# " + b"x" * 98 + b"\n") * 10500,
        bytes(rng.randrange(256) for _ in range(1 << 20)),
    ):
        code, out = check(tmp_path, data)
        assert code in (0, 1), "no answer within the hang guard" if code is None else out


def test_rate_ratio_beyond_the_tick_counter_is_rejected(tmp_path):
    program = "MODULE t\nCOMPONENT C\n  LOOP l PERIOD 1e-30[s]\n  END\n  LOOP k PERIOD 1e30[s]\n  END\nEND\n"
    assert any(code == "E0302" for _, code in errors(program))


# --- wrong or missing diagnostics (ir/) ------------------------------------------------------------------


@pytest.mark.parametrize("literal", ["2147483648", "4294967296 + 1"])
def test_i32_literal_out_of_range_is_an_error(literal):
    assert errors(f"MODULE t\nCONST X: I32 = {literal}\n"), "accepted"


def test_pool_size_beyond_i32_is_an_error():
    program = "MODULE t\nCOMPONENT C\n  STATE p: POOL<F32, 100000000000000>\nEND\n"
    assert "E0304" in [code for _, code in errors(program)]


def test_abs_of_an_integer_literal_is_i32():
    assert (
        errors(loop("    LET k: I32 = abs(3)\n    n = abs(-7) % 4\n", "  OUTPUT n: I32 = 0\n"))
        == []
    )


def test_generic_proc_infers_units_from_literal_arguments():
    program = """MODULE t
COMPONENT C
  OUTPUT y: F64@m = 0
  PROC sat<u>(a: F64@u, b: F64@u) -> F64@u
    RETURN clamp(a, -b, b)
  END
  LOOP l PERIOD 1[s]
    y = sat(1.5[m], 2.0[m])
  END
END
"""
    assert errors(program) == []


def test_float_of_an_integer_literal_expression():
    assert errors(loop("    x = F64(10 % 3)\n", "  OUTPUT x: F64 = 0\n")) == []


def test_literal_precision_follows_the_other_operand_through_a_call():
    assert (
        errors(loop("    b = sqrt(4.0) < y\n", "  INPUT y: F64\n  OUTPUT b: BOOL = FALSE\n")) == []
    )


# --- shrunk programs saved by the fuzzer ----------------------------------------------------------------

SAVED = sorted((HERE / "regressions").glob("*.aero"))


@pytest.mark.parametrize("path", SAVED, ids=[p.stem for p in SAVED])
def test_saved_programs(path):
    """Each saved program compiles and gives identical results in every engine. One whose bug is still
    open says so on its first line (`# xfail: reason`): it must still fail (strict), so the line is
    removed when the bug is fixed."""
    text = path.read_text(encoding="utf-8")
    outcome = run_program(text, seed=0, steps=40, engines=("py", "c-O0", "c-O2"), path=path.name)
    assert outcome.compiled, outcome.rejected
    problems = [m.describe() for m in outcome.mismatches]
    if text.startswith("# xfail:"):
        if not problems:
            pytest.fail(f"{path.name} passes now: remove its `# xfail:` line")
        pytest.xfail(text.splitlines()[0][len("# xfail:") :].strip())
    assert not problems, problems


def test_a_unit_variable_under_a_cube_is_solved_exactly():
    """Found by mypy: u^3 = m^3 was solved with the float exponent 1/3, giving
    u = m^(18014398509481983/18014398509481984) and two false E0101 errors."""
    program = (
        "MODULE q\nCOMPONENT C\n  INPUT x: F64@m^3\n  INPUT w: F64@m\n  OUTPUT y: F64@m = 0\n"
        "  PROC pick<u>(v: F64@u^3, s: F64@u) -> F64@u\n    RETURN s\n  END\n"
        "  LOOP l PERIOD 10[ms]\n    y = pick(x, w)\n  END\nEND\n"
    )
    assert errors(program) == []


def test_embedded_for_bound_of_an_undefined_pool_is_one_diagnostic(tmp_path):
    """Found by the front-end fuzzer: `len(buf)` of an undeclared POOL as a FOR bound in @EMBEDDED
    code stopped the embedded check's constant evaluation with an internal error (exit 3)."""
    code, out = check(
        tmp_path,
        "@EMBEDDED\nMODULE m\nCOMPONENT C\n  OUTPUT y: F32 = 0\n  LOOP l PERIOD 1[s]\n"
        "    FOR i IN 0..len(buf)\n      y = 1.0\n    END\n  END\nEND\n",
    )
    assert code == 1 and "error[E0200]: undefined name 'buf'" in out
    assert "internal compiler error" not in out and "E0303" not in out
