"""Wing planform: chord law of the span-morphing wing.

Span morphing is read as a telescoping wing whose chord law is stretched with the span: the root
chord (0.25 m) and the taper ratio (0.6, tip chord 0.15 m) stay, the span b changes. The area is then
S = b * c_mean with c_mean = c_root (1 + taper) / 2 = 0.2 m, as CASE_STUDY.md states.

Axes (body frame, used by the whole aero model): x aft, y starboard, z up, origin at the root
leading edge. The leading-edge sweep and the spar's chord position are independent: by default
(`leading_edge_sweep=None`) the leading edge is placed so that the spar, at `elastic_axis` of the
local chord, is a straight unswept line, x_le(y) = elastic_axis * (c_root - c(y)) (the case-study
wing, whose quarter-chord line is then swept forward by well under a degree); with a leading-edge
sweep angle given, x_le = |y| tan(sweep) and the spar follows its chord fraction along whatever
(swept) straight line that makes on a tapered wing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

PLANFORM_KINDS = ("tapered", "elliptic")


@dataclass(frozen=True, slots=True)
class Planform:
    """A symmetric wing planform.

    span          full tip-to-tip span b [m]
    root_chord    chord at the plane of symmetry [m]
    taper         tip chord / root chord [-] (kind "tapered"; 1.0 is rectangular)
    elastic_axis  chordwise position of the spar (elastic axis), fraction of the local chord
                  from the leading edge [-]; moments in AeroLoads are taken about it
    kind          "tapered" (linear chord law) or "elliptic" (c = c_root sqrt(1 - (2y/b)^2),
                  used to validate the lattice against elliptic-wing theory)
    leading_edge_sweep  angle of the leading edge [rad], aft positive; None (default): the leading
                  edge that makes the spar line unswept. A tapered wing's spar is then the straight
                  line through its chord fraction (see `spar_sweep`); an elliptic wing's would be
                  curved, so it takes None only.
    """

    span: float
    root_chord: float = 0.25
    taper: float = 0.6
    elastic_axis: float = 0.30
    kind: str = "tapered"
    leading_edge_sweep: float | None = None

    def __post_init__(self) -> None:
        for name in ("span", "root_chord"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0.0:
                raise ValueError(f"planform.{name} must be a positive length in m, got {value!r}")
        if not np.isfinite(self.taper) or not 0.0 < self.taper <= 1.0:
            raise ValueError(f"planform.taper must be in (0, 1], got {self.taper!r}")
        if not np.isfinite(self.elastic_axis) or not 0.0 <= self.elastic_axis <= 1.0:
            raise ValueError(
                f"planform.elastic_axis must be a chord fraction in [0, 1], got {self.elastic_axis!r}"
            )
        if self.kind not in PLANFORM_KINDS:
            raise ValueError(f"planform.kind must be one of {PLANFORM_KINDS}, got {self.kind!r}")
        sweep = self.leading_edge_sweep
        if sweep is not None:
            if not np.isfinite(sweep) or abs(sweep) >= math.radians(60.0):
                raise ValueError(
                    f"planform.leading_edge_sweep must be within +-60 deg (radians), got {sweep!r}"
                )
            if self.kind == "elliptic":
                raise ValueError(
                    "planform.leading_edge_sweep: an elliptic wing's spar would be curved; "
                    "give None (the unswept spar line)"
                )

    @property
    def semi_span(self) -> float:
        return 0.5 * self.span

    @property
    def tip_chord(self) -> float:
        return self.root_chord * self.taper if self.kind == "tapered" else 0.0

    def chord(self, y: np.ndarray | float) -> np.ndarray:
        """Local chord [m] at spanwise station y [m] (either wing, |y| <= b/2)."""
        eta = np.minimum(np.abs(np.asarray(y, dtype=float)) / self.semi_span, 1.0)
        if self.kind == "elliptic":
            return self.root_chord * np.sqrt(1.0 - eta * eta)
        return self.root_chord * (1.0 - (1.0 - self.taper) * eta)

    def leading_edge_x(self, y: np.ndarray | float) -> np.ndarray:
        """x of the leading edge [m] at spanwise station y."""
        if self.leading_edge_sweep is None:
            return self.elastic_axis * (self.root_chord - self.chord(y))
        return np.abs(np.asarray(y, dtype=float)) * math.tan(self.leading_edge_sweep)

    def spar_x(self, y: np.ndarray | float) -> np.ndarray:
        """x of the spar (elastic axis) [m] at spanwise station y: its chord fraction."""
        return self.leading_edge_x(y) + self.elastic_axis * self.chord(y)

    @property
    def spar_sweep(self) -> float:
        """Sweep angle of the straight spar line [rad], aft positive (0 by default)."""
        if self.leading_edge_sweep is None:
            return 0.0
        rise = float(self.spar_x(self.semi_span) - self.spar_x(0.0))
        return math.atan2(rise, self.semi_span)

    @property
    def spar_length(self) -> float:
        """Length of the half-wing spar along its own line, root to tip [m]."""
        return self.semi_span / math.cos(self.spar_sweep)

    @property
    def area(self) -> float:
        """Reference (planform) area S [m^2] of the whole wing."""
        if self.kind == "elliptic":
            return 0.25 * np.pi * self.span * self.root_chord
        return 0.5 * self.span * self.root_chord * (1.0 + self.taper)

    @property
    def mean_chord(self) -> float:
        """Geometric mean chord S / b [m] (0.2 m for the case-study wing at any span)."""
        return self.area / self.span

    @property
    def aspect_ratio(self) -> float:
        return self.span * self.span / self.area

    @property
    def mean_aerodynamic_chord(self) -> float:
        """MAC = (2/S) * integral of c^2 dy over the half span, times 2 halves / 2 [m]."""
        if self.kind == "elliptic":
            return 8.0 * self.root_chord / (3.0 * np.pi)
        lam = self.taper
        return 2.0 / 3.0 * self.root_chord * (1.0 + lam + lam * lam) / (1.0 + lam)
