"""`--contracts check` in both backends: the generated code run, failing the same clause in Python
(ContractError naming it) and C (aero_contract_failed(id) through the integrator's handler); off by
default with no code at all; the checked C MISRA-clean."""

import importlib.util
import shutil
import subprocess
import sys

import pytest
from aerolang.backends.c.emit import emit_module as emit_c
from aerolang.backends.python.emit import emit_module as emit_py
from aerolang.backends.python.runtime import ContractError

from aerolang.compiler import compile_source
from aerolang.toolchain import misra

PROGRAM = """MODULE guarded
COMPONENT Sub
  OUTPUT z: F32 = 0
  PROC set(v: F32)
    z = v
  END
END
COMPONENT Loop
  INPUT u: F32@m
  INPUT k: I32
  OUTPUT y: F32@m = 0
  STATE buf: POOL<F32@m, 4>
  STATE j: I32 = 0
  INSTANCE sub: Sub()
  PROC half(x: F32@m) -> F32@m
    REQUIRE is_finite(x)
    ENSURE abs(RESULT) <= abs(x)
    IF x > 1000[m]
      RETURN 2.0 * x
    END
    RETURN x / 2.0
  END
  LOOP l PERIOD 10[ms]
    ASSERT k >= 0
    y = y + clamp(u - y, -0.6[m], 0.6[m])
    buf[0] = half(y)
    j = k
    sub.set(F32(k))
  END
  REQUIRE abs(u) <= 5000[m]
  ENSURE abs(y - OLD(y)) <= 0.5[m]
  INVARIANT FOR i IN 0..4: buf[i] <= 600[m]
  INVARIANT buf[j] < 1000[m]
END
"""
# (INPUTs of each step) -> the clause that fails first, or None
SCENARIOS = [
    ([(0.25, 0), (0.5, 1)], None),
    ([(0.25, -1)], "ASSERT k >= 0"),
    ([(6000.0, 0)], "REQUIRE abs(u) <= 5000[m]"),
    # j = 7 is outside the pool: the clause is false (never an access outside it)
    ([(0.25, 7)], "INVARIANT buf[j] < 1000[m]"),
    ([(float("nan"), 0)], "REQUIRE abs(u) <= 5000[m]"),  # NaN meets no comparison
    ([(0.25, 0), (1.0, 0)], "ENSURE abs(y - OLD(y)) <= 0.5[m]"),  # the step moves y by 0.6
]


def module():
    result = compile_source(PROGRAM.encode(), "guarded.aero", "c")
    assert result.ok, [d.message for d in result.diagnostics.sorted()]
    return result.module


def clause_ids() -> dict[str, int]:
    """Each clause as written -> its id, read from the IR."""
    from aerolang.ir import nodes
    from aerolang.ir.walk import instructions

    out = {}
    for comp in module().components:
        clauses = list(comp.clauses) + [c for p in comp.procs for c in p.clauses]
        for body in [p.body for p in comp.procs] + [lp.body for lp in comp.loops]:
            clauses += [i.clause for i in instructions(body) if isinstance(i, nodes.Assert)]
        for c in clauses:
            written = (
                f"FOR {c.range.var.name} IN {c.range.start}..{c.range.stop}: " if c.range else ""
            )
            out[f"{c.kind} {written}{c.text}"] = c.id
    return out


def expected(want):
    return None if want is None else clause_ids()[want]


def python_class(tmp_path, check: bool):
    (path,) = emit_py(
        module(), tmp_path / ("py_check" if check else "py_off"), exact=True, check_contracts=check
    )
    spec = importlib.util.spec_from_file_location(f"guarded_{check}_{id(tmp_path)}", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    return mod.Loop, path


def python_failure(cls, steps) -> int | None:
    obj = cls()
    try:
        for u, k in steps:
            obj.u, obj.k = u, k
            obj.step()
    except ContractError as err:
        return int(str(err).split("#")[1].split(" ")[0])
    return None


def test_python_raises_contract_error_naming_the_clause(tmp_path):
    cls, _ = python_class(tmp_path, True)
    assert [python_failure(cls, steps) for steps, _ in SCENARIOS] == [
        expected(want) for _, want in SCENARIOS
    ]
    obj = cls()
    obj.u, obj.k = 0.25, -1
    with pytest.raises(ContractError, match=r"ASSERT #3 at guarded.aero:24: k >= 0"):
        obj.step()


def test_a_proc_ensure_is_checked_at_every_return(tmp_path):
    cls, _ = python_class(tmp_path, True)
    obj = cls()
    with pytest.raises(ContractError, match=r"ENSURE #2 .*abs\(RESULT\) <= abs\(x\)"):
        obj.half(2000.0)  # the RETURN 2.0 * x breaks it
    assert obj.half(10.0) == 5.0


def test_off_by_default_no_code(tmp_path):
    _, checked = python_class(tmp_path, True)
    _, off = python_class(tmp_path, False)
    assert "ContractError" in checked.read_text()
    stripped = "\n".join(
        line
        for line in PROGRAM.split("\n")
        if not line.strip().startswith(("REQUIRE", "ENSURE", "INVARIANT", "ASSERT"))
    )
    result = compile_source(stripped.encode(), "guarded.aero")
    (plain,) = emit_py(result.module, tmp_path / "plain", exact=True)
    # the clauses stand after everything else but the ASSERT, which shifts the lines below it
    assert _without_lines(off.read_text()) == _without_lines(plain.read_text())


def _without_lines(text: str) -> list[str]:
    return [s for s in text.splitlines() if "guarded.aero:" not in s and "'line':" not in s]


HANDLER = """#include <stdio.h>
#include "guarded.h"

void aero_contract_failed(int32_t id)
{
    printf("failed %d\\n", (int)id);
    fflush(stdout);
    _exit(0);
}

int main(int argc, char **argv)
{
    guarded_Loop_t obj;
    guarded_Loop_init(&obj);
    for (int i = 1; i + 1 < argc; i += 2) {
        float u;
        int k;
        sscanf(argv[i], "%a", &u);
        sscanf(argv[i + 1], "%d", &k);
        obj.u = u;
        obj.k = (int32_t)k;
        guarded_Loop_step(&obj);
    }
    printf("passed\\n");
    return 0;
}
"""


@pytest.fixture(scope="module")
def c_program(tmp_path_factory):
    if shutil.which("gcc") is None:
        pytest.fail("gcc is missing: run `make toolchain`")
    out = tmp_path_factory.mktemp("c_check")
    emit_c(module(), out, check_contracts=True)
    (out / "main.c").write_text("#include <unistd.h>\n" + HANDLER)
    exe = out / "run"
    flags = [
        "-std=c99",
        "-O2",
        "-Wall",
        "-Wextra",
        "-Werror",
        "-ffp-contract=off",
        "-D_DEFAULT_SOURCE",
    ]
    subprocess.run(
        [
            "gcc",
            *flags,
            "-DAERO_CONTRACT_HANDLER",
            "-o",
            str(exe),
            "main.c",
            "guarded.c",
            "aero_math.c",
            "-lm",
        ],
        cwd=out,
        check=True,
        capture_output=True,
        text=True,
    )
    return out, exe


def test_c_calls_the_handler_with_the_same_clause_id(c_program):
    _, exe = c_program
    for steps, want in SCENARIOS:
        args = [a for u, k in steps for a in (float(u).hex() if u == u else "nan", str(k))]
        out = subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=60).stdout
        assert out.strip() == ("passed" if want is None else f"failed {expected(want)}"), (
            steps,
            out,
        )


def test_checked_c_is_misra_clean(c_program, tmp_path):
    out, _ = c_program
    assert misra.check([out / "guarded.c"], [out], tmp_path / "work") == []


def test_checked_c_compiles_with_the_default_handler(c_program, tmp_path):
    out, _ = c_program
    subprocess.run(
        [
            "gcc",
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-c",
            "guarded.c",
            "-o",
            str(tmp_path / "g.o"),
        ],
        cwd=out,
        check=True,
    )
