"""The case-study wing as the peers see it: same planform, camber line, spanwise and chordwise
stations as aerolang.sim (no aerolang import: this runs in .venv-validate)."""

import numpy as np

SPAN, ROOT_CHORD, TAPER, ELASTIC_AXIS = 0.8, 0.25, 0.6, 0.30
ETA, THICKNESS, CAMBER_POSITION = 0.18, 0.12, 0.40
V, ALPHA_DEG, RHO = 12.0, 5.0, 1.225
N_SPAN, N_CHORD = 20, 4  # full-wing spanwise panels, chordwise panels
REFINED_MESHES = ((20, 16), (40, 8), (80, 16))  # to show where each code converges
AEROELASTIC_REFINED_SPANS = (40, 80)  # spanwise panels (full wing): the load transfer converging
# Issue 18's OpenAeroStruct case: 20 x 4, unswept leading edge, spar at 35 % chord, EI 5 N m^2,
# GJ 3 N m^2, alpha 4 deg, 12 m/s (the spar line is swept forward on the tapered wing).
SWEPT_SPAR_CASE = {"n_span": 20, "spar": 0.35, "alpha_deg": 4.0, "EI": 5.0, "GJ": 3.0}


def tip_leading_edge_x() -> float:
    """The elastic axis (30 % chord) is straight: x_le = e (c_root - c_tip)."""
    return ELASTIC_AXIS * ROOT_CHORD * (1.0 - TAPER)


def half_span_stations(n_half: int, spacing: str) -> np.ndarray:
    """Fractions 0..1 of the semi-span: the starboard half of full-span cosine spacing (sine)."""
    k = np.arange(n_half + 1) / n_half
    return np.sin(0.5 * np.pi * k) if spacing == "cosine" else k


def camber_outline(n: int = 201, thickness: float = 1e-4) -> np.ndarray:
    """A near-zero-thickness outline around the NACA four-digit mean line of camber ETA * t/c, so
    that a peer's 'mean of upper and lower surface' camber line is exactly ours."""
    m, p = ETA * THICKNESS, CAMBER_POSITION
    x = 0.5 * (1.0 - np.cos(np.linspace(0.0, np.pi, n)))
    z = np.where(
        x < p, m / p**2 * (2 * p * x - x * x), m / (1 - p) ** 2 * ((1 - 2 * p) + 2 * p * x - x * x)
    )
    upper = np.column_stack([x, z + 0.5 * thickness * np.sin(np.pi * x)])
    lower = np.column_stack([x, z - 0.5 * thickness * np.sin(np.pi * x)])
    return np.concatenate([upper[::-1], lower[1:]])
