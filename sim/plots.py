"""PNG plots of a run's time series (matplotlib, Agg backend: no display needed)."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

# file stem -> (column, axis label, scale applied to the column)
PANELS = {
    "cl": ("cl", "wing CL [-]", 1.0),
    "lift_to_drag": ("lift_to_drag", "L/D [-]", 1.0),
    "span": ("span", "span b [m]", 1.0),
    "camber": ("camber", "camber parameter eta [-]", 1.0),
    "airspeed": ("airspeed", "airspeed V [m/s]", 1.0),
    "tip_deflection": ("tip_deflection", "tip deflection [mm]", 1e3),
    "tip_twist": ("tip_twist", "tip twist [deg]", 180.0 / np.pi),
    "alpha": ("alpha", "trimmed angle of attack [deg]", 180.0 / np.pi),
}


def write_plots(
    runs: dict[str, "object"], directory: Path, target_cl: float | None = None
) -> list[Path]:
    """One PNG per quantity with every run overlaid (`runs`: label -> TimeSeries), plus an overview."""
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for stem, (column, label, scale) in PANELS.items():
        fig, ax = plt.subplots(figsize=(8, 3.2), layout="constrained")
        _draw(ax, runs, column, label, scale, target_cl if column == "cl" else None)
        path = directory / f"{stem}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    fig, axes = plt.subplots(
        len(PANELS), 1, figsize=(8, 2.0 * len(PANELS)), sharex=True, layout="constrained"
    )
    for ax, (column, label, scale) in zip(axes, PANELS.values()):
        _draw(ax, runs, column, label, scale, target_cl if column == "cl" else None)
    path = directory / "overview.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    written.append(path)
    return written


def _draw(ax, runs: dict, column: str, label: str, scale: float, target: float | None) -> None:
    for name, series in runs.items():
        ax.plot(series.t, getattr(series, column) * scale, label=name, linewidth=1.2)
    if target is not None:
        ax.axhline(target, color="0.4", linestyle=":", linewidth=1.0, label=f"CL* = {target:g}")
    ax.set_ylabel(label)
    ax.set_xlabel("time [s]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
