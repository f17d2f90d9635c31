"""Compiler speed: whole-process `aerolangc check` on a generated 6,000-line program and on a
300-line controller, beside gcc -O2 compiling the C the C backend makes of the same program; and
the robustness target, a valid 1 MB program checked in under 5 s, with its peak memory."""

import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def generated_program(components: int) -> str:
    """A realistic, well-typed program: PI loops with conversions, pools, PROCs, several rates."""
    out = ["@EMBEDDED", "MODULE big", "UNIT Nm = N*m", "CONST G0: F32@m/s^2 = 9.80665[m/s^2]", ""]
    for k in range(components):
        out += [
            f"COMPONENT Axis{k}",
            "  PARAM KP: F32@1/s = 2.0[1/s]",
            "  PARAM KI: F32@1/s^2 = 0.5[1/s^2]",
            "  PARAM LIMIT: F32@rad/s = 1.0[rad/s]",
            "  INPUT ref: F32@deg",
            "  INPUT meas: F32@deg",
            "  INPUT accel: F32@m/s^2",
            "  OUTPUT cmd: F32@rad/s = 0",
            "  OUTPUT load: F32@1 = 0",
            "  STATE integral: F32@rad*s = 0",
            "  STATE history: POOL<F32@rad, 8>",
            "  STATE next: I32 = 0",
            "  PROC sat<u>(x: F32@u, lim: F32@u) -> F32@u",
            "    RETURN clamp(x, -lim, lim)",
            "  END",
            "  PROC mean() -> F32@rad",
            "    LET total: F32@rad = 0",
            "    FOR i IN 0..8",
            "      total = total + history[i]",
            "    END",
            "    RETURN total / 8.0",
            "  END",
            "  LOOP fast PERIOD 10[ms]",
            "    LET err = (ref - meas) TO rad",
            "    history[next] = err",
            "    next = (next + 1) % 8",
            "    integral = integral + err * (PERIOD TO s)",
            "    cmd = sat(KP * mean() + KI * integral, LIMIT)",
            "  END",
            "  LOOP slow PERIOD 50[ms]",
            "    IF abs(accel) > 3.0 * G0",
            "      load = accel / G0",
            "    ELSE",
            "      load = 0",
            "    END",
            "  END",
            "END",
            "",
        ]
    return "\n".join(out) + "\n"


def timed(cmd: list[str], repeat: int = 5) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


# Runs the CLI in a process that then reports its own peak resident memory (KB on Linux).
_CHECK_WITH_PEAK = (
    "import resource, sys\n"
    "from aerolang.cli import main\n"
    "code = main(['check', sys.argv[1]])\n"
    "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\n"
    "sys.exit(code)\n"
)


# The robustness goal for any 1 MB input (the tests keep only a hang guard: no timing in `make test`).
ONE_MEGABYTE_GOAL_S = 5.0


def one_megabyte_rows(tmp: Path, repeat: int = 3) -> list[str]:
    from aerolang.fuzz.frontend import big_inputs

    rows = []
    for shape, data in big_inputs(1 << 20).items():
        src = tmp / "one_megabyte.aero"
        src.write_bytes(data)
        times, peaks = [], []
        for _ in range(repeat):
            start = time.perf_counter()
            done = subprocess.run(
                [sys.executable, "-c", _CHECK_WITH_PEAK, str(src)],
                check=True,
                capture_output=True,
                text=True,
            )
            times.append(time.perf_counter() - start)
            peaks.append(int(done.stdout.split()[-1]))
        lines = data.count(b"\n")
        median = statistics.median(times)
        rows.append(
            f"| {shape} | {len(data):,} bytes, {lines:,} lines | {median:.2f} | "
            f"{max(peaks) // 1024} | {'yes' if median <= ONE_MEGABYTE_GOAL_S else 'NO'} |"
        )
    return rows


def main() -> None:
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for label, n in (("6,000-line program", 160), ("300-line controller", 8)):
            src = tmp / "big.aero"
            src.write_text(generated_program(n))
            lines = src.read_text().count("\n")
            check = timed([sys.executable, "-m", "aerolang.cli", "check", str(src)])
            gcc = None
            out = tmp / f"c{n}"
            build = subprocess.run(
                [sys.executable, "-m", "aerolang.cli", str(src), "--target", "c", "-o", str(out)],
                capture_output=True,
            )
            if build.returncode == 0 and shutil.which("gcc"):
                # The program's own translation unit; the runtime's aero_math.c is a fixed library.
                gcc = timed(
                    [
                        "gcc",
                        "-std=c99",
                        "-O2",
                        "-ffp-contract=off",
                        "-c",
                        str(out / f"{src.stem}.c"),
                        f"-I{out}",
                        "-o",
                        str(out / "program.o"),
                    ]
                )
            rows.append((label, lines, check, gcc))
        big = one_megabyte_rows(tmp)
    table = [
        "| program | lines | aerolangc check [s] | gcc -O2 on the generated C [s] | ratio |",
        "| --- | --- | --- | --- | --- |",
    ]
    for label, lines, check, gcc in rows:
        gcc_text = f"{gcc:.3f}" if gcc is not None else "C backend not available"
        ratio = f"{check / gcc:.2f}" if gcc else "-"
        table.append(f"| {label} | {lines} | {check:.3f} | {gcc_text} | {ratio} |")
    table += [
        "",
        "1 MB programs of `aerolang.fuzz.frontend.big_inputs` (robustness target: under 5 s):",
        "",
        f"| program | size | aerolangc check [s] | peak memory [MB] | within {ONE_MEGABYTE_GOAL_S:g} s |",
        "| --- | --- | --- | --- | --- |",
        *big,
    ]
    text = "\n".join(table)
    print(text)
    (ROOT / "docs" / "bench-compiler.md").write_text(
        "# Compiler benchmark (`make bench`, aerolang/bench/bench_compiler.py)\n\n"
        "Whole-process wall time, median of 5 runs (3 for the 1 MB input), measured side by side in one run.\n\n"
        + text
        + "\n"
    )


if __name__ == "__main__":
    main()
