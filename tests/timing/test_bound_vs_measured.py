"""The static bound on instructions is never below what QEMU measures, for every example and for
programs of the fuzzer's generator, on every core; loops without data-dependent branches are
bounded within 1.3 of the measurement (the figures of docs/timing.md come from
`python -m aerolang.timing.soundness`)."""

from pathlib import Path

import pytest

from aerolang.fuzz.generate import generate
from aerolang.timing import analyze, soundness

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.aero"))
PROGRAMS = Path(__file__).resolve().parent / "programs"
TIGHT = 1.3


def _check(rows):
    assert rows, "no loop analysed"
    for r in rows:
        assert r.bound >= r.measured, (
            f"{r.program} {r.cpu} {r.component}.{r.loop}: bound {r.bound} < measured {r.measured}"
        )
        if r.straight:
            assert r.ratio <= TIGHT, (
                f"{r.program} {r.cpu} {r.component}.{r.loop}: ratio {r.ratio:.2f} without data-dependent branches"
            )
    print(
        "\n".join(
            f"{r.program} {r.cpu} {r.loop}: bound {r.bound} measured {r.measured} ratio {r.ratio:.2f}"
            for r in rows
        )
    )


@pytest.mark.parametrize("cpu", list(analyze.CPUS))
@pytest.mark.parametrize(
    "path",
    EXAMPLES + [PROGRAMS / "two_rates.aero", PROGRAMS / "clamped_for.aero"],
    ids=lambda p: getattr(p, "name", p),
)
def test_example_bound_covers_measurement(toolchain, path, cpu):
    rows = soundness.rows_for(path.name, path.read_text(), cpu)
    _check(rows)
    if path.name == "two_rates.aero" and cpu != "cortex-m3":
        # FORs over constants (the only other branch, the sign test of `%`, costs the same
        # either way): at most the one extra test of a loop tested at the top
        assert all(r.ratio <= TIGHT for r in rows), rows


@pytest.mark.parametrize("seed", range(3))
def test_generated_program_bound_covers_measurement(toolchain, seed):
    cpu = list(analyze.CPUS)[seed % 3]
    _check(soundness.rows_for(f"generated seed {seed}", generate(seed, embedded=True), cpu))
