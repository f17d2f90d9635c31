"""Camber morphing: what the camber parameter eta means physically.

The case study commands a "camber ratio" eta in [0.12, 0.24] on a NACA 2412 baseline. A maximum
camber of 12-24 % of the chord is far outside any flying section (and outside thin-aerofoil theory),
so eta is read as the ratio of maximum camber to maximum thickness, m = eta * t/c, with the NACA 2412
thickness t/c = 0.12 kept fixed (a morphing skin bends the mean line; the spar and skin keep the
thickness). The mean line keeps the NACA four-digit shape with its maximum at 40 % chord:

    eta = 0.12 -> m = 1.44 %,  eta = 0.18 -> m = 2.16 % (close to NACA 2412's 2 %),  eta = 0.24 -> 2.88 %

The same definition drives the lattice geometry (camber_line / camber_slope) and the section polar
(max_camber, zero_lift_angle, moment_coefficient_quarter_chord from thin-aerofoil theory).
"""

from __future__ import annotations

import numpy as np

THICKNESS_RATIO = 0.12
"""Maximum thickness / chord of the NACA 2412 section [-]; fixed under camber morphing."""

CAMBER_POSITION = 0.40
"""Chordwise position of maximum camber, fraction of chord [-] (NACA 2412)."""

ETA_RANGE = (0.12, 0.24)
"""Morphing range of eta in the case study [-]; the geometry accepts any |m| <= MAX_CAMBER_LIMIT."""

MAX_CAMBER_LIMIT = 0.10
"""Beyond 10 % camber thin-aerofoil theory and the lattice's small-slope camber surface lose meaning."""


def max_camber(eta: float | np.ndarray) -> np.ndarray:
    """Maximum camber m / chord [-] for camber parameter eta (camber-to-thickness ratio)."""
    camber = np.asarray(eta, dtype=float) * THICKNESS_RATIO
    if not np.all(np.abs(camber) <= MAX_CAMBER_LIMIT):  # also rejects NaN
        raise ValueError(
            f"camber eta={eta!r} gives a maximum camber outside +-{MAX_CAMBER_LIMIT:.0%} of the chord"
        )
    return camber


def camber_line(eta: float, x: np.ndarray | float) -> np.ndarray:
    """Mean-line height z/c at chord fraction x in [0, 1] (NACA four-digit law)."""
    m, p, x = max_camber(eta), CAMBER_POSITION, np.clip(np.asarray(x, dtype=float), 0.0, 1.0)
    fore = m / p**2 * (2.0 * p * x - x * x)
    aft = m / (1.0 - p) ** 2 * ((1.0 - 2.0 * p) + 2.0 * p * x - x * x)
    return np.where(x < p, fore, aft)


def camber_slope(eta: float, x: np.ndarray | float) -> np.ndarray:
    """Mean-line slope dz/dx at chord fraction x in [0, 1]."""
    return max_camber(eta) * _slope_per_unit_camber(x)


def _slope_per_unit_camber(x: np.ndarray | float) -> np.ndarray:
    p, x = CAMBER_POSITION, np.clip(np.asarray(x, dtype=float), 0.0, 1.0)
    return 2.0 * np.where(x < p, 1.0 / p**2, 1.0 / (1.0 - p) ** 2) * (p - x)


def _thin_aerofoil_coefficients_per_unit_camber() -> tuple[float, float, float]:
    """Glauert integrals of the unit-camber mean line: (A0 part, A1, A2) with x = (1 - cos t) / 2.

    The slope is piecewise linear in x, hence piecewise polynomial in cos t; Gauss-Legendre on each
    side of the kink at x = p is exact to rounding.
    """
    theta_p = np.arccos(1.0 - 2.0 * CAMBER_POSITION)
    nodes, weights = np.polynomial.legendre.leggauss(32)
    lo, hi = np.array([[0.0], [theta_p]]), np.array([[theta_p], [np.pi]])
    theta = (0.5 * (hi - lo) * nodes + 0.5 * (hi + lo)).ravel()
    weight = (0.5 * (hi - lo) * weights).ravel()
    slope = _slope_per_unit_camber(0.5 * (1.0 - np.cos(theta)))
    zero_lift = -np.sum(weight * slope * (np.cos(theta) - 1.0)) / np.pi
    a1 = 2.0 / np.pi * np.sum(weight * slope * np.cos(theta))
    a2 = 2.0 / np.pi * np.sum(weight * slope * np.cos(2.0 * theta))
    return zero_lift, a1, a2


_ZERO_LIFT_PER_CAMBER, _A1_PER_CAMBER, _A2_PER_CAMBER = (
    _thin_aerofoil_coefficients_per_unit_camber()
)


def zero_lift_angle(eta: float | np.ndarray) -> np.ndarray:
    """Section zero-lift angle [rad] from thin-aerofoil theory (negative for positive camber)."""
    return _ZERO_LIFT_PER_CAMBER * max_camber(eta)


def moment_coefficient_quarter_chord(eta: float | np.ndarray) -> np.ndarray:
    """Section pitching-moment coefficient about the quarter chord (thin-aerofoil theory), nose-up +."""
    return 0.25 * np.pi * (_A2_PER_CAMBER - _A1_PER_CAMBER) * max_camber(eta)
