"""Atmospheric gusts: a frozen field of vertical air velocity that the aircraft flies through.

The field is fixed in the air mass and given as the vertical velocity w_g(X) (up positive) at the
distance X along the flight path; the aircraft's reference point (the wing's root leading edge,
the body origin) is at X(t) = integral of V dt, and a body point p at X(t) - p . e_V, with e_V the
freestream direction in the body frame (so points aft meet a gust later). In body axes the gust's
velocity is w_g e_L, e_L = (-sin alpha, 0, cos alpha) the lift direction (the flight path is the
horizontal of the gust field; the flight-path angle is neglected in that direction, a second-order
effect).

- `OneMinusCosineGust`: the discrete certification shape (CS-25.341, FAR 25.341),
  w_g = (U / 2) (1 - cos(pi xi / H)) for 0 <= xi <= 2 H, xi = X - X_start, H the gradient distance.
- `DrydenTurbulence`: continuous vertical turbulence with the Dryden spectrum (MIL-F-8785C),
  Phi_w(Omega) = sigma^2 (L / pi) (1 + 3 L^2 Omega^2) / (1 + L^2 Omega^2)^2 (one-sided, per rad/m,
  integral sigma^2), synthesised once by the inverse FFT of random phases (seeded) on a periodic
  grid, and interpolated linearly in X. Its autocorrelation is
  R(xi) = sigma^2 (1 - xi / (2 L)) e^(-xi / L).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True, slots=True)
class OneMinusCosineGust:
    amplitude: float  # U [m/s], up positive
    gradient_distance: float  # H [m]: the distance from the gust's edge to its peak
    start: float  # X [m] where the gust begins

    def vertical(self, x: np.ndarray) -> np.ndarray:
        xi = np.asarray(x, dtype=float) - self.start
        inside = (xi >= 0.0) & (xi <= 2.0 * self.gradient_distance)
        shape = 0.5 * self.amplitude * (1.0 - np.cos(np.pi * xi / self.gradient_distance))
        return np.where(inside, shape, 0.0)


@dataclass(frozen=True, slots=True)
class SharpEdgedGust:
    """A step of w_g = U from X = start on (Kussner's problem; validation)."""

    amplitude: float
    start: float

    def vertical(self, x: np.ndarray) -> np.ndarray:
        return np.where(np.asarray(x, dtype=float) >= self.start, self.amplitude, 0.0)


@dataclass(frozen=True, slots=True, eq=False)
class DrydenTurbulence:
    intensity: float  # sigma_w [m/s]
    scale_length: float  # L_w [m]
    seed: int
    extent: float  # length of the periodic realisation [m]; give at least the distance flown
    spacing: float = 0.02  # grid step [m], well below a panel chord
    _values: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        n = 1 << max(4, math.ceil(math.log2(self.extent / self.spacing)))
        dx = self.extent / n
        omega = 2.0 * np.pi * np.fft.rfftfreq(n, dx)  # rad/m
        length = self.scale_length
        psd = (
            self.intensity**2
            * (length / np.pi)
            * (1.0 + 3.0 * (length * omega) ** 2)
            / (1.0 + (length * omega) ** 2) ** 2
        )
        d_omega = 2.0 * np.pi / self.extent
        amplitude = np.sqrt(2.0 * psd * d_omega)  # a_k cos(Omega_k x + phase_k), variance a^2 / 2
        amplitude[0] = 0.0  # no mean
        if n % 2 == 0:
            amplitude[-1] = 0.0  # the Nyquist term has no phase freedom
        phase = np.random.default_rng(self.seed).uniform(0.0, 2.0 * np.pi, omega.size)
        spectrum = 0.5 * n * amplitude * np.exp(1j * phase)
        object.__setattr__(self, "_values", np.fft.irfft(spectrum, n))

    @property
    def grid_step(self) -> float:
        return self.extent / self._values.size

    def vertical(self, x: np.ndarray) -> np.ndarray:
        period = self.extent
        position = np.mod(np.asarray(x, dtype=float), period) / self.grid_step
        lower = np.floor(position).astype(int)
        weight = position - lower
        values = self._values
        return (1.0 - weight) * values[lower % values.size] + weight * values[
            (lower + 1) % values.size
        ]


GustField = OneMinusCosineGust | SharpEdgedGust | DrydenTurbulence


@dataclass(frozen=True, slots=True)
class GustSample:
    """The gust field where the body origin has flown `distance` m: velocities at body points."""

    field: GustField
    distance: float

    def along_path(self, points: np.ndarray, alpha: float) -> np.ndarray:
        """X of body points (n, 3): X(t) - p . e_V."""
        return self.distance - (points[:, 0] * math.cos(alpha) + points[:, 2] * math.sin(alpha))

    def velocity(self, points: np.ndarray, alpha: float) -> np.ndarray:
        """Gust velocity (n, 3) in body axes at body points (n, 3)."""
        w = self.field.vertical(self.along_path(points, alpha))
        return w[:, None] * np.array([-math.sin(alpha), 0.0, math.cos(alpha)])

    def at(self, x_body: float) -> float:
        """w_g at a point x_body aft of the origin on the chord line (small angles)."""
        return float(self.field.vertical(np.array([self.distance - x_body]))[0])


def kussner(s: np.ndarray) -> np.ndarray:
    """Kussner's function (Sears and Sparks's approximation): the 2-D lift growth after a sharp-edged
    gust front reaches the leading edge, s the travel since then in semichords."""
    s = np.asarray(s, dtype=float)
    return np.where(s > 0.0, 1.0 - 0.5 * np.exp(-0.13 * s) - 0.5 * np.exp(-s), 0.0)


def wagner(s: np.ndarray) -> np.ndarray:
    """Wagner's function (Jones's approximation), s the travel in semichords."""
    s = np.asarray(s, dtype=float)
    return 1.0 - 0.165 * np.exp(-0.0455 * s) - 0.335 * np.exp(-0.3 * s)
