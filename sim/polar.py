"""Profile-drag polar of the camber-morphing NACA 2412-based section: cd(cl, eta, Re).

Source: XFOIL 6.99 (Drela) viscous analyses of exactly the section of sim/camber.py (NACA
four-digit, 12 % thick, maximum camber m = 0.12 eta at 40 % chord: eta = 0.1667 is NACA 2412),
free transition with e^N, Ncrit = 9 (a quiet-air value), incompressible. The table covers
Re = 0.8e5 .. 3.0e5, the range of this wing (V = 11-13 m/s on chords of 0.15-0.25 m gives
Re = 1.1e5 .. 2.2e5), eta = 0.09 .. 0.27 (the morphing range 0.12-0.24 with a margin) and
cl = -0.30 .. 1.20. `python -m aerolang.sim.xfoil_polar` regenerates sim/naca2412_polar.csv.

At these Reynolds numbers the drag is dominated by the laminar separation bubble: cd falls from
about 0.016 at Re 1.2e5 to 0.010 at Re 2.2e5 near cl 0.5, the low-drag bucket moves to higher cl
as the camber grows (the mechanism the camber scheduler exploits), and the table's few
non-converged points just short of stall are filled by linear extrapolation in cl of their two
lower neighbours. Lookups are trilinear in (log Re, eta, cl); values outside the table are
clamped to its edge (the caller can check `in_range`).
"""

import csv
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np
from aerolang.sim.loads import AeroLoads

TABLE_PATH = Path(__file__).with_name("naca2412_polar.csv")


@dataclass(frozen=True, slots=True, eq=False)
class SectionPolar:
    """cd on the grid log_reynolds x eta x cl."""

    log_reynolds: np.ndarray
    eta: np.ndarray
    cl: np.ndarray
    cd: np.ndarray  # shape (n_re, n_eta, n_cl)

    def in_range(self, cl: np.ndarray, eta: float, reynolds: np.ndarray) -> np.ndarray:
        """True where a lookup is inside the table (no clamping)."""
        log_re = np.log(reynolds)
        return (
            (cl >= self.cl[0])
            & (cl <= self.cl[-1])
            & (log_re >= self.log_reynolds[0])
            & (log_re <= self.log_reynolds[-1])
            & (self.eta[0] <= eta <= self.eta[-1])
        )

    def drag_coefficient(self, cl: np.ndarray, eta: float, reynolds: np.ndarray) -> np.ndarray:
        """Section profile-drag coefficient for section lift coefficients cl, camber eta, Re."""
        cl = np.asarray(cl, dtype=float)
        log_re = np.log(np.broadcast_to(np.asarray(reynolds, dtype=float), cl.shape))
        # eta is one value per call: blend its two bracketing (Re, cl) planes first.
        j, fj = _bracket(self.eta, np.array(float(eta)))
        plane = (1.0 - fj) * self.cd[:, j] + fj * self.cd[:, j + 1]
        i, fi = _bracket(self.log_reynolds, log_re)
        k, fk = _bracket(self.cl, cl)
        low = (1.0 - fk) * plane[i, k] + fk * plane[i, k + 1]
        high = (1.0 - fk) * plane[i + 1, k] + fk * plane[i + 1, k + 1]
        return (1.0 - fi) * low + fi * high


def _bracket(grid: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lower index and fraction of x on a sorted grid, clamped to the grid's ends."""
    position = np.interp(x, grid, np.arange(grid.size, dtype=float))  # clamps outside the grid
    index = np.minimum(position.astype(np.intp), grid.size - 2)
    return index, position - index


def _fill_stall_gaps(cd: np.ndarray) -> np.ndarray:
    """Extend each cl row past its last converged point linearly from its last two points."""
    filled = cd.copy()
    for row in filled.reshape(-1, cd.shape[-1]):
        valid = np.flatnonzero(np.isfinite(row))
        if valid.size < 2 or np.any(np.diff(valid) != 1):
            raise ValueError(f"{TABLE_PATH.name}: a polar row has interior gaps")
        lo, hi = valid[0], valid[-1]
        step_hi, step_lo = row[hi] - row[hi - 1], row[lo + 1] - row[lo]
        row[hi + 1 :] = row[hi] + step_hi * np.arange(1, row.size - hi)
        row[:lo] = row[lo] - step_lo * np.arange(lo, 0, -1)
    return filled


def wing_profile_drag(
    loads: AeroLoads, eta: float, dynamic_viscosity: float, polar: SectionPolar | None = None
) -> float:
    """Profile drag of the whole wing, N: strip theory, D_p = 2 sum q c cd(cl_local, eta, Re) dy.

    Each strip of the half-wing gets the section drag at its own lift coefficient and Reynolds
    number Re = rho V c / mu; the factor 2 adds the mirror half.
    """
    polar = polar or naca2412_polar()
    reynolds = loads.rho * loads.V * loads.chord / dynamic_viscosity
    cd = polar.drag_coefficient(loads.cl_local, eta, reynolds)
    q = 0.5 * loads.rho * loads.V * loads.V
    return float(2.0 * q * np.dot(loads.chord * cd, loads.strip_width))


@cache
def naca2412_polar() -> SectionPolar:
    """The XFOIL table of sim/naca2412_polar.csv, loaded once."""
    with TABLE_PATH.open(newline="") as handle:
        rows = [r for r in csv.reader(line for line in handle if not line.startswith("#"))][1:]
    data = np.array([[float(v) if v else np.nan for v in row] for row in rows])
    reynolds, eta, cl = (np.unique(data[:, c]) for c in range(3))
    cd = data[:, 3].reshape(reynolds.size, eta.size, cl.size)
    return SectionPolar(np.log(reynolds), eta, cl, _fill_stall_gaps(cd))
