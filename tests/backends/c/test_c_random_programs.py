"""Random well-typed programs (aerolang.fuzz's generator) compile under the strict gcc flags and
pass the MISRA addon: they contain what hand-written examples rarely do (unread LETs, x == x,
constant AND/OR, comparisons of BOOLs with comparisons, sqrt() of a negative constant
expression). These seeds each found a problem once."""

import pytest
from aerolang.backends.c import emit
from c_support import STRICT, gcc

from aerolang.compiler import compile_source
from aerolang.fuzz.generate import generate
from aerolang.toolchain import misra


@pytest.mark.parametrize("embedded", [True, False], ids=["embedded", "hosted"])
@pytest.mark.parametrize("seed", [0, 7, 14, 21, 40, 45, 58])
def test_random_program_strict_and_misra_clean(seed, embedded, tmp_path, toolchain):
    result = compile_source(
        generate(seed, embedded=embedded, size=1).encode(), f"fz{seed}.aero", "c"
    )
    if not result.ok:
        pytest.fail(
            f"the generator's program {seed} does not compile: {result.diagnostics.sorted()[0].message}"
        )
    emit.emit_module(result.module, tmp_path)
    source = f"{result.module.name}.c"
    for arch in ("host", "cortex-m4"):
        done = gcc(
            "gcc" if arch == "host" else "arm-none-eabi-gcc",
            arch,
            [*STRICT, "-c", source, "-o", "x.o"],
            cwd=tmp_path,
        )
        assert done.returncode == 0 and done.stderr == "", done.stderr
    assert misra.check([tmp_path / source], [tmp_path], tmp_path / "work") == []
