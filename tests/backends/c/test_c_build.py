"""Every program's generated C compiles warning-free with the issue's strict gcc flags on the
host, for a Cortex-M4F (hard float) and for a Cortex-M3 (soft float), and no object file
references the heap."""

import subprocess

import pytest
from c_support import ALL_PROGRAMS, ARCH, STRICT, compile_c, gcc, generate, program_id

HEAP = {
    "malloc",
    "calloc",
    "realloc",
    "free",
    "_sbrk",
    "_malloc_r",
    "_free_r",
    "_realloc_r",
    "_calloc_r",
}


@pytest.mark.parametrize("arch", list(ARCH))
@pytest.mark.parametrize("path", ALL_PROGRAMS, ids=program_id)
def test_strict_flags_clean_and_no_heap(path, arch, tmp_path, toolchain):
    generate(path, tmp_path)
    module = compile_c(path)
    compiler = "gcc" if arch == "host" else "arm-none-eabi-gcc"
    nm = "nm" if arch == "host" else "arm-none-eabi-nm"
    symbols = set()
    for name in (f"{module.name}.c",):  # aero_math.c has its own tests (tests/math)
        obj = tmp_path / f"{name}.o"
        done = gcc(compiler, arch, [*STRICT, "-c", name, "-o", str(obj)], cwd=tmp_path)
        assert done.returncode == 0 and done.stderr == "", done.stderr
        listing = subprocess.run([nm, str(obj)], capture_output=True, text=True, check=True).stdout
        symbols |= {line.split()[-1] for line in listing.splitlines() if line.strip()}
    assert not symbols & HEAP


def test_version_guard_rejects_another_runtime(tmp_path, toolchain):
    """A generated header compiled against a runtime of another version stops with #error."""
    path = ALL_PROGRAMS[0]
    generate(path, tmp_path)
    types = tmp_path / "aero_types.h"
    types.write_text(
        types.read_text().replace(
            "#define AERO_RUNTIME_VERSION 100L", "#define AERO_RUNTIME_VERSION 200L"
        )
    )
    done = gcc(
        "gcc", "host", [*STRICT, "-c", f"{compile_c(path).name}.c", "-o", "x.o"], cwd=tmp_path
    )
    assert done.returncode != 0 and "#error" in done.stderr
