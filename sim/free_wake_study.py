"""Where the free wake matters: gust encounters, a fast span change and turbulence, each flown with
the quasi-steady lattice and with the free vortex wake, side by side.

    python -m aerolang.sim.free_wake_study [--out DIR] [--docs]

writes plots and a summary table to DIR (default out/free_wake_study); --docs also copies the
plots to docs/images/ and the table into docs/physics.md between the free-wake-study markers.
The scenarios are scenarios/gust_encounter.toml (swept over the gradient distance H),
scenarios/fast_span_change.toml and scenarios/turbulence.toml; each flies pitch and heave, so that
the wing's lift moves the vehicle instead of being trimmed away.
"""

from __future__ import annotations

import argparse
import math
import shutil
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import scipy.signal
from aerolang.sim.gust import kussner
from aerolang.sim.run import SimulationResult, TimeSeries, simulate
from aerolang.sim.scenario import Scenario

REPO = Path(__file__).resolve().parent.parent
SCENARIOS = REPO / "scenarios"
GRADIENT_DISTANCES = (0.25, 0.5, 1.0, 2.5, 5.0)  # m: 1.25 to 25 mean chords
BEGIN, END = "<!-- free-wake-study:begin -->", "<!-- free-wake-study:end -->"
MODELS = ("quasi_steady", "free_wake")
LABELS = {"quasi_steady": "quasi-steady lattice", "free_wake": "free vortex wake"}


def fly_pair(scenario: Scenario) -> dict[str, SimulationResult]:
    return {
        model: simulate(scenario.with_changes(simulation={"aero_model": model})) for model in MODELS
    }


def gust_peaks(series: TimeSeries, weight: float, start: float) -> dict[str, float]:
    before = series.t < start
    cl0 = float(np.mean(series.cl[before][-10:]))
    return {
        "dcl": float(np.max(series.cl) - cl0),
        "load_factor": float(np.max(series.lift) / weight),
        "tip": float(np.max(series.tip_deflection)),
        "altitude": float(np.max(series.altitude)),
    }


def kussner_peak_ratio(gradient_distance: float, chord: float) -> float:
    """2-D thin aerofoil held fixed in a 1-cosine gust: the peak of the Kussner convolution over
    the quasi-steady peak (which is the gust's own)."""
    b = 0.5 * chord
    s = np.linspace(0.0, 2.0 * gradient_distance / b + 40.0, 20001)  # semichords
    ds = s[1] - s[0]
    shape = np.where(
        s <= 2.0 * gradient_distance / b, 0.5 * (1.0 - np.cos(np.pi * s * b / gradient_distance)), 0
    )
    rate = np.gradient(shape, ds)
    response = scipy.signal.fftconvolve(rate, kussner(s))[: s.size] * ds
    return float(np.max(response))


def plot_pair(
    runs: dict[str, TimeSeries], panels: list[tuple[str, str, float]], title: str, path: Path
) -> None:
    fig, axes = plt.subplots(
        len(panels), 1, figsize=(8, 1.9 * len(panels)), sharex=True, layout="constrained"
    )
    for ax, (column, label, scale) in zip(axes, panels):
        for model, series in runs.items():
            ax.plot(series.t, getattr(series, column) * scale, label=LABELS[model], linewidth=1.2)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].set_title(title, fontsize="medium")
    axes[0].legend(loc="best", fontsize="small")
    axes[-1].set_xlabel("time [s]")
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("out/free_wake_study"))
    parser.add_argument("--docs", action="store_true", help="update docs/physics.md and images")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    gust_base = Scenario.from_toml(SCENARIOS / "gust_encounter.toml")
    weight, start = gust_base.flight.weight, gust_base.gust.time
    chord = 0.2  # mean chord of the case-study planform
    lines = [
        "1-cosine gust, U = 1 m/s, met at 12 m/s in level flight, flown in pitch and heave (span "
        "and camber held); peak CL increment, load factor and tip deflection, quasi-steady / free "
        "wake:",
        "",
        "| H [m] | H / c | dCL_max QS / FW | FW / QS | 2-D Kussner / QS (fixed aerofoil) | "
        "n_max QS / FW | tip deflection max QS / FW [mm] | altitude max QS / FW [mm] |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    ratios = []
    pairs = {}
    for h in GRADIENT_DISTANCES:
        runs = fly_pair(gust_base.with_changes(gust={"gradient_distance": h}))
        pairs[h] = {model: result.series for model, result in runs.items()}
        qs, fw = (gust_peaks(pairs[h][m], weight, start) for m in MODELS)
        theory = kussner_peak_ratio(h, chord)
        ratios.append((h, fw["dcl"] / qs["dcl"], theory))
        lines.append(
            f"| {h:g} | {h / chord:g} | {qs['dcl']:.4f} / {fw['dcl']:.4f} | "
            f"{fw['dcl'] / qs['dcl']:.3f} | {theory:.3f} | {qs['load_factor']:.3f} / "
            f"{fw['load_factor']:.3f} | {1e3 * qs['tip']:.2f} / {1e3 * fw['tip']:.2f} | "
            f"{1e3 * qs['altitude']:.1f} / {1e3 * fw['altitude']:.1f} |"
        )
    panels = [
        ("gust", "gust w [m/s]", 1.0),
        ("cl", "wing CL [-]", 1.0),
        ("tip_deflection", "tip deflection [mm]", 1e3),
        ("alpha", "alpha [deg]", 180.0 / math.pi),
        ("altitude", "altitude [mm]", 1e3),
        ("elevator", "elevator [deg]", 180.0 / math.pi),
    ]
    figures = []
    for h in (0.5, 2.5):
        path = args.out / f"gust_H{h:g}.png"
        plot_pair(pairs[h], panels, f"1-cosine gust, U = 1 m/s, H = {h:g} m", path)
        figures.append(path)
    fig, ax = plt.subplots(figsize=(7, 3.2), layout="constrained")
    hs = [r[0] / chord for r in ratios]
    ax.semilogx(hs, [r[1] for r in ratios], "o-", label="free wake / quasi-steady (3-D, flown)")
    ax.semilogx(hs, [r[2] for r in ratios], "s--", label="2-D Kussner / quasi-steady (fixed)")
    ax.set_xlabel("gust gradient distance H / mean chord")
    ax.set_ylabel("peak dCL ratio")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    path = args.out / "gust_peak_ratio.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    figures.append(path)

    span = fly_pair(Scenario.from_toml(SCENARIOS / "fast_span_change.toml"))
    span_series = {m: r.series for m, r in span.items()}
    path = args.out / "fast_span_change.png"
    plot_pair(
        span_series,
        [
            ("span", "span [m]", 1.0),
            ("cl", "wing CL [-]", 1.0),
            ("induced_drag", "induced drag [N]", 1.0),
            ("alpha", "alpha [deg]", 180.0 / math.pi),
            ("altitude", "altitude [mm]", 1e3),
        ],
        "airspeed step +1 m/s at 1 s, span drive 1 m/s",
        path,
    )
    figures.append(path)
    turbulence = fly_pair(Scenario.from_toml(SCENARIOS / "turbulence.toml"))
    turb_series = {m: r.series for m, r in turbulence.items()}
    path = args.out / "turbulence.png"
    plot_pair(
        turb_series,
        [
            ("gust", "gust w [m/s]", 1.0),
            ("cl", "wing CL [-]", 1.0),
            ("tip_deflection", "tip deflection [mm]", 1e3),
            ("altitude", "altitude [mm]", 1e3),
        ],
        "Dryden turbulence, sigma_w 0.5 m/s, L_w 50 m",
        path,
    )
    figures.append(path)
    lines += ["", "Fast span change and turbulence (reference controller on span and camber):", ""]
    lines += [
        "| scenario | quantity | quasi-steady | free wake | difference |",
        "| --- | --- | --- | --- | --- |",
    ]

    def row(name: str, quantity: str, values: dict[str, float], unit: float = 1.0) -> str:
        qs, fw = values["quasi_steady"] * unit, values["free_wake"] * unit
        return f"| {name} | {quantity} | {qs:.4g} | {fw:.4g} | {100.0 * (fw / qs - 1.0):+.1f} % |"

    s = span_series
    late = {m: s[m].t >= 1.0 for m in MODELS}
    lines += [
        row(
            "fast span change",
            "min CL after the step",
            {m: np.min(s[m].cl[late[m]]) for m in MODELS},
        ),
        row(
            "fast span change",
            "peak induced drag [N]",
            {m: np.max(s[m].induced_drag[late[m]]) for m in MODELS},
        ),
        row(
            "fast span change",
            "altitude excursion [mm]",
            {m: np.max(np.abs(s[m].altitude)) for m in MODELS},
            1e3,
        ),
        row("fast span change", "mean L/D", {m: span[m].metrics.mean_lift_to_drag for m in MODELS}),
    ]
    t = turb_series
    lines += [
        row("turbulence", "CL standard deviation", {m: np.std(t[m].cl) for m in MODELS}),
        row(
            "turbulence",
            "tip deflection std [mm]",
            {m: np.std(t[m].tip_deflection) for m in MODELS},
            1e3,
        ),
        row("turbulence", "altitude std [mm]", {m: np.std(t[m].altitude) for m in MODELS}, 1e3),
        row("turbulence", "mean L/D", {m: turbulence[m].metrics.mean_lift_to_drag for m in MODELS}),
    ]
    table = "\n".join(lines)
    (args.out / "summary.md").write_text(table + "\n")
    print(table)
    if args.docs:
        images = REPO / "docs" / "images"
        for figure in figures:
            shutil.copy(figure, images / f"free-wake-{figure.name}")
        physics = REPO / "docs" / "physics.md"
        text = physics.read_text()
        head, rest = text.split(BEGIN, 1)
        physics.write_text(head + BEGIN + "\n" + table + "\n" + END + rest.split(END, 1)[1])
    return 0


if __name__ == "__main__":
    sys.exit(main())
