"""Build and run bare-metal C programs for Cortex-M under QEMU (the project's own harness).

`build_elf` compiles any set of C sources (one of them defines `int main(void)`) with the
harness in aerolang/toolchain/arm (vector table, Reset_Handler, semihosting) for a Cortex-M4F
(single-precision FPU, binary64 in software; QEMU board mps2-an386), a Cortex-M3 (soft
float, mps2-an385) or a Cortex-M7 with a double-precision FPU (mps2-an500). `run_qemu`
runs the ELF with semihosting sent to a file chardev and returns main's return value and
everything the program wrote through `semihost_write*`. `size_report` reads section sizes.

Every build uses ISO C99 with -ffp-contract=off: GNU modes let the compiler fuse a*b+c into
an FMA, which changes floating-point bits (docs/portable-math.md, notes/toolchain.md).
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

ARM_DIR = Path(__file__).resolve().parent / "arm"
HARNESS_SOURCES = (ARM_DIR / "startup.c", ARM_DIR / "semihost.c")
INSN_PLUGIN_SOURCE = ARM_DIR / "qemu_insn_count.c"
LINKER_SCRIPT = ARM_DIR / "cm.ld"

WARNINGS = (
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
)
COMMON_CFLAGS = (
    "-std=c99",
    "-ffp-contract=off",
    "-ffunction-sections",
    "-fdata-sections",
) + WARNINGS
OPT_LEVELS = ("-O0", "-O1", "-O2", "-O3", "-Os", "-Og")


@dataclass(frozen=True, slots=True)
class Target:
    cpu: str
    arch_flags: tuple[str, ...]
    machine: str  # QEMU board


TARGETS = {
    "cortex-m4": Target(
        "cortex-m4",
        ("-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16"),
        "mps2-an386",
    ),
    "cortex-m3": Target(
        "cortex-m3", ("-mcpu=cortex-m3", "-mthumb", "-mfloat-abi=soft"), "mps2-an385"
    ),
    "cortex-m7": Target(
        "cortex-m7",
        ("-mcpu=cortex-m7", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv5-d16"),
        "mps2-an500",
    ),
}
# Tag_CPU_name in a linked ELF's build attributes (the architecture after merging with the
# libraries, or the CPU for a single object), to find the board for a given ELF
_MACHINE_BY_CPU_NAME = {
    "7e-m": "mps2-an386",
    "cortex-m4": "mps2-an386",
    "7-m": "mps2-an385",
    "cortex-m3": "mps2-an385",
}


class CortexMError(RuntimeError):
    """A missing tool, a failed build or a failed emulator run, with the tool's message."""


class QemuTimeout(CortexMError):
    """The guest did not exit within the time limit; `output` holds what it wrote."""

    def __init__(self, message: str, output: str) -> None:
        super().__init__(message)
        self.output = output


@dataclass(frozen=True, slots=True)
class SectionSizes:
    path: Path
    text: int
    data: int
    bss: int


def _tool(name: str) -> str:
    found = shutil.which(name)
    if found is None:
        raise CortexMError(
            f"{name} not found on PATH; install the cross toolchain with `make toolchain`"
        )
    return found


def _run(cmd: Sequence[str], what: str) -> subprocess.CompletedProcess[str]:
    done = subprocess.run(
        list(cmd), capture_output=True, text=True, stdin=subprocess.DEVNULL, check=False
    )
    if done.returncode != 0:
        raise CortexMError(
            f"{what} failed (exit {done.returncode}):\n$ {' '.join(cmd)}\n{done.stderr.strip()}"
        )
    return done


def build_elf(
    sources: Iterable[str | Path],
    include_dirs: Iterable[str | Path],
    out_dir: str | Path,
    cpu: str = "cortex-m4",
    opt: str = "-O2",
    extra_cflags: Sequence[str] = (),
    name: str = "program",
) -> Path:
    """Compile `sources` plus the harness and link `<out_dir>/<name>.elf`; returns its path.

    Objects and `-fstack-usage` files (.su) land in `out_dir`. Links without the C library's
    startup code or stdio; libm is linked for sqrt, libgcc for soft-float helpers.
    """
    if cpu not in TARGETS:
        raise CortexMError(f"unknown cpu {cpu!r}; choose one of {', '.join(TARGETS)}")
    if opt not in OPT_LEVELS:
        raise CortexMError(
            f"unknown optimisation level {opt!r}; choose one of {', '.join(OPT_LEVELS)}"
        )
    target = TARGETS[cpu]
    user_sources = [Path(s).resolve() for s in sources]
    if not user_sources:
        raise CortexMError("build_elf needs at least one source file (one of them defining main)")
    for src in user_sources:
        if not src.is_file():
            raise CortexMError(f"source file not found: {src}")
    out = Path(out_dir).resolve()
    out.mkdir(parents=True, exist_ok=True)
    gcc = _tool("arm-none-eabi-gcc")
    includes = [f"-I{Path(d).resolve()}" for d in include_dirs] + [f"-I{ARM_DIR}"]
    cflags = [*target.arch_flags, opt, *COMMON_CFLAGS, "-fstack-usage", *extra_cflags, *includes]
    objects = []
    for index, src in enumerate([*HARNESS_SOURCES, *user_sources]):
        obj = out / f"{index:02d}_{src.stem}.o"
        _run([gcc, *cflags, "-c", str(src), "-o", str(obj)], f"compiling {src.name} for {cpu}")
        objects.append(obj)
    elf = out / f"{name}.elf"
    _run(
        [
            gcc,
            *target.arch_flags,
            "-nostartfiles",
            "-T",
            str(LINKER_SCRIPT),
            "-Wl,--gc-sections",
            *map(str, objects),
            "-lm",
            "-lc",
            "-lgcc",
            "-o",
            str(elf),
        ],
        f"linking {elf.name}",
    )
    return elf


def machine_for(elf: str | Path) -> str:
    """QEMU board for an ELF built by build_elf, from its build attributes (Tag_CPU_name; an
    FPv5 double-precision FPU tells the Cortex-M7 from the M4F, both architecture v7E-M)."""
    attrs = _run(
        [_tool("arm-none-eabi-readelf"), "-A", str(elf)], f"reading attributes of {elf}"
    ).stdout
    if "Tag_FP_arch: FPv5" in attrs:
        return TARGETS["cortex-m7"].machine
    for line in attrs.splitlines():
        if "Tag_CPU_name" in line:
            cpu_name = line.split(":", 1)[1].strip().strip('"').lower()
            if cpu_name in _MACHINE_BY_CPU_NAME:
                return _MACHINE_BY_CPU_NAME[cpu_name]
            raise CortexMError(f"{elf}: no QEMU board known for CPU {cpu_name!r}")
    raise CortexMError(f"{elf}: no Tag_CPU_name attribute; was it built by build_elf?")


def run_qemu(
    elf: str | Path, timeout_s: float = 30.0, machine: str | None = None, plugin: str | None = None
) -> tuple[int, str]:
    """Run `elf` under qemu-system-arm; returns (exit status = main's return value, output).

    Semihosting goes to a file chardev and stdin is /dev/null, so nothing depends on a
    terminal. Raises QemuTimeout when the guest runs longer than `timeout_s` seconds.
    `plugin` is passed to `-plugin` (with `-d plugin`; its report goes to stderr, which is
    appended to the output after a line `--- qemu stderr ---`).
    """
    elf_path = Path(elf).resolve()
    if not elf_path.is_file():
        raise CortexMError(f"ELF not found: {elf_path}")
    board = machine or machine_for(elf_path)
    qemu = _tool("qemu-system-arm")
    with tempfile.TemporaryDirectory(prefix="aero-qemu-") as tmp:
        out_file = Path(tmp) / "semihost.out"
        cmd = [
            qemu,
            "-M",
            board,
            "-display",
            "none",
            "-monitor",
            "none",
            "-serial",
            "none",
            "-chardev",
            f"file,id=semihost,path={out_file}",
            "-semihosting-config",
            "enable=on,target=native,chardev=semihost",
            "-kernel",
            str(elf_path),
        ]
        if plugin is not None:
            cmd += ["-plugin", plugin, "-d", "plugin"]
        proc = subprocess.Popen(
            cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
        )
        try:
            _, stderr = proc.communicate(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.communicate()
            partial = out_file.read_text(errors="replace") if out_file.exists() else ""
            raise QemuTimeout(
                f"{elf_path.name} did not exit within {timeout_s} s on {board}", partial
            ) from None
        output = out_file.read_text(errors="replace") if out_file.exists() else ""
    if plugin is not None:
        output += "--- qemu stderr ---\n" + stderr
    elif proc.returncode != 0 and not output and stderr.strip():
        # QEMU itself failed (bad ELF, lockup) rather than the guest returning non-zero
        raise CortexMError(
            f"qemu-system-arm failed on {elf_path.name} (exit {proc.returncode}): {stderr.strip()}"
        )
    return proc.returncode, output


def size_report(elf_or_objects: str | Path | Iterable[str | Path]) -> tuple[SectionSizes, ...]:
    """text/data/bss bytes (Berkeley format of arm-none-eabi-size) per ELF or object file."""
    paths = (
        [Path(elf_or_objects)]
        if isinstance(elf_or_objects, (str, Path))
        else [Path(p) for p in elf_or_objects]
    )
    if not paths:
        return ()
    for p in paths:
        if not p.is_file():
            raise CortexMError(f"size_report: file not found: {p}")
    listing = _run(
        [_tool("arm-none-eabi-size"), "-B", *map(str, paths)], "arm-none-eabi-size"
    ).stdout
    rows = []
    for line in listing.splitlines()[1:]:
        fields = line.split()
        if len(fields) >= 6:
            rows.append(
                SectionSizes(Path(fields[5]), int(fields[0]), int(fields[1]), int(fields[2]))
            )
    return tuple(rows)


@dataclass(frozen=True, slots=True)
class InsnCount:
    returncode: int
    total: int  # guest instructions executed from reset to exit
    in_range: int  # of those, at addresses in [lo, hi)
    output: str  # what the guest wrote through semihosting


def build_insn_plugin(out_dir: str | Path) -> Path:
    """Compile the instruction-counting QEMU plugin with the host gcc; returns the .so path."""
    out = Path(out_dir).resolve()
    out.mkdir(parents=True, exist_ok=True)
    plugin = out / "libqemu_insn_count.so"
    _run(
        [
            _tool("gcc"),
            "-shared",
            "-fPIC",
            "-O2",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-o",
            str(plugin),
            str(INSN_PLUGIN_SOURCE),
        ],
        "building the QEMU instruction-count plugin",
    )
    return plugin


def count_instructions(
    elf: str | Path,
    plugin: str | Path,
    timeout_s: float = 60.0,
    lo: int | None = None,
    hi: int | None = None,
) -> InsnCount:
    """Run `elf` under the counting plugin; `lo`/`hi` select an address range (for example a
    function's symbol range from `arm-none-eabi-nm -S`, Thumb bit cleared)."""
    spec = str(Path(plugin).resolve())
    if lo is not None:
        spec += f",lo={lo:#x}"
    if hi is not None:
        spec += f",hi={hi:#x}"
    code, output = run_qemu(elf, timeout_s=timeout_s, plugin=spec)
    guest, _, stderr = output.partition("--- qemu stderr ---\n")
    for line in stderr.splitlines():
        if line.startswith("insn_count: "):
            fields = dict(item.split("=") for item in line.removeprefix("insn_count: ").split())
            return InsnCount(code, int(fields["total"]), int(fields["range"]), guest)
    raise CortexMError(f"no instruction count from the plugin for {elf}: {stderr.strip()}")
