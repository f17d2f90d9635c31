"""Biot-Savart law for straight vortex segments with a regularised core.

Unit circulation; u(p) = Gamma / (4 pi) * integral of dl x r / |r|^3 along the segment. The core is
the Scully (Vatistas n = 1) model: at a distance h from an infinite line the swirl speed is
Gamma h / (2 pi (h^2 + r_c^2)) instead of Gamma / (2 pi h), so the velocity stays finite on the
filament and tends to zero there (Vatistas, Kozel & Mih, Exp. Fluids 11, 1991). For a finite segment
a -> b the regularisation enters as |r1 x r2|^2 -> |r1 x r2|^2 + r_c^2 |r0|^2, which reduces to the
line profile above because |r1 x r2| = h |r0|.

Arrays are evaluated as (points, segments) grids with explicit components, which is markedly
faster in numpy than np.cross on (..., 3) stacks. These numpy functions are the reference for the C
kernels of aerolang.sim.aero_ckernel, which the solvers use when a compiler is available.

Ring grids: ring (i, j) has corners rings[i, j], rings[i, j+1], rings[i+1, j+1], rings[i+1, j],
traversed in that order, so a positive circulation on its leading edge (running +y) lifts the
wing. Rings are assembled from unique edges: spanwise S[i, j] = rings[i, j] -> rings[i, j+1] and
chordwise C[i, j] = rings[i, j] -> rings[i+1, j], ring(i, j) = S[i, j] - S[i+1, j] + C[i, j+1] -
C[i, j], so every shared edge is evaluated once.

Symmetry (`mirror`): for a half-wing, the port wing is the mirror image with mirrored flow; the
velocity it induces at p is M u(M p) with M = diag(1, -1, 1), u being the starboard wing's field.
"""

from __future__ import annotations

import numpy as np

_INV_4PI = 0.25 / np.pi
_TINY = 1.0e-30
MIRROR = np.array([1.0, -1.0, 1.0])


def _with_image(kernel, points: np.ndarray, mirror: bool, *args) -> np.ndarray:
    if not mirror:
        return kernel(points, *args)
    both = kernel(np.concatenate([points, points * MIRROR]), *args)
    return both[: points.shape[0]] + both[points.shape[0] :] * MIRROR


def segment_velocity(
    points: np.ndarray, a: np.ndarray, b: np.ndarray, core_radius: float, mirror: bool = False
) -> np.ndarray:
    """Velocity (P, S, 3) induced at points (P, 3) by unit-strength segments a -> b (S, 3 each)."""
    return _with_image(_segments, points, mirror, a, b, core_radius)


def _segments(points: np.ndarray, a: np.ndarray, b: np.ndarray, core_radius: float) -> np.ndarray:
    p = points[:, None, :]
    r1 = p - a[None, :, :]
    r2 = p - b[None, :, :]
    r0 = b - a
    r1x, r1y, r1z = r1[..., 0], r1[..., 1], r1[..., 2]
    r2x, r2y, r2z = r2[..., 0], r2[..., 1], r2[..., 2]
    cx = r1y * r2z - r1z * r2y
    cy = r1z * r2x - r1x * r2z
    cz = r1x * r2y - r1y * r2x
    n1 = np.sqrt(r1x * r1x + r1y * r1y + r1z * r1z) + _TINY
    n2 = np.sqrt(r2x * r2x + r2y * r2y + r2z * r2z) + _TINY
    r0x, r0y, r0z = r0[:, 0], r0[:, 1], r0[:, 2]
    along = r0x * (r1x / n1 - r2x / n2) + r0y * (r1y / n1 - r2y / n2) + r0z * (r1z / n1 - r2z / n2)
    denom = (
        cx * cx
        + cy * cy
        + cz * cz
        + core_radius * core_radius * (r0x * r0x + r0y * r0y + r0z * r0z)
    )
    scale = _INV_4PI * along / (denom + _TINY)
    return np.stack([cx * scale, cy * scale, cz * scale], axis=-1)


def semi_infinite_velocity(
    points: np.ndarray,
    a: np.ndarray,
    direction: np.ndarray,
    core_radius: float,
    mirror: bool = False,
) -> np.ndarray:
    """Velocity (P, S, 3) at points (P, 3) from unit lines starting at a (S, 3) running to infinity
    along the unit vector direction (3,)."""
    return _with_image(
        _semi_infinite, points, mirror, a, np.asarray(direction, dtype=float).ravel(), core_radius
    )


def _semi_infinite(
    points: np.ndarray, a: np.ndarray, direction: np.ndarray, core_radius: float
) -> np.ndarray:
    r = points[:, None, :] - a[None, :, :]
    rx, ry, rz = r[..., 0], r[..., 1], r[..., 2]
    dx, dy, dz = direction
    cx = dy * rz - dz * ry
    cy = dz * rx - dx * rz
    cz = dx * ry - dy * rx
    norm = np.sqrt(rx * rx + ry * ry + rz * rz) + _TINY
    scale = (
        _INV_4PI
        * (1.0 + (dx * rx + dy * ry + dz * rz) / norm)
        / (cx * cx + cy * cy + cz * cz + core_radius * core_radius + _TINY)
    )
    return np.stack([cx * scale, cy * scale, cz * scale], axis=-1)


def ring_lattice_velocity(
    points: np.ndarray,
    rings: np.ndarray,
    core_radius: float,
    mirror: bool,
    steady_direction: np.ndarray | None = None,
) -> np.ndarray:
    """Velocity (P, n_r, n_s, 3) at points (P, 3) of each unit ring of the grid rings
    (n_r+1, n_s+1, 3). With steady_direction, the last row carries its steady wake: its rear edges
    are cancelled by the wake, which leaves lines from the last ring-node row to infinity along
    steady_direction (a horseshoe whose legs continue the chordwise ring edges)."""
    n_rows, n_cols = rings.shape[0] - 1, rings.shape[1] - 1
    n_p = points.shape[0]
    span_rows = rings if steady_direction is None else rings[:-1]
    a = np.concatenate([span_rows[:, :-1].reshape(-1, 3), rings[:-1, :].reshape(-1, 3)])
    b = np.concatenate([span_rows[:, 1:].reshape(-1, 3), rings[1:, :].reshape(-1, 3)])
    u = segment_velocity(points, a, b, core_radius, mirror)
    n_span_edges = span_rows.shape[0] * n_cols
    span = u[:, :n_span_edges].reshape(n_p, span_rows.shape[0], n_cols, 3)
    chord = u[:, n_span_edges:].reshape(n_p, n_rows, n_cols + 1, 3)
    velocity = span[:, :n_rows] + chord[:, :, 1:] - chord[:, :, :-1]
    velocity[:, : span.shape[1] - 1] -= span[:, 1:]
    if steady_direction is not None:
        legs = semi_infinite_velocity(points, rings[-1], steady_direction, core_radius, mirror)
        velocity[:, -1] += legs[:, 1:] - legs[:, :-1]
    return velocity


def ring_field(
    points: np.ndarray, rings: np.ndarray, gamma: np.ndarray, core_radius: float, mirror: bool
) -> np.ndarray:
    """Velocity (P, 3) induced at points by the ring grid rings (n_r+1, n_s+1, 3) carrying the
    circulations gamma (n_r, n_s)."""
    unit = ring_lattice_velocity(points, rings, core_radius, mirror)
    return np.einsum("pijk,ij->pk", unit, gamma)
