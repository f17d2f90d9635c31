"""`aerolangc analyze --plot PNG`: the hyperperiod of each component as a Gantt chart (which
loop runs at which tick, for how long at worst) above the busy time of each tick against the
base tick. Needs matplotlib (the `sim` extra)."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

from aerolang.timing import analyze

MAX_TICKS = 120


def gantt(figs: list[analyze.ComponentFigures], timing: analyze.ModuleTiming, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colours = [f"C{k}" for k in range(10)]  # matplotlib's default colour cycle
    fig, axes = plt.subplots(
        2 * len(figs), 1, figsize=(11, 4.2 * len(figs)), squeeze=False,
        gridspec_kw={"height_ratios": [1.2, 1] * len(figs)},
    )  # fmt: skip
    clock = timing.clock_hz
    for k, f in enumerate(figs):
        top, bottom = axes[2 * k][0], axes[2 * k + 1][0]
        c = f.timing
        ticks = f.ticks[:MAX_TICKS]
        names = [lp.timing.name for lp in f.loops]
        wcet = {lp.timing.name: Fraction(lp.timing.bound.cycles) / clock for lp in f.loops}
        base = c.base_tick_s
        for t in ticks:
            start = Fraction(0)
            for n in t.loops:
                row = names.index(n)
                frac = float(wcet[n] / base)
                # true scale inside the tick's slot, never thinner than a visible sliver
                top.broken_barh(
                    [(t.tick + float(start / base), max(frac, 0.012))], (row - 0.35, 0.7),
                    color=colours[row % 10],
                )  # fmt: skip
                start += wcet[n]
        top.set_yticks(range(len(names)), names)
        top.set_xlim(0, len(ticks))
        top.set_ylim(len(names) - 0.5, -0.5)
        top.set_xlabel(
            f"base ticks of {analyze_fmt(base)} (each loop drawn to scale within its tick)"
        )
        top.set_title(
            f"{c.name} on {timing.cpu} at {float(clock) / 1e6:g} MHz: hyperperiod {f.hyperperiod} tick(s)"
            + (f", first {MAX_TICKS} shown" if f.hyperperiod > MAX_TICKS else "")
        )
        for x in range(len(ticks) + 1):
            top.axvline(x, color="0.85", lw=0.6, zorder=0)
        loads = [100 * t.cycles / float(f.base_tick_cycles) for t in ticks]
        bars = bottom.bar([t.tick + 0.5 for t in ticks], loads, width=0.8, color="0.35")
        busiest = f.busiest.tick
        if busiest < len(ticks):
            bars[busiest].set_color("tab:red" if not f.executive_ok else "tab:orange")
        peak = max(loads)
        bottom.set_xlim(0, len(ticks))
        bottom.set_ylabel("% of base tick")
        bottom.set_xlabel("tick")
        if peak * 1.3 >= 100:
            bottom.axhline(100, color="tab:red", ls="--", lw=1)
            bottom.text(0.1, 101, "base tick", color="tab:red", va="bottom")
            bottom.set_ylim(0, max(110, peak * 1.1))
        else:
            bottom.set_ylim(0, peak * 1.3 if peak > 0 else 1)
        bottom.text(
            0.99, 0.95,
            f"busiest tick {busiest}: {f.busiest.cycles} cycles = {analyze_fmt(Fraction(f.busiest.cycles) / clock)}"
            f" ({peak:.3g}% of the base tick); RMS U = {float(f.utilisation):.3g}"
            f" (Liu-Layland {f.liu_layland:.3g})",
            transform=bottom.transAxes, ha="right", va="top", fontsize=9,
        )  # fmt: skip
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def analyze_fmt(seconds: Fraction) -> str:
    s = float(seconds)
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6)):
        if s >= scale:
            return f"{s / scale:.4g} {unit}"
    return f"{s / 1e-9:.4g} ns"
