"""Helpers of the C backend tests: the programs, compiling them with the real compiler, the
strict gcc flags of the issue, and the builds of the back-to-back harness (host and Cortex-M)."""

import itertools
import subprocess
from functools import cache
from pathlib import Path

from aerolang.backends.c import emit
from aerolang.backends.python.emit import emit_module as emit_python
from aerolang.ir import nodes

from aerolang.compiler import compile_source
from aerolang.toolchain import cortexm, generated, harness

ROOT = Path(__file__).resolve().parents[3]
GOLDEN = Path(__file__).resolve().parent / "golden"
EXAMPLES = sorted((ROOT / "examples").glob("*.aero"))
C_PROGRAMS = sorted((ROOT / "tests" / "programs" / "c").glob("*.aero"))
# the Python backend's behaviour programs, except those using LIST (E0400 in C)
PY_PROGRAMS = sorted(
    p for p in (ROOT / "tests" / "programs" / "py").glob("*.aero") if "LIST<" not in p.read_text()
)
ALL_PROGRAMS = EXAMPLES + C_PROGRAMS + PY_PROGRAMS
# faults.aero indexes out of range on purpose (test_c_loader.py checks both backends there)
B2B_PROGRAMS = [p for p in ALL_PROGRAMS if p.name != "faults.aero"]

STRICT = (
    "-std=c99",
    "-O2",
    "-Wall",
    "-Wextra",
    "-Wpedantic",
    "-Wconversion",
    "-Wdouble-promotion",
    "-Wshadow",
    "-Wcast-qual",
    "-Wmissing-prototypes",
    "-Wstrict-prototypes",
    "-Wundef",
    "-Werror",
    "-ffp-contract=off",
)
ARCH = {"host": ()} | {cpu: t.arch_flags for cpu, t in cortexm.TARGETS.items()}
HARNESS_STEPS = 10_000
_unique = itertools.count()


def program_id(path: Path) -> str:
    return f"{path.parent.name}/{path.stem}"


@cache
def compile_c(path: Path) -> nodes.Module:
    relative = path.relative_to(ROOT).as_posix()
    result = compile_source(path.read_bytes(), relative, "c")
    assert result.ok, [d.message for d in result.diagnostics.sorted()]
    return result.module


def generate(path: Path, out_dir: Path) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    return emit.emit_module(compile_c(path), out_dir)


def gcc(
    compiler: str, arch: str, args: list, cwd: Path | None = None
) -> subprocess.CompletedProcess:
    cmd = [compiler, *ARCH[arch], *args]
    return subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)


def python_exact(path: Path, out_dir: Path):
    """The program compiled by the Python backend with --exact, imported fresh."""
    relative = path.relative_to(ROOT).as_posix()
    result = compile_source(path.read_bytes(), relative, "py")
    assert result.ok
    out_dir.mkdir(parents=True, exist_ok=True)
    (written,) = emit_python(result.module, out_dir, exact=True)
    name = f"aero_c_b2b_{path.stem}_{next(_unique)}"
    return generated.import_file(written, name)


def python_object(loaded, module: nodes.Module, subject: harness.Subject):
    """The subject's object in a loaded module (Python backend or cffi): fresh, or the INSTANCE."""
    from aerolang.backends.python.emit import ModuleEmitter

    py = ModuleEmitter(module, exact=True)
    if subject.instance is not None:
        return getattr(loaded, py.module_scope[subject.instance])
    comp = next(c for c in module.components if c.name == subject.component)
    members = py.names[comp.name]
    params = {members[f.name]: 0 for f in comp.fields if f.kind == "PARAM" and f.init is None}
    return getattr(loaded, py.module_scope[subject.component])(**params)


def harness_sources(
    path: Path, work: Path, steps: int = HARNESS_STEPS
) -> tuple[list[Path], list[harness.Subject]]:
    """Generated files plus the harness main for `path`: (C sources, subjects)."""
    module = compile_c(path)
    generate(path, work)
    chosen = harness.subjects(module)
    main = work / "harness_main.c"
    main.write_text(harness.harness_main(module, chosen, steps))
    return [work / f"{module.name}.c", work / "aero_math.c", main], chosen


def run_host_harness(sources: list[Path], work: Path) -> str:
    """The harness built natively with the strict flags (and a stdio stand-in for semihosting)."""
    shim = work / "host_semihost.c"
    shim.write_text(harness.HOST_SEMIHOST)
    exe = work / "harness_host"
    flags = [f for f in STRICT if f not in ("-Wmissing-prototypes",)]
    done = gcc(
        "gcc",
        "host",
        [
            *flags,
            f"-I{work}",
            f"-I{cortexm.ARM_DIR}",
            *map(str, sources),
            str(shim),
            "-lm",
            "-o",
            str(exe),
        ],
    )
    assert done.returncode == 0, done.stderr
    run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    return run.stdout


def run_cortexm_harness(sources: list[Path], work: Path, cpu: str) -> str:
    elf = cortexm.build_elf(sources, [work], work / cpu, cpu=cpu, opt="-O2", name="harness")
    rc, output = cortexm.run_qemu(elf, timeout_s=120)
    assert rc == 0, output[-2000:]
    return output
