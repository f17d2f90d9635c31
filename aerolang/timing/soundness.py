"""Static bound against measurement over many programs (docs/timing.md, "Bound and measurement"):

    python -m aerolang.timing.soundness [--seeds N] [FILE ...]

For every LOOP of every program on every core: the static bound on instructions, the largest
count QEMU measured over the random and adversarial inputs, and their ratio, with the loops
without data-dependent branches marked. Any bound below a measurement is a bug in the analysis
(the tests fail on one); the figures in docs/timing.md come from this command.
"""

from __future__ import annotations

import argparse
import tempfile
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

from aerolang.compiler import compile_source
from aerolang.timing import analyze, disasm, measure


@dataclass(frozen=True, slots=True)
class Row:
    program: str
    cpu: str
    component: str
    loop: str
    bound: int
    measured: int
    straight: bool  # no data-dependent branch in the loop's code or its callees

    @property
    def ratio(self) -> float:
        return self.bound / max(self.measured, 1)


def rows_for(name: str, source: str, cpu: str) -> list[Row]:
    """Bound and measurement of every loop of one program on one core; raises on refusal."""
    result = compile_source(source.encode(), name, "c")
    if not result.ok:
        raise ValueError(
            f"{name} does not compile for C: {[d.code for d in result.diagnostics.items]}"
        )
    module = result.module
    assert module is not None
    with tempfile.TemporaryDirectory(prefix="aero-soundness-") as tmp:
        work = Path(tmp)
        timing = analyze.analyze_module(
            module, cpu, Fraction(10**8), work=work, main_c=measure.main_c(module)
        )
        if timing.refused:
            raise ValueError(
                f"{name} on {cpu}: {[r.message + ': ' + r.detail for r in timing.refused]}"
            )
        assert timing.elf is not None
        image = disasm.read_image(timing.elf)
        rows = []
        for comp in timing.components:
            for lp in comp.loops:
                got = measure.measure(timing.elf, image, lp.function, work)
                rows.append(
                    Row(
                        name,
                        cpu,
                        comp.name,
                        lp.name,
                        lp.bound.instructions,
                        got.most,
                        lp.bound.straight,
                    )
                )
        return rows


def main(argv: list[str] | None = None) -> int:
    from aerolang.fuzz.generate import generate

    p = argparse.ArgumentParser(prog="python -m aerolang.timing.soundness")
    p.add_argument("files", nargs="*", help="programs (default: examples/*.aero)")
    p.add_argument(
        "--seeds", type=int, default=6, help="generated @EMBEDDED programs (the fuzzer's generator)"
    )
    args = p.parse_args(argv)
    files = [Path(f) for f in args.files] or sorted(Path("examples").glob("*.aero"))
    programs = [(f.name, f.read_text()) for f in files]
    programs += [(f"generated seed {s}", generate(s, embedded=True)) for s in range(args.seeds)]
    rows: list[Row] = []
    for name, text in programs:
        for cpu in analyze.CPUS:
            rows += rows_for(name, text, cpu)
    print("| program | core | loop | bound | measured | ratio | data-dependent branches |")
    print("| --- | --- | --- | ---: | ---: | ---: | --- |")
    for r in rows:
        print(
            f"| {r.program} | {r.cpu} | {r.component}.{r.loop} | {r.bound} | {r.measured} | {r.ratio:.2f} | {'no' if r.straight else 'yes'} |"
        )
    bad = [r for r in rows if r.bound < r.measured]
    straight = [r.ratio for r in rows if r.straight]
    print(f"\n{len(rows)} loops; bound below measurement: {len(bad)}; without data-dependent branches: "
          f"{len(straight)}, worst ratio {max(straight, default=0):.2f}")  # fmt: skip
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
