"""Portable math (runtime_c/aero_math.c, ir/portable_math.py) against the platform's libm.

- host: ns per call of aero_* against glibc's libm, both in one C program built with gcc -O2;
- Python: ns per call of the pure-Python mirror (the backend's --exact mode) against `math`;
- Cortex-M4F and Cortex-M3 under QEMU: executed instructions per call (a TCG plugin counts
  them exactly; instructions, not cycles) against newlib's libm, plus code size and stack.

Arguments are drawn from each function's typical flight-code range (the hard cases live in
tests/math). Prints the tables and writes them to docs/bench-math.md.
"""

from __future__ import annotations

import math
import random
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from aerolang.ir import portable_math as pm
from aerolang.toolchain import cortexm

REPO = Path(__file__).resolve().parents[2]
RUNTIME = REPO / "runtime_c"
REPORT = REPO / "docs" / "bench-math.md"


@dataclass(frozen=True, slots=True)
class Case:
    name: str
    lo: float
    hi: float
    binary: bool = False


CASES = (
    Case("sin", -math.pi, math.pi),
    Case("cos", -math.pi, math.pi),
    Case("tan", -1.5, 1.5),
    Case("asin", -1.0, 1.0),
    Case("acos", -1.0, 1.0),
    Case("atan", -10.0, 10.0),
    Case("atan2", -10.0, 10.0, binary=True),
    Case("exp", -20.0, 20.0),
    Case("log", 1e-3, 1e3),
    Case("hypot", -10.0, 10.0, binary=True),
)
LARGE_SIN = Case("sin", -1e9, 1e9)  # Payne-Hanek territory for |x| > 1.6e6

# ---- host: C against glibc -------------------------------------------------------------------

HOST_BENCH_C = r"""
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <time.h>
#include "aero_math.h"

#define N 4096
static double xa[N], xb[N];
static float fa[N], fb[N];
static volatile double sink;

static double now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

static void fill(double lo, double hi, unsigned seed)
{
    unsigned s = seed;
    int i;
    for (i = 0; i < N; i++) {
        s = s * 1664525u + 1013904223u;
        xa[i] = lo + (hi - lo) * ((double)(s >> 8) / 16777216.0);
        s = s * 1664525u + 1013904223u;
        xb[i] = lo + (hi - lo) * ((double)(s >> 8) / 16777216.0);
        fa[i] = (float)xa[i];
        fb[i] = (float)xb[i];
    }
}

#define TIME(label, expr)                                                  \
    do {                                                                   \
        double best = 1e300;                                               \
        int rep, k, i;                                                     \
        for (rep = 0; rep < 7; rep++) {                                    \
            double acc = 0.0, t0 = now_ns();                               \
            for (k = 0; k < 20; k++) {                                     \
                for (i = 0; i < N; i++) {                                  \
                    acc += (double)(expr);                                 \
                }                                                          \
            }                                                              \
            sink = acc;                                                    \
            if ((now_ns() - t0) < best) { best = now_ns() - t0; }          \
        }                                                                  \
        printf("%s %.2f\n", label, best / (20.0 * N));                     \
    } while (0)

#define UNARY(name, lo, hi)                                                \
    fill(lo, hi, 7u);                                                      \
    TIME("aero_" #name, aero_##name(xa[i]));                               \
    TIME("libm_" #name, name(xa[i]));                                      \
    TIME("aero_" #name "f", aero_##name##f(fa[i]));                        \
    TIME("libm_" #name "f", name##f(fa[i]))

#define BINARY(name, lo, hi)                                               \
    fill(lo, hi, 7u);                                                      \
    TIME("aero_" #name, aero_##name(xa[i], xb[i]));                        \
    TIME("libm_" #name, name(xa[i], xb[i]));                               \
    TIME("aero_" #name "f", aero_##name##f(fa[i], fb[i]));                 \
    TIME("libm_" #name "f", name##f(fa[i], fb[i]))

int main(void)
{
%CASES%
    fill(-1e9, 1e9, 7u);
    TIME("aero_sin_large", aero_sin(xa[i]));
    TIME("libm_sin_large", sin(xa[i]));
    return 0;
}
"""


def _host_timings(tmp: Path) -> dict[str, float]:
    lines = [
        f"    {'BINARY' if c.binary else 'UNARY'}({c.name}, {c.lo!r}, {c.hi!r});" for c in CASES
    ]
    src = tmp / "bench_host.c"
    src.write_text(HOST_BENCH_C.replace("%CASES%", "\n".join(lines)))
    exe = tmp / "bench_host"
    subprocess.run(
        [
            "gcc",
            "-std=c99",
            "-O2",
            "-ffp-contract=off",
            f"-I{RUNTIME}",
            str(src),
            str(RUNTIME / "aero_math.c"),
            "-lm",
            "-o",
            str(exe),
        ],
        check=True,
    )
    out = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout
    return {label: float(value) for label, value in (line.split() for line in out.splitlines())}


# ---- Python mirror against math ----------------------------------------------------------------


def _python_timings() -> dict[str, tuple[float, float]]:
    rng = random.Random(7)
    results = {}
    for case in CASES:
        xs = [rng.uniform(case.lo, case.hi) for _ in range(20000)]
        ys = [rng.uniform(case.lo, case.hi) for _ in range(20000)]
        pairs = list(zip(xs, ys))
        mirror, ref = getattr(pm, case.name), getattr(math, case.name)
        timings = []
        for fn in (mirror, ref):
            best = math.inf
            for _ in range(3):
                start = time.perf_counter()
                if case.binary:
                    for a, b in pairs:
                        fn(a, b)
                else:
                    for x in xs:
                        fn(x)
                best = min(best, time.perf_counter() - start)
            timings.append(best / len(xs) * 1e9)
        results[case.name] = (timings[0], timings[1])
    return results


# ---- Cortex-M: instructions per call ---------------------------------------------------------

CALLS = 2000
_STACK_ORDER = ("sin", "cos", "tan", "asin", "acos", "atan", "exp", "log", "atan2", "hypot")
ARM_BENCH_C = r"""
#include <math.h>
#include "aero_math.h"

/* volatile stores force the arguments to be computed identically with and without the call */
static volatile float64_t sink_x;
static volatile float64_t sink_y;
static volatile float32_t sink_x32;
static volatile float32_t sink_y32;
static volatile float64_t sink;
static volatile float32_t sink32;

int main(void)
{
    uint32_t s = 12345U;
    uint32_t i;
    float64_t acc = 0.0;
    float32_t acc32 = 0.0f;
    for (i = 0U; i < BENCH_CALLS; i++) {
        float64_t x;
        float64_t y;
        float32_t x32;
        float32_t y32;
        s = (s * 1664525U) + 1013904223U;
        x = BENCH_LO + ((BENCH_HI - BENCH_LO) * ((float64_t)(s >> 8U) * 0x1p-24));
        s = (s * 1664525U) + 1013904223U;
        y = BENCH_LO + ((BENCH_HI - BENCH_LO) * ((float64_t)(s >> 8U) * 0x1p-24));
        x32 = (float32_t)x;
        y32 = (float32_t)y;
        sink_x = x;
        sink_y = y;
        sink_x32 = x32;
        sink_y32 = y32;
        acc += BENCH_EXPR64;
        acc32 += BENCH_EXPR32;
    }
    sink = acc;
    sink32 = acc32;
    return 0;
}
"""


def _arm_exprs(case: Case, impl: str, f32: bool) -> tuple[str, str]:
    """(binary64, binary32) accumulated expressions: the call in one of them, x elsewhere."""
    base64, base32 = "x", "x32"
    if impl == "base":
        return base64, base32
    fn = f"aero_{case.name}" if impl == "aero" else case.name
    if f32:
        args = "x32, y32" if case.binary else "x32"
        return base64, f"{fn}f({args})"
    return f"{fn}({'x, y' if case.binary else 'x'})", base32


def _arm_counts(tmp: Path, plugin: Path, cpu: str) -> dict[tuple[str, str, bool], float]:
    src = tmp / "bench_arm.c"
    src.write_text(ARM_BENCH_C)
    counts: dict[tuple[str, str, bool], float] = {}
    for case in (*CASES, LARGE_SIN):
        label = case.name if case is not LARGE_SIN else "sin_large"
        totals = {}
        for impl in ("base", "aero", "newlib"):
            for f32 in (False, True):
                if (case is LARGE_SIN or impl == "base") and f32:
                    continue
                expr64, expr32 = _arm_exprs(case, impl, f32)
                defines = [
                    f"-DBENCH_CALLS={CALLS}U",
                    f"-DBENCH_LO=({case.lo!r})",
                    f"-DBENCH_HI=({case.hi!r})",
                    f"-DBENCH_EXPR64={expr64}",
                    f"-DBENCH_EXPR32={expr32}",
                ]
                elf = cortexm.build_elf(
                    [RUNTIME / "aero_math.c", src],
                    [RUNTIME],
                    tmp / f"{cpu}_{label}_{impl}_{f32}",
                    cpu=cpu,
                    extra_cflags=defines,
                    name="bench",
                )
                run = cortexm.count_instructions(elf, plugin, timeout_s=120)
                if run.returncode != 0:
                    raise RuntimeError(
                        f"{cpu} bench {label} {impl} exited {run.returncode}: {run.output}"
                    )
                totals[(impl, f32)] = run.total
        for (impl, f32), total in totals.items():
            if impl != "base":
                counts[(label, impl, f32)] = (total - totals[("base", False)]) / CALLS
    return counts


STACK_C = r"""
#include "aero_math.h"
#include "semihost.h"

#define PAINT 0xA5A5A5A5U
#define PAINT_WORDS 1024U /* 4 KB below main's stack pointer; the harness stack is 8 KB */

typedef float64_t (*unary64_t)(float64_t x);
typedef float64_t (*binary64_t)(float64_t a, float64_t b);

/* calls through volatile pointers stay out of line, so their frames land in the painted area */
static volatile unary64_t unary[8] = {aero_sin, aero_cos, aero_tan, aero_asin, aero_acos, aero_atan, aero_exp, aero_log};
static volatile binary64_t binary[2] = {aero_atan2, aero_hypot};
static const char *const names[10] = {"sin", "cos", "tan", "asin", "acos", "atan", "exp", "log", "atan2", "hypot"};
static const float64_t args[8][4] = {
    {0.5, 1e5, 1e300, 0x1.6ac5b262ca1ffp+849}, {0.5, 1e5, 1e300, 0x1.6ac5b262ca1ffp+849},
    {0.5, 1e5, 1e300, 0x1.6ac5b262ca1ffp+849}, {0.3, 0.7, 0.99, -0.6}, {0.3, 0.7, 0.99, -0.6},
    {0.3, 0.7, 3.0, 1e30}, {-745.0, 0.25, 10.0, 709.0}, {1e-310, 0.5, 1.0000001, 1e300}};
static volatile float64_t sink;

static uint32_t painted_words_used(const volatile uint32_t *low)
{
    uint32_t i = 0U;
    while ((i < PAINT_WORDS) && (low[i] == PAINT)) {
        i++;
    }
    return PAINT_WORDS - i;
}

int main(void)
{
    uint32_t sp;
    volatile uint32_t *low;
    uint32_t f;
    uint32_t a;
    uint32_t i;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    low = (volatile uint32_t *)(sp - (4U * PAINT_WORDS)); /* the words just below main's SP */
    for (f = 0U; f < 10U; f++) {
        uint32_t worst = 0U;
        for (a = 0U; a < 4U; a++) {
            uint32_t used;
            for (i = 0U; i < PAINT_WORDS; i++) {
                low[i] = PAINT;
            }
            if (f < 8U) {
                sink = unary[f](args[f][a]);
            } else {
                sink = binary[f - 8U](args[2U * (f - 8U)][a], 3.0);
            }
            used = painted_words_used(low);
            worst = (used > worst) ? used : worst;
        }
        semihost_write(names[f]);
        semihost_write(" ");
        semihost_write_dec((int32_t)(worst * 4U));
        semihost_write("\n");
    }
    return 0;
}
"""


def stack_usage(tmp: Path, cpu: str) -> dict[str, int]:
    """Stack bytes each binary64 function really uses (libgcc helpers included), by painting
    the stack under QEMU around calls on small, medium and Payne-Hanek-sized arguments."""
    src = tmp / "bench_stack.c"
    src.write_text(STACK_C)
    elf = cortexm.build_elf(
        [RUNTIME / "aero_math.c", src], [RUNTIME], tmp / f"stack_{cpu}", cpu=cpu, name="stack"
    )
    code, output = cortexm.run_qemu(elf, timeout_s=60)
    if code != 0:
        raise RuntimeError(f"stack probe on {cpu} exited {code}: {output}")
    return {name: int(value) for name, value in (line.split() for line in output.splitlines())}


def _code_and_stack(tmp: Path, cpu: str) -> tuple[int, int, str]:
    """text bytes of aero_math.o and its deepest static frame (from -fstack-usage)."""
    obj = tmp / f"aero_math_{cpu}.o"
    subprocess.run(
        [
            "arm-none-eabi-gcc",
            *cortexm.TARGETS[cpu].arch_flags,
            "-std=c99",
            "-O2",
            "-ffp-contract=off",
            "-fstack-usage",
            f"-I{RUNTIME}",
            "-c",
            str(RUNTIME / "aero_math.c"),
            "-o",
            str(obj),
        ],
        check=True,
    )
    (sizes,) = cortexm.size_report(obj)
    frames = []
    for line in obj.with_suffix(".su").read_text().splitlines():
        location, size, _kind = line.split("\t")
        frames.append((int(size), location.rsplit(":", 1)[-1]))
    deepest = max(frames)
    return sizes.text, deepest[0], deepest[1]


# ---- report ------------------------------------------------------------------------------------


def main() -> None:
    with tempfile.TemporaryDirectory(prefix="aero-bench-math-") as tmp_name:
        tmp = Path(tmp_name)
        host = _host_timings(tmp)
        python = _python_timings()
        plugin = cortexm.build_insn_plugin(tmp / "plugin")
        arm = {cpu: _arm_counts(tmp, plugin, cpu) for cpu in ("cortex-m4", "cortex-m3")}
        code = {cpu: _code_and_stack(tmp, cpu) for cpu in ("cortex-m4", "cortex-m3")}
        stack = {cpu: stack_usage(tmp, cpu) for cpu in ("cortex-m4", "cortex-m3")}

    lines = [
        "# Benchmark: portable math against libm",
        "",
        "Generated by `make bench` (`python -m aerolang.bench math`, aerolang/bench/bench_math.py). Host: best of 7",
        "runs of 20 x 4096 calls, gcc -O2 -ffp-contract=off, glibc libm. Cortex-M: QEMU 7.2 instruction counts",
        (
            f"per call (exact, {CALLS} calls minus a loop without the call; instructions, not cycles), "
            "arm-none-eabi-gcc -O2, newlib libm."
        ),
        "",
        "| function | args | host aero ns | host glibc ns | aero f32 ns | glibc f32 ns | Python mirror ns | Python math ns |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for case in CASES:
        n = case.name
        rng = f"[{case.lo:g}, {case.hi:g}]" + ("^2" if case.binary else "")
        lines.append(
            f"| {n} | {rng} | {host['aero_' + n]:.1f} | {host['libm_' + n]:.1f} | {host['aero_' + n + 'f']:.1f} | "
            f"{host['libm_' + n + 'f']:.1f} | {python[n][0]:.0f} | {python[n][1]:.0f} |"
        )
    lines.append(
        f"| sin | [-1e9, 1e9] | {host['aero_sin_large']:.1f} | {host['libm_sin_large']:.1f} | | | | |"
    )
    lines += [
        "",
        "Instructions per call on the targets (binary64 is software double on both):",
        "",
        "| function | M4F aero | M4F newlib | M4F aero f32 | M4F newlib f32 | M3 aero | M3 newlib | M3 aero f32 | M3 newlib f32 |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for label in [c.name for c in CASES] + ["sin_large"]:
        row = [label]
        for cpu in ("cortex-m4", "cortex-m3"):
            for f32 in (False, True):
                for impl in ("aero", "newlib"):
                    value = arm[cpu].get((label, impl, f32))
                    row.append("" if value is None else f"{value:.0f}")
        lines.append("| " + " | ".join(row) + " |")
    lines += [
        "",
        "| target | aero_math.o text bytes | deepest static frame | stack used per call, painted (sin cos tan asin acos atan exp log atan2 hypot) |",
        "| --- | --- | --- | --- |",
    ]
    for cpu, (text, frame, fn) in code.items():
        used = " ".join(
            str(stack[cpu][c.name]) for c in sorted(CASES, key=lambda c: _STACK_ORDER.index(c.name))
        )
        lines.append(f"| {cpu} | {text} | {frame} B ({fn}) | {used} B |")
    report = "\n".join(lines) + "\n"
    print(report)
    REPORT.write_text(report)


if __name__ == "__main__":
    main()
