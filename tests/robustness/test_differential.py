"""Random well-typed programs in every engine: the reference interpreter, the Python backend under
--exact and the C backend at -O0 and -O2 (through cffi) must agree bit for bit on every field after
every step. Short runs here; `make fuzz` runs the long campaign."""

from aerolang.ir.types import F32, I32

from aerolang.fuzz.differential import run_program, same_value
from aerolang.fuzz.generate import generate


def _failures(seeds, engines, steps=30):
    found = []
    for seed in seeds:
        outcome = run_program(generate(seed, size=0), seed, steps=steps, engines=engines)
        assert outcome.compiled, (
            f"seed {seed}: the compiler rejected a generated program:\n{outcome.rejected}"
        )
        assert not outcome.skipped, outcome.skipped
        found += [f"seed {seed}: {m.describe()}" for m in outcome.mismatches]
    return found


def test_interpreter_and_python_agree_on_random_programs():
    assert _failures(range(200), ("py",)) == []


def test_interpreter_python_and_c_agree_on_random_programs():
    assert _failures(range(500, 506), ("py", "c-O0", "c-O2")) == []


def test_comparison_is_bitwise_except_nan_payloads():
    nan, other_nan = float("nan"), -float("nan")
    assert same_value(F32, nan, other_nan)
    assert not same_value(F32, 0.0, -0.0)
    assert not same_value(F32, 1.0, nan)
    assert same_value(I32, 3, 3) and not same_value(I32, 3, 3.0)


def test_a_wrong_backend_is_caught(monkeypatch):
    """The runner is not vacuous: a backend that rounds F32 differently is reported."""
    import aerolang.backends.python.runtime as runtime

    source = "MODULE t\nCOMPONENT C\n  INPUT x: F32\n  OUTPUT y: F32 = 0\n  LOOP l PERIOD 1[s]\n    y = x * 3.0 + 0.1\n  END\nEND\n"
    assert run_program(source, 1, steps=20, engines=("py",)).mismatches == ()
    monkeypatch.setattr(runtime, "f32", lambda v: v)
    outcome = run_program(source, 1, steps=20, engines=("py",))
    assert outcome.mismatches and outcome.mismatches[0].field == "y"
