"""Python backend speed: generated `step()` against a hand-written class of the same structure
(same attributes in __slots__, same methods, the same arithmetic a careful engineer would write),
and the same PI controller written with Pint quantities, for the record of what run-time units cost.

Each figure is the median over repeated runs in this one process, generated and hand-written
runs interleaved so that drift in the machine's speed hits both. Target: generated / hand-written
<= 1.05 in the default mode. `--exact` (binary32 rounding after every F32 operation) is timed too.
Results go to docs/bench-python.md.
"""

import statistics
import sys
import tempfile
import time
from pathlib import Path

from aerolang.backends.python.emit import emit_module
from aerolang.compiler import compile_source
from aerolang.toolchain.generated import import_file

REPO = Path(__file__).resolve().parents[2]
STEPS = 20_000
REPEATS = 21
PINT_STEPS = 500
TARGET = 1.05


class HandPitchPI:
    """examples/pitch.aero written by hand."""

    __slots__ = ("KI", "KP", "RATE_MAX", "integral", "pitch", "pitch_ref", "rate_cmd")

    def __init__(self, *, KP: float = 2.0, KI: float = 0.5, RATE_MAX: float = 1.0) -> None:
        self.KP, self.KI, self.RATE_MAX = KP, KI, RATE_MAX
        self.pitch_ref = self.pitch = self.rate_cmd = self.integral = 0.0

    def saturate(self, x: float, limit: float) -> float:
        return min(max(x, -limit), limit)

    def step_control(self) -> None:
        err = self.pitch_ref - self.pitch
        self.integral = self.integral + err * 0.01
        self.rate_cmd = self.saturate(self.KP * err + self.KI * self.integral, self.RATE_MAX)

    step = step_control


class HandAttitude:
    """examples/multirate.aero written by hand: two rate groups, 10 ms and 40 ms."""

    __slots__ = (
        "K_ANGLE",
        "K_RATE",
        "TORQUE_MAX",
        "_tick",
        "angle",
        "angle_ref",
        "rate",
        "rate_ref",
        "ticks",
        "torque",
    )

    def __init__(
        self, *, K_ANGLE: float = 4.0, K_RATE: float = 0.02, TORQUE_MAX: float = 0.5
    ) -> None:
        self.K_ANGLE, self.K_RATE, self.TORQUE_MAX = K_ANGLE, K_RATE, TORQUE_MAX
        self.angle_ref = self.angle = self.rate = self.torque = self.rate_ref = 0.0
        self.ticks = 0
        self._tick = 0

    def step_inner(self) -> None:
        self.torque = min(
            max(self.K_RATE * (self.rate_ref - self.rate), -self.TORQUE_MAX), self.TORQUE_MAX
        )
        self.ticks = (self.ticks + 1) % 1000

    def step_outer(self) -> None:
        err = (self.angle_ref - self.angle) * 0.017453292519943295  # deg -> rad
        self.rate_ref = self.K_ANGLE * err

    def step(self) -> None:
        tick = self._tick
        self.step_inner()
        if tick % 4 == 0:
            self.step_outer()
        self._tick = (tick + 1) % 4


def pint_pitch_class(ureg):
    """examples/pitch.aero with Pint quantities instead of erased units."""

    class PintPitchPI:
        __slots__ = ("KI", "KP", "RATE_MAX", "integral", "period", "pitch", "pitch_ref", "rate_cmd")

        def __init__(self, KP=2.0, KI=0.5, RATE_MAX=1.0) -> None:
            self.KP, self.KI = KP / ureg.s, KI / ureg.s**2
            self.RATE_MAX = RATE_MAX * ureg.rad / ureg.s
            self.pitch_ref = self.pitch = 0.0 * ureg.rad
            self.rate_cmd = 0.0 * ureg.rad / ureg.s
            self.integral = 0.0 * ureg.rad * ureg.s
            self.period = (10 * ureg.ms).to(ureg.s)  # converted once, as a careful Pint user would

        def saturate(self, x, limit):
            return min(max(x, -limit), limit)

        def step_control(self) -> None:
            err = self.pitch_ref - self.pitch
            self.integral = self.integral + err * self.period
            self.rate_cmd = self.saturate(self.KP * err + self.KI * self.integral, self.RATE_MAX)

        step = step_control

    return PintPitchPI


def generated(source: str, out: Path, exact: bool):
    result = compile_source((REPO / source).read_bytes(), source, "py")
    (path,) = emit_module(
        result.module, out / ("exact" if exact else "default") / Path(source).stem, exact=exact
    )
    return import_file(path, f"bench_{path.stem}_{int(exact)}", keep=False)


def per_step(obj, steps: int) -> float:
    step = obj.step
    started = time.perf_counter()
    for _ in range(steps):
        step()
    return (time.perf_counter() - started) / steps


def compare(contenders: dict, steps: int, repeats: int) -> dict[str, float]:
    """Median seconds per step of each contender, runs interleaved."""
    times: dict[str, list[float]] = {name: [] for name in contenders}
    for _ in range(repeats):
        for name, obj in contenders.items():
            times[name].append(per_step(obj, steps))
    return {name: statistics.median(t) for name, t in times.items()}


def _pitch(obj, ref, pitch):
    obj.pitch_ref, obj.pitch = (
        ref,
        pitch,
    )  # small error: the integrator runs, the output is not saturated
    return obj


def _attitude(obj):
    obj.angle_ref, obj.angle, obj.rate = 10.0, 9.5, 0.01
    return obj


def main() -> None:
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        pitch, pitch_exact = (
            generated("examples/pitch.aero", out, False),
            generated("examples/pitch.aero", out, True),
        )
        multi, multi_exact = (
            generated("examples/multirate.aero", out, False),
            generated("examples/multirate.aero", out, True),
        )
        figures = compare(
            {
                "generated": _pitch(pitch.PitchPI(KP=2.5), 1e-3, 0.0),
                "hand": _pitch(HandPitchPI(KP=2.5), 1e-3, 0.0),
                "exact": _pitch(pitch_exact.PitchPI(KP=2.5), 1e-3, 0.0),
            },
            STEPS,
            REPEATS,
        )
        rows.append(("examples/pitch.aero (1 loop)", figures))
        figures = compare(
            {
                "generated": _attitude(multi.Attitude()),
                "hand": _attitude(HandAttitude()),
                "exact": _attitude(multi_exact.Attitude()),
            },
            STEPS,
            REPEATS,
        )
        rows.append(("examples/multirate.aero (2 loops)", figures))
    pint_line = pint_figures(rows[0][1]["generated"])
    _report(rows, pint_line)


def pint_figures(generated_seconds: float) -> str:
    try:
        import pint
    except ImportError:
        return "Pint is not installed (`pip install -e '.[bench]'`): no Pint figure."
    ureg = pint.UnitRegistry()
    obj = pint_pitch_class(ureg)(KP=2.5)
    obj.pitch_ref, obj.pitch = 1e-3 * ureg.rad, 0.0 * ureg.rad
    seconds = compare({"pint": obj}, PINT_STEPS, 5)["pint"]
    return (
        f"The same PI controller with Pint {pint.__version__} quantities: {seconds * 1e6:.1f} us per step, "
        f"{seconds / generated_seconds:.0f} times the generated code ({generated_seconds * 1e6:.3f} us): "
        "the cost of carrying units at run time, which AeroLang checks at compile time and erases."
    )


def _report(rows, pint_line: str) -> None:
    lines = [
        "| controller | generated [us/step] | hand-written [us/step] | ratio | target | met | --exact [us/step] |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name, f in rows:
        ratio = f["generated"] / f["hand"]
        lines.append(
            f"| {name} | {f['generated'] * 1e6:.3f} | {f['hand'] * 1e6:.3f} | {ratio:.3f} | <= {TARGET} | "
            f"{'yes' if ratio <= TARGET else 'NO'} | {f['exact'] * 1e6:.3f} |"
        )
    table = "\n".join(lines)
    print(table)
    print(pint_line)
    stamp = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    doc = (
        f"# Python backend benchmark (`make bench`, aerolang/bench/bench_python.py)\n\n"
        f"Latest run: {stamp}, Python {sys.version.split()[0]}, median of {REPEATS} interleaved runs of "
        f"{STEPS} steps in one process.\n\n{table}\n\n{pint_line}\n"
    )
    (REPO / "docs" / "bench-python.md").write_text(doc, encoding="utf-8")


if __name__ == "__main__":
    main()
