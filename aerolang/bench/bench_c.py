"""C backend speed: the generated step() against a hand-written C function of the same controller,
the cost of one step() called from Python through cffi, and `aerolangc --target c` against gcc -O2
compiling what it writes.

1. examples/pitch.aero's PitchPI against `hand_pi_step` below (written the way an engineer would,
   with the contract's clamp), both compiled with the same flags (-std=c99 -O2 -ffp-contract=off)
   into separate objects, called from one driver through a volatile function pointer (so neither
   is inlined into the loop), 10^7 steps with a changing input; the figure is the best of 7 runs.
   Instruction counts from callgrind (deterministic) back the timing up.
2. cffi: wall time per step() of the loaded C object, against the Python backend (fast and exact).
3. Compile time on the 6,000-line program of bench_compiler: whole-process `aerolangc --target c`
   against `gcc -O2 -c` on the generated file.
"""

import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from aerolang.backends.c import emit
from aerolang.bench.bench_compiler import generated_program
from aerolang.compiler import compile_source
from aerolang.toolchain import loader

ROOT = Path(__file__).resolve().parents[2]
PITCH = ROOT / "examples" / "pitch.aero"
FLAGS = ("-std=c99", "-O2", "-ffp-contract=off")
STEPS = 10_000_000
DOC = ROOT / "docs" / "bench-c.md"

HAND_WRITTEN = r"""
#include <stdint.h>
typedef struct {
    float kp, ki, rate_max, pitch_ref, pitch, rate_cmd, integral;
} hand_pi_t;

void hand_pi_init(hand_pi_t *s);
void hand_pi_step(hand_pi_t *s);

void hand_pi_init(hand_pi_t *s)
{
    s->kp = 2.0f; s->ki = 0.5f; s->rate_max = 1.0f;
    s->pitch_ref = 0.0f; s->pitch = 0.0f; s->rate_cmd = 0.0f; s->integral = 0.0f;
}

void hand_pi_step(hand_pi_t *s)
{
    const float err = s->pitch_ref - s->pitch;
    float u;
    s->integral = s->integral + err * 0.01f;
    u = s->kp * err + s->ki * s->integral;
    if (u < -s->rate_max) { u = -s->rate_max; }
    if (u > s->rate_max) { u = s->rate_max; }
    s->rate_cmd = u;
}
"""

DRIVER = r"""
#include <stdio.h>
#include <time.h>
#include "pitch.h"

typedef struct { float kp, ki, rate_max, pitch_ref, pitch, rate_cmd, integral; } hand_pi_t;
void hand_pi_init(hand_pi_t *s);
void hand_pi_step(hand_pi_t *s);

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    const long steps = argc > 1 ? atol(argv[1]) : 10000000L;
    void (*volatile gen_step)(pitch_PitchPI_t *) = pitch_PitchPI_step;
    void (*volatile hand_step)(hand_pi_t *) = hand_pi_step;
    pitch_PitchPI_t g;
    hand_pi_t h;
    double best_g = 1e9, best_h = 1e9;
    for (int run = 0; run < 7; run++) {
        /* alternate which side runs first, so neither gains from warm-up or frequency steps */
        pitch_PitchPI_init(&g);
        hand_pi_init(&h);
        for (int side = 0; side < 2; side++) {
            const int generated = (run + side) % 2 == 0;
            double t0 = now();
            for (long i = 0; i < steps; i++) {
                if (generated) {
                    g.pitch = (float)(i & 1023) * 0.001f;
                    gen_step(&g);
                } else {
                    h.pitch = (float)(i & 1023) * 0.001f;
                    hand_step(&h);
                }
            }
            t0 = now() - t0;
            if (generated && t0 < best_g) best_g = t0;
            if (!generated && t0 < best_h) best_h = t0;
        }
        if (g.rate_cmd != h.rate_cmd || g.integral != h.integral) { puts("MISMATCH"); return 1; }
    }
    printf("%.6f %.6f\n", best_g, best_h);
    return 0;
}
"""


def _run(cmd, cwd=None) -> subprocess.CompletedProcess:
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed:\n{done.stderr}{done.stdout}")
    return done


def step_ratio(work: Path) -> dict:
    """Generated vs hand-written step on the host: best-of-7 seconds and callgrind instructions."""
    result = compile_source(PITCH.read_bytes(), "examples/pitch.aero", "c")
    emit.emit_module(result.module, work)
    (work / "hand.c").write_text(HAND_WRITTEN)
    (work / "driver.c").write_text(
        DRIVER.replace("#include <stdio.h>", "#include <stdio.h>\n#include <stdlib.h>")
    )
    objects = []
    for name in ("pitch.c", "aero_math.c", "hand.c"):
        _run(["gcc", *FLAGS, "-g", "-c", name, "-o", f"{name}.o"], cwd=work)
        objects.append(f"{name}.o")
    _run(["gcc", "-std=gnu99", "-O2", "-c", "driver.c", "-o", "driver.o"], cwd=work)
    _run(["gcc", "driver.o", *objects, "-lm", "-o", "bench"], cwd=work)
    generated_s, hand_s = map(float, _run([str(work / "bench"), str(STEPS)]).stdout.split())
    figures = {"generated_ns": generated_s / STEPS * 1e9, "hand_ns": hand_s / STEPS * 1e9}
    figures["time_ratio"] = generated_s / hand_s
    if shutil.which("valgrind"):
        counts = {}
        for fn in ("pitch_PitchPI_step", "hand_pi_step"):
            done = _run(
                [
                    "valgrind",
                    "--tool=callgrind",
                    "--callgrind-out-file=/dev/null",
                    f"--toggle-collect={fn}",
                    str(work / "bench"),
                    "100000",
                ]
            )
            line = next(ln for ln in done.stderr.splitlines() if "Collected" in ln)
            counts[fn] = int(line.split(":")[-1].strip()) / (7 * 100000)  # 7 runs of 10^5 steps
        figures["generated_ir"] = counts["pitch_PitchPI_step"]
        figures["hand_ir"] = counts["hand_pi_step"]
        figures["ir_ratio"] = counts["pitch_PitchPI_step"] / counts["hand_pi_step"]
    if shutil.which("arm-none-eabi-gcc"):
        figures |= _cortexm_sizes(work)
    return figures


def _cortexm_sizes(work: Path) -> dict:
    """Code bytes of both step functions for the Cortex-M4F (-O2, hard float)."""
    from aerolang.toolchain import cortexm

    sizes = {}
    for name, fn in (("pitch.c", "pitch_PitchPI_step"), ("hand.c", "hand_pi_step")):
        _run(
            [
                "arm-none-eabi-gcc",
                *cortexm.TARGETS["cortex-m4"].arch_flags,
                *FLAGS,
                "-ffunction-sections",
                "-c",
                name,
                "-o",
                f"{name}.m4.o",
            ],
            cwd=work,
        )
        listing = _run(["arm-none-eabi-size", "-A", f"{name}.m4.o"], cwd=work).stdout
        sizes[fn] = next(
            int(line.split()[1]) for line in listing.splitlines() if line.startswith(f".text.{fn} ")
        )
    return {
        "generated_m4_bytes": sizes["pitch_PitchPI_step"],
        "hand_m4_bytes": sizes["hand_pi_step"],
    }


def cffi_overhead(work: Path) -> dict:
    from aerolang.backends.python.emit import emit_module as emit_python

    loaded = loader.load(PITCH, "-O2", work / "cache")
    c = loaded.PitchPI()
    n = 200_000
    figures = {"cffi_us": _per_call(c, n)}
    result = compile_source(PITCH.read_bytes(), "examples/pitch.aero", "py")
    for exact in (False, True):
        out = work / ("exact" if exact else "fast")
        out.mkdir()
        (path,) = emit_python(result.module, out, exact=exact)
        sys.path.insert(0, str(out))
        namespace: dict = {}
        exec(compile(path.read_text(), str(path), "exec"), namespace)
        sys.path.pop(0)
        figures["python_exact_us" if exact else "python_fast_us"] = _per_call(
            namespace["PitchPI"](), n
        )
    return figures


def _per_call(obj, n: int) -> float:
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        for i in range(n):
            obj.pitch = (i & 1023) * 0.001
            obj.step()
        best = min(best, time.perf_counter() - t0)
    return best / n * 1e6


def compile_times(work: Path) -> dict:
    source = work / "big.aero"
    source.write_text(generated_program(160))  # 6,085 lines, as in bench_compiler
    lines = source.read_text().count("\n")
    out = work / "big"
    compiler = [sys.executable, "-m", "aerolang.cli", str(source), "--target", "c", "-o", str(out)]
    aerolangc = min(_timed(compiler) for _ in range(3))
    gcc = min(
        _timed(["gcc", *FLAGS, "-c", str(out / "big.c"), "-o", str(work / "big.o")])
        for _ in range(3)
    )
    data = source.read_bytes()
    t0 = time.perf_counter()
    result = compile_source(data, "big.aero", "c")
    t1 = time.perf_counter()
    emit.generate(result.module)
    t2 = time.perf_counter()
    return {
        "lines": lines,
        "c_lines": (out / "big.c").read_text().count("\n"),
        "aerolangc_s": aerolangc,
        "gcc_s": gcc,
        "check_s": t1 - t0,
        "generate_s": t2 - t1,
    }


def _timed(cmd) -> float:
    t0 = time.perf_counter()
    _run(cmd)
    return time.perf_counter() - t0


def main() -> None:
    with tempfile.TemporaryDirectory(prefix="bench-c-") as tmp:
        work = Path(tmp)
        (work / "ratio").mkdir()
        (work / "cffi").mkdir()
        (work / "compile").mkdir()
        ratio = step_ratio(work / "ratio")
        overhead = cffi_overhead(work / "cffi")
        times = compile_times(work / "compile")
    rows = [
        "# C backend benchmark (`make bench`, aerolang/bench/bench_c.py)",
        "",
        "Measured side by side in one run on this machine (x86-64 host, gcc 12, "
        "-std=c99 -O2 -ffp-contract=off for both sides).",
        "",
        "| figure | generated | hand-written | ratio (target <= 1.05) |",
        "| --- | --- | --- | --- |",
        f"| PitchPI step, ns per step (best of 7 x 10^7 steps) | {ratio['generated_ns']:.2f} | "
        f"{ratio['hand_ns']:.2f} | {ratio['time_ratio']:.3f} |",
    ]
    if "ir_ratio" in ratio:
        rows.append(
            f"| PitchPI step, instructions per step (callgrind) | {ratio['generated_ir']:.1f} | "
            f"{ratio['hand_ir']:.1f} | {ratio['ir_ratio']:.3f} |"
        )
    if "generated_m4_bytes" in ratio:
        rows.append(
            f"| PitchPI step, Cortex-M4F code bytes (-O2) | {ratio['generated_m4_bytes']} | "
            f"{ratio['hand_m4_bytes']} | {ratio['generated_m4_bytes'] / ratio['hand_m4_bytes']:.3f} |"
        )
    rows += [
        "",
        "| step() called from Python | us per step |",
        "| --- | --- |",
        f"| C through cffi (loader, -O2) | {overhead['cffi_us']:.3f} |",
        f"| Python backend, fast | {overhead['python_fast_us']:.3f} |",
        f"| Python backend, --exact | {overhead['python_exact_us']:.3f} |",
        "",
        f"The C step itself takes {ratio['generated_ns']:.1f} ns, so nearly all of the cffi figure is the call "
        "from Python (attribute write plus one foreign call and the fault check).",
        "",
        "| compile time, 6,000-line program | seconds |",
        "| --- | --- |",
        f"| `aerolangc --target c`, whole process ({times['lines']} source lines -> {times['c_lines']} C lines) "
        f"| {times['aerolangc_s']:.3f} |",
        f"| of which parse + check (in process) | {times['check_s']:.3f} |",
        f"| of which C generation (in process) | {times['generate_s']:.3f} |",
        f"| `gcc -O2 -c` on the generated C | {times['gcc_s']:.3f} |",
        f"| ratio aerolangc / gcc (goal <= 1) | {times['aerolangc_s'] / times['gcc_s']:.2f} |",
    ]
    text = "\n".join(rows) + "\n"
    print(text)
    DOC.write_text(text)


if __name__ == "__main__":
    main()
