"""The pass registry (ir/passes/pipeline.py): declared order, the verifier after every pass on every
example and test program, `--verify-each` and `--dump-ir-after`; the backend registry."""

import subprocess
import sys
from pathlib import Path

import pytest
from aerolang.ir import nodes
from aerolang.ir.passes import pipeline

from aerolang import backends
from aerolang.compiler import compile_source, verify_each

ROOT = Path(__file__).resolve().parents[2]
PROGRAMS = sorted(
    [*(ROOT / "examples").glob("*.aero"), *(ROOT / "tests" / "programs").rglob("*.aero")]
)


def test_each_pass_needs_only_what_is_provided_before_it():
    provided = {pipeline.TYPED_IR}
    for p in pipeline.PASSES:
        assert p.needs <= provided, p.name
        provided |= p.provides
    assert pipeline.NAMES[0] == pipeline.LOWERING
    assert len(set(pipeline.NAMES)) == len(pipeline.NAMES)


@pytest.mark.parametrize("path", PROGRAMS, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_the_verifier_holds_after_every_pass(path):
    seen: list[str] = []

    def observe(name, module, provided, error_free):
        verify_each(name, module, provided, error_free)
        seen.append(name)

    result = compile_source(path.read_bytes(), str(path), None, observe)
    assert result.ok, [(d.code, d.message) for d in result.diagnostics.items]
    assert seen == list(pipeline.NAMES)


MULTIRATE = b"""MODULE m
COMPONENT C
  OUTPUT n: I32 = 0
  LOOP slow PERIOD 30[ms]
    n = n + 1
  END
  LOOP fast PERIOD 10[ms]
    n = n + 2
  END
END
"""


def test_rates_is_the_pass_that_schedules():
    after: dict[str, nodes.Module] = {}
    compile_source(MULTIRATE, "m.aero", None, lambda n, m, p, ok: after.setdefault(n, m))
    (lowered,) = after["lower"].components
    assert [(loop.name, loop.every) for loop in lowered.loops] == [("slow", 0), ("fast", 0)]
    assert lowered.base_tick_seconds is None
    (scheduled,) = after["rates"].components
    assert [(loop.name, loop.every) for loop in scheduled.loops] == [("fast", 1), ("slow", 3)]
    assert scheduled.base_tick_seconds == pytest.approx(0.01)


def aerolangc(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "aerolang.cli", *args], cwd=cwd, capture_output=True, text=True
    )


def test_dump_ir_after_a_pass_and_verify_each(tmp_path):
    (tmp_path / "m.aero").write_bytes(MULTIRATE)
    lowered = aerolangc("m.aero", "--dump-ir-after", "lower", "--verify-each", cwd=tmp_path)
    assert lowered.returncode == 0, lowered.stderr
    assert "loop slow period 30:F32@0.001*s every 0" in lowered.stdout
    scheduled = aerolangc("check", "m.aero", "--dump-ir-after", "rates", cwd=tmp_path)
    assert scheduled.returncode == 0, scheduled.stderr
    assert "loop fast period 10:F32@0.001*s every 1" in scheduled.stdout
    assert "loop slow period 30:F32@0.001*s every 3" in scheduled.stdout
    unknown = aerolangc("check", "m.aero", "--dump-ir-after", "nonsense", cwd=tmp_path)
    assert unknown.returncode == 2 and "invalid choice" in unknown.stderr


def test_backends_are_registered_behind_one_contract(tmp_path):
    assert {"py", "c", "fmu"} <= set(backends.names())
    for name in backends.names():
        b = backends.backend(name)
        assert b.name == name and b.description
        assert callable(b.check) and callable(b.emit)
    with pytest.raises(ValueError, match="unknown target"):
        backends.backend("cobol")


def test_a_new_backend_plugs_into_the_registry(tmp_path):
    class Listing:
        name = "listing"
        description = "the names of the components"

        def check(self, module, diags):
            pass

        def emit(self, module, out_dir, options):
            path = out_dir / f"{module.name}.txt"
            path.write_text("\n".join(c.name for c in module.components) + "\n")
            return [path]

    backends.register("listing", Listing)
    try:
        module = compile_source(MULTIRATE, "m.aero").module
        (path,) = backends.generate(module, "listing", tmp_path)
        assert path.read_text() == "C\n"
    finally:
        backends.unregister("listing")
    assert "listing" not in backends.names()


def test_each_backend_declares_its_own_limits():
    deep = "MODULE m\nCOMPONENT C\n  OUTPUT y: I32 = 0\n  LOOP l PERIOD 1[s]\n"
    deep += "".join("  " * k + f"    IF y > {k}\n" for k in range(100))
    deep += "".join("  " * k + "    END\n" for k in reversed(range(100)))
    deep += "  END\nEND\n"
    codes = {
        target: {d.code for d in compile_source(deep.encode(), "m.aero", target).diagnostics.items}
        for target in (None, "py", "c")
    }
    assert codes == {None: set(), "py": {"E0400"}, "c": set()}
    listing = b"MODULE m\nCOMPONENT C\n  STATE xs: LIST<F32>\nEND\n"
    assert {d.code for d in compile_source(listing, "m.aero", "c").diagnostics.items} == {"E0400"}
    assert compile_source(listing, "m.aero", "py").ok
