"""The bounds proof's intervals (ir/passes/bounds.py) against the reference interpreter (issue 12,
finding 1): the interval of every I32 operand and result contains every value it takes, and the
two reproducers of the unsound clamp rule, run in the generated code."""

import random
from pathlib import Path

import pytest
from aerolang.backends.python.emit import ModuleEmitter, emit_module
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aerolang.compiler import compile_source
from aerolang.fuzz import intervals
from aerolang.fuzz.differential import InterpreterEngine, c_engine
from aerolang.toolchain.generated import import_file


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow], database=None
)
@given(st.randoms(use_true_random=False))
def test_every_interval_contains_every_value_the_interpreter_computes(rng):
    source = intervals.random_program(rng)
    outcome = intervals.check_program(source, rng)
    assert outcome.compiled, source
    assert outcome.violation is None, f"{outcome.violation}\n{source}"


def test_the_campaign_finds_the_old_clamp_rule():
    """The oracle can fail: the old clamp rule (`low.lo` where `hi.lo` belongs) is caught."""
    from aerolang.ir.passes import bounds

    real = bounds.IndexRanges.of_instr

    def old_clamp(self, instr, depth):
        if isinstance(instr, bounds.nodes.Call) and instr.func == "clamp":
            x, lo, hi = (self.of(a, depth) for a in instr.args)
            if lo is None or hi is None:
                return None
            if x is None:
                return bounds.Interval(lo.lo, hi.hi)
            return bounds.Interval(max(lo.lo, min(x.lo, hi.hi)), min(hi.hi, max(x.hi, lo.lo)))
        return real(self, instr, depth)

    bounds.IndexRanges.of_instr = old_clamp
    try:
        found = sum(
            intervals.check_program(
                intervals.random_program(random.Random(s)), random.Random(s)
            ).violation
            is not None
            for s in range(40)
        )
    finally:
        bounds.IndexRanges.of_instr = real
    assert found > 0


EMBEDDED_CLAMP = """@EMBEDDED
MODULE t
COMPONENT C
  INPUT k: I32
  STATE buf: POOL<F32, 8>
  OUTPUT y: F32 = 0
  LOOP l PERIOD 1[s]
    LET h = (k % {m}) - {d}
    y = buf[clamp(k, 0, h)]
    buf[clamp(k, 0, h)] = 42.0
  END
END
"""


def test_a_clamp_whose_upper_bound_may_be_negative_is_not_a_proof():
    """Was accepted: with k = 13 the C indexed buf[-5] (a heap write under ASan)."""
    result = compile_source(EMBEDDED_CLAMP.format(m=13, d=5).encode(), "t.aero", "c")
    errors = [(d.code, d.span.line) for d in result.diagnostics.items]
    assert errors == [("E0304", 9), ("E0304", 10)]
    assert "ranges over -5..7" in result.diagnostics.items[0].message


@pytest.mark.parametrize("k", [13, 2147483647, -2147483648, 3])
def test_a_provable_clamp_runs_inside_its_pool_in_c(tmp_path, k):
    """The same shape with an upper bound that is provably 0..7: C (unchecked accesses) agrees
    with the interpreter (checked ones) on every edge of k."""
    module = compile_source(EMBEDDED_CLAMP.format(m=8, d=0).encode(), "t.aero", "c").module
    assert module is not None
    ref, c = InterpreterEngine(module), c_engine(module, "-O0", tmp_path)
    a, b = ref.new("C"), c.new("C")
    for engine, obj in ((ref, a), (c, b)):
        engine.write(obj, "k", k)
        engine.step(obj)
        engine.step(obj)
    assert ref.read(a, ("y",)) == c.read(b, ("y",)) == 42.0
    assert list(ref.read(a, ("buf",))) == list(c.read(b, ("buf",)))


DROPPED_WRAP = """MODULE t
COMPONENT C
  INPUT k: I32
  OUTPUT y: I32 = 0
  LOOP l PERIOD 1[s]
    LET h = (k % 3) - 2147483647
    LET c = clamp(k, 0, h)
    y = c + c
  END
END
"""


def _python_module(module, tmp_path: Path, exact: bool):
    (path,) = emit_module(module, tmp_path / ("exact" if exact else "fast"), exact=exact)
    mod = import_file(path, f"_iv_{exact}", keep=False)
    return mod, ModuleEmitter(module, exact).module_scope["C"]


@pytest.mark.parametrize("exact", [False, True])
def test_python_keeps_the_i32_wrap_after_a_clamp(tmp_path, exact):
    """Was -4294967292 in Python (the wrap of c + c dropped on a wrong interval), 4 in C."""
    module = compile_source(DROPPED_WRAP.encode(), "t.aero", "py").module
    mod, cls = _python_module(module, tmp_path, exact)
    obj = getattr(mod, cls)()
    obj.k = 2147483647
    obj.step()
    ref = InterpreterEngine(module)
    inst = ref.new("C")
    ref.write(inst, "k", 2147483647)
    ref.step(inst)
    assert obj.y == ref.read(inst, ("y",)) == 4


def test_c_agrees_on_the_wrap_after_a_clamp(tmp_path):
    module = compile_source(DROPPED_WRAP.encode(), "t.aero", "c").module
    c = c_engine(module, "-O2", tmp_path)
    obj = c.new("C")
    c.write(obj, "k", 2147483647)
    c.step(obj)
    assert c.read(obj, ("y",)) == 4
