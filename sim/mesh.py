"""Vortex lattice on the deformed camber surface of the wing.

Panels follow the camber surface z = c(y) * zc(x/c) of sim/camber.py. The elastic shape rotates each
section about the elastic axis by its twist (nose-up) and lifts it by the bending deflection, so
twist changes the incidence and bending changes the geometry (dihedral, lift direction).

Vortex rings follow Katz & Plotkin (Low-Speed Aerodynamics, 2nd ed., sec. 12.3 and 13.12): the
leading segment of each ring lies on the quarter chord of its panel, the trailing segment on the
quarter chord of the panel behind; the last row's trailing segment lies a quarter panel chord behind
the trailing edge, where the wake starts. Collocation points are at the three-quarter chord of each
panel; their normals follow the local camber slope there and the spanwise panel edge.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from aerolang.sim.camber import camber_line, camber_slope
from aerolang.sim.loads import ElasticShape
from aerolang.sim.planform import Planform

SPACINGS = ("cosine", "cosine_tips_root", "uniform")
CHORD_SPACINGS = ("cosine", "uniform")
ELASTIC_GEOMETRIES = ("exact", "linearised")
NORMALS = ("camber_slope", "panel")
SPAN_CONTROLS = ("lan", "middle")
WAKE_LEGS = ("planar", "freestream")
FORCES = ("freestream", "local")
SHAPE_SPAN_TOLERANCE = 0.01
"""Relative mismatch allowed between the elastic shape's last station and the semi-span."""


@dataclass(frozen=True, slots=True)
class LatticeSettings:
    """Discretisation of the wing.

    n_span         spanwise panels on the whole wing (even; the half-wing model uses n_span / 2)
    n_chord        chordwise panels
    span_spacing   "cosine": full-span cosine spacing, clustered at the tips only (per half wing
                   the sine law y = s sin(pi k / 2n)); "cosine_tips_root": cosine spacing on each
                   half wing, clustered at the tip and at the root, y = s (1 - cos(pi k / n)) / 2
                   (the peers' per-section "cosine"); "uniform"
    chord_spacing  "cosine" (cluster at leading and trailing edge) or "uniform"
    symmetric      model the starboard half and its mirror image (True) or the whole wing (False)
    core_size      vortex core radius of the Scully (Vatistas n = 1) regularisation as a fraction
                   of the lattice's smallest panel dimension (spanwise width or chordwise length)
                   [-], in (0, 0.5]: the core only removes the singularity on a filament's own
                   line, and scaled with the panel it stays as small against every panel as the
                   mesh is refined (a fixed radius drifts the near-field drag on fine meshes)
    elastic_geometry  "exact": an elastic shape moves the lattice (new influence matrix per shape);
                   "linearised": it turns the control-point normals only, reusing the rigid
                   wing's factorisation (first order in the deflection, much faster)
    normals        "camber_slope": from the exact camber slope at the control point (default);
                   "panel": from the panel diagonals (AeroSandbox's and pterasoftware's convention,
                   kept to compare with them on equal terms)
    span_control   "lan": control points at the cosine mid angle on cosine meshes (default);
                   "middle": at the strip middle (the peers' convention)
    wake_legs      steady lattice: the trailing legs run to infinity in the chord plane of the
                   root along +x ("planar", default; the lattice is then independent of alpha) or
                   along the freestream ("freestream", rebuilt per angle of attack)
    forces         steady lattice: Kutta-Joukowski on the bound edges with the freestream
                   ("freestream", default: lift per span rho V Gamma) or with the local velocity,
                   freestream plus all induced velocities ("local", as the peers compute it)
    """

    n_span: int = 20
    n_chord: int = 4
    span_spacing: str = "cosine"
    chord_spacing: str = "uniform"
    symmetric: bool = True
    core_size: float = 0.01
    elastic_geometry: str = "exact"
    normals: str = "camber_slope"
    span_control: str = "lan"
    wake_legs: str = "planar"
    forces: str = "freestream"

    def __post_init__(self) -> None:
        if not isinstance(self.n_span, int) or self.n_span < 2 or self.n_span % 2:
            raise ValueError(f"lattice.n_span must be an even integer >= 2, got {self.n_span!r}")
        if not isinstance(self.n_chord, int) or self.n_chord < 1:
            raise ValueError(f"lattice.n_chord must be a positive integer, got {self.n_chord!r}")
        if isinstance(self.core_size, bool) or not isinstance(self.core_size, (int, float)):
            raise ValueError(f"lattice.core_size must be a number, got {self.core_size!r}")
        if not np.isfinite(self.core_size) or not 0.0 < self.core_size <= 0.5:
            raise ValueError(
                "lattice.core_size must be a fraction of the smallest panel in (0, 0.5] "
                f"(0 leaves the kernel singular on a filament's own line), got {self.core_size!r}"
            )
        for name, allowed in (
            ("span_spacing", SPACINGS),
            ("chord_spacing", CHORD_SPACINGS),
            ("elastic_geometry", ELASTIC_GEOMETRIES),
            ("normals", NORMALS),
            ("span_control", SPAN_CONTROLS),
            ("wake_legs", WAKE_LEGS),
            ("forces", FORCES),
        ):
            if getattr(self, name) not in allowed:
                raise ValueError(
                    f"lattice.{name} must be one of {allowed}, got {getattr(self, name)!r}"
                )

    @property
    def modelled_span_panels(self) -> int:
        return self.n_span // 2 if self.symmetric else self.n_span


@dataclass(frozen=True, slots=True, eq=False)
class Lattice:
    """Arrays of one lattice geometry; index order is (chordwise i, spanwise j[, xyz]).

    corners      panel corner points (n_c+1, n_s+1, 3) on the deformed camber surface [m]
    rings        vortex-ring corner points (n_c+1, n_s+1, 3) [m]
    collocation  control points (n_c, n_s, 3) [m]
    normals      unit normals (n_c, n_s, 3), upward for the undeformed wing
    strip_y      spanwise node stations (n_s+1,) of the undeformed lattice [m]
    elastic_axis points of the deformed elastic axis at the strip centres (n_s, 3) [m]
    symmetric    True if the lattice is the starboard half of a mirrored pair
    core_radius  the Scully core radius of its filaments [m] (settings.core_size x the smallest
                 panel dimension of the undeformed lattice)
    """

    corners: np.ndarray
    rings: np.ndarray
    collocation: np.ndarray
    normals: np.ndarray
    strip_y: np.ndarray
    elastic_axis: np.ndarray
    symmetric: bool
    core_radius: float

    @property
    def shape(self) -> tuple[int, int]:
        return self.normals.shape[0], self.normals.shape[1]


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b over the last axis (np.cross costs several times more on these small arrays)."""
    ax, ay, az = a[..., 0], a[..., 1], a[..., 2]
    bx, by, bz = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx], axis=-1)


def _full_span_stations(settings: LatticeSettings) -> tuple[np.ndarray, np.ndarray]:
    """Panel edges (n+1,) and Lan control stations (n,) of the whole wing, unit semi-span."""
    n = settings.n_span
    if settings.span_spacing == "cosine":
        t = np.pi * np.arange(n + 1) / n
        edges = -np.cos(t)
        control = -np.cos(0.5 * (t[:-1] + t[1:]))
    elif settings.span_spacing == "cosine_tips_root":
        t = np.pi * np.arange(n // 2 + 1) / (n // 2)
        half_edges = 0.5 * (1.0 - np.cos(t))
        half_control = 0.5 * (1.0 - np.cos(0.5 * (t[:-1] + t[1:])))
        edges = np.concatenate([-half_edges[::-1], half_edges[1:]])
        control = np.concatenate([-half_control[::-1], half_control])
    else:
        edges = 2.0 * np.arange(n + 1) / n - 1.0
        control = 0.5 * (edges[:-1] + edges[1:])
    edges[n // 2] = 0.0
    return edges, control


def spanwise_stations(semi_span: float, settings: LatticeSettings) -> np.ndarray:
    """Panel edge stations y [m]; the half-wing stations equal the starboard half of the full ones."""
    full = semi_span * _full_span_stations(settings)[0]
    n = settings.n_span
    return full[n // 2 :] if settings.symmetric else full


def spanwise_collocation_fraction(settings: LatticeSettings) -> np.ndarray:
    """Where each strip's control point sits between its edges, as a fraction of the strip width.

    With cosine spacing the control points sit at the cosine of the mid angle, y = -s cos((t_k +
    t_k+1) / 2) (per half wing for "cosine_tips_root"), not at the arithmetic middle; this is the
    placement that makes the discrete lattice converge fast (Lan's quasi-vortex-lattice rule, J.
    Aircraft 11, 1974; James, AIAA J. 10, 1972). Uniform spacing uses the middle.
    """
    n = settings.n_span
    if settings.span_spacing != "uniform" and settings.span_control == "lan":
        edges, control = _full_span_stations(settings)
        fraction = (control - edges[:-1]) / np.diff(edges)
    else:
        fraction = np.full(n, 0.5)
    return fraction[n // 2 :] if settings.symmetric else fraction


def chordwise_stations(settings: LatticeSettings) -> np.ndarray:
    """Panel edge stations x/c in [0, 1]."""
    k = np.arange(settings.n_chord + 1) / settings.n_chord
    return 0.5 * (1.0 - np.cos(np.pi * k)) if settings.chord_spacing == "cosine" else k


@dataclass(frozen=True, slots=True, eq=False)
class _Template:
    """The parts of a lattice that depend only on the settings and the camber (cached)."""

    unit_y: np.ndarray  # spanwise stations for a unit semi-span
    fraction: np.ndarray  # control-point fraction of each strip
    xc: np.ndarray  # chordwise stations x/c
    zc: np.ndarray  # camber line z/c at xc
    control_slope: np.ndarray  # camber slope at the control points' x/c, (n_c, 1)


@functools.lru_cache(maxsize=64)
def _template(settings: LatticeSettings, eta: float) -> _Template:
    xc = chordwise_stations(settings)
    xc_control = xc[:-1] + 0.75 * np.diff(xc)
    return _Template(
        spanwise_stations(1.0, settings),
        spanwise_collocation_fraction(settings),
        xc,
        camber_line(eta, xc),
        camber_slope(eta, xc_control)[:, None],
    )


def build_lattice(
    planform: Planform, eta: float, settings: LatticeSettings, elastic: ElasticShape | None = None
) -> Lattice:
    template = _template(settings, float(eta))
    y = template.unit_y * planform.semi_span
    y_abs = np.abs(y)
    chord = planform.chord(y)
    x_ea = planform.spar_x(y)
    # x relative to the elastic axis and camber height, (n_c+1, n_s+1)
    dx_ea = template.xc[:, None] * chord - planform.elastic_axis * chord
    z = template.zc[:, None] * chord
    corners = np.empty(dx_ea.shape + (3,))
    corners[..., 1] = y
    t = template.fraction[:, None]
    y_control = y_abs[:-1] + template.fraction * (y_abs[1:] - y_abs[:-1])
    if elastic is None:
        corners[..., 0] = x_ea + dx_ea
        corners[..., 2] = z
        cos_c, sin_c = 1.0, 0.0
        w_mid = np.zeros(y.size - 1)
    else:
        stations = elastic_stations(planform, elastic)
        w_nodes = np.interp(y_abs, stations, elastic.w)
        phi_nodes = np.interp(y_abs, stations, elastic.phi)
        cos_phi, sin_phi = np.cos(phi_nodes), np.sin(phi_nodes)
        corners[..., 0] = x_ea + dx_ea * cos_phi + z * sin_phi
        corners[..., 2] = z * cos_phi - dx_ea * sin_phi + w_nodes
        phi_control = np.interp(y_control, stations, elastic.phi)
        cos_c, sin_c = np.cos(phi_control), np.sin(phi_control)
        w_mid = np.interp(0.5 * (y_abs[:-1] + y_abs[1:]), stations, elastic.w)

    rings = corners.copy()
    rings[:-1] += 0.25 * (corners[1:] - corners[:-1])
    rings[-1] += 0.25 * (corners[-1] - corners[-2])

    fore = corners[:-1, :-1] + t * (corners[:-1, 1:] - corners[:-1, :-1])
    aft = corners[1:, :-1] + t * (corners[1:, 1:] - corners[1:, :-1])
    collocation = 0.25 * fore + 0.75 * aft
    # Normal from the exact camber slope at the control point (not the panel's mean slope): with
    # the 1/4-3/4 rule this reproduces thin-aerofoil camber lift already with a few panels.
    slope = template.control_slope
    tx = cos_c + slope * sin_c
    tz = slope * cos_c - sin_c
    span = 0.25 * (corners[:-1, 1:] - corners[:-1, :-1]) + 0.75 * (
        corners[1:, 1:] - corners[1:, :-1]
    )
    normals = np.empty(span.shape)
    normals[..., 0] = -tz * span[..., 1]
    normals[..., 1] = tz * span[..., 0] - tx * span[..., 2]
    normals[..., 2] = tx * span[..., 1]
    if settings.normals == "panel":
        normals = cross(corners[1:, 1:] - corners[:-1, :-1], corners[:-1, 1:] - corners[1:, :-1])
    normals /= np.sqrt(np.einsum("...k,...k->...", normals, normals))[..., None]

    axis = np.empty((y.size - 1, 3))
    axis[:, 1] = 0.5 * (y[:-1] + y[1:])
    axis[:, 0] = planform.spar_x(axis[:, 1])
    axis[:, 2] = w_mid
    smallest = min(float(np.min(np.diff(y))), float(np.min(np.diff(template.xc)) * np.min(chord)))
    core = settings.core_size * smallest
    return Lattice(corners, rings, collocation, normals, y, axis, settings.symmetric, core)


def elastic_stations(planform: Planform, elastic: ElasticShape) -> np.ndarray:
    """The beam spans the wing: its stations mapped onto the current semi-span [m]."""
    reach = elastic.y_nodes[-1]
    if abs(reach - planform.semi_span) > SHAPE_SPAN_TOLERANCE * planform.semi_span:
        raise ValueError(
            f"elastic.y_nodes ends at {reach:.4f} m but the semi-span is {planform.semi_span:.4f} m"
        )
    return elastic.y_nodes * (planform.semi_span / reach)


def linearised_normals(lattice: Lattice, planform: Planform, elastic: ElasticShape) -> np.ndarray:
    """Control-point normals (n_c, n_s, 3) of the rigid lattice turned by the elastic shape: nose-up
    by the local twist (about y), then tip-up by the local bending slope dw/dy (about x)."""
    stations = elastic_stations(planform, elastic)
    y_control = lattice.collocation[0, :, 1]
    twist = np.interp(np.abs(y_control), stations, elastic.phi)
    slope = np.interp(
        np.abs(y_control),
        0.5 * (stations[1:] + stations[:-1]),
        np.diff(elastic.w) / np.diff(stations),
    ) * np.sign(y_control)
    n = lattice.normals
    cos_t, sin_t, cos_b, sin_b = np.cos(twist), np.sin(twist), np.cos(slope), np.sin(slope)
    turned = np.empty_like(n)
    turned[..., 0] = n[..., 0] * cos_t + n[..., 2] * sin_t
    nz = n[..., 2] * cos_t - n[..., 0] * sin_t
    turned[..., 1] = n[..., 1] * cos_b - nz * sin_b
    turned[..., 2] = n[..., 1] * sin_b + nz * cos_b
    return turned
