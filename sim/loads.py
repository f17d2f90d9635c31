"""Values exchanged between the aerodynamic model and the rest of the simulator.

Sign conventions (body axes x aft, y starboard, z up; see planform.py):
- bending deflection w is positive up, twist phi is positive nose-up (a rotation about +y);
- lift is positive up, perpendicular to the freestream; induced drag positive along the freestream;
- moment_per_span is the pitching moment per unit span about the elastic axis, positive nose-up.
Spanwise distributions are given for the starboard half-wing, strip centres ordered root to tip; the
port half is its mirror image (symmetric flight).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, slots=True, eq=False)
class ElasticShape:
    """Structural deformation of the half-wing, given at beam nodes along the elastic axis.

    y_nodes  spanwise stations [m], strictly increasing from the root (0) to the tip
    w        bending deflection of the elastic axis [m], up positive
    phi      torsional twist [rad], nose-up positive (rotation of the section about the elastic axis)
    The lattice interpolates both linearly onto its panel corners; the mirror shape applies to the
    port wing. `None` in place of an ElasticShape means the rigid wing.
    """

    y_nodes: np.ndarray
    w: np.ndarray
    phi: np.ndarray

    def __post_init__(self) -> None:
        arrays = {}
        for name in ("y_nodes", "w", "phi"):
            value = np.array(getattr(self, name), dtype=float)
            if value.ndim != 1 or value.size < 2:
                raise ValueError(f"elastic.{name} must be a 1-D array of at least 2 nodes")
            value.flags.writeable = False
            arrays[name] = value
        y, w, phi = arrays["y_nodes"], arrays["w"], arrays["phi"]
        if not w.size == phi.size == y.size:
            raise ValueError(
                "elastic.w and elastic.phi must have one value per elastic.y_nodes station"
            )
        if not np.isfinite(y.sum() + w.sum() + phi.sum()):
            bad = next(name for name, value in arrays.items() if not np.all(np.isfinite(value)))
            raise ValueError(f"elastic.{bad} contains a non-finite value")
        if y[0] != 0.0 or not np.all(y[1:] > y[:-1]):
            raise ValueError("elastic.y_nodes must start at the root (0 m) and increase strictly")
        for name, value in arrays.items():
            object.__setattr__(self, name, value)

    def key(self) -> bytes:
        """Exact identity of the shape, for caching lattice geometry between equal shapes."""
        return self.y_nodes.tobytes() + self.w.tobytes() + self.phi.tobytes()


@dataclass(frozen=True, slots=True, eq=False)
class AeroLoads:
    """Aerodynamic loads of the whole wing, plus their spanwise distribution on the half-wing.

    CL, CDi             lift and induced-drag coefficients on the planform area of the whole wing
    lift, induced_drag  [N], whole wing
    area                reference area S [m^2] (planform area, undeformed)
    alpha               geometric angle of attack of the root chord to the freestream [rad]
    V, rho              airspeed [m/s] and air density [kg/m^3] of the solve
    y                   strip stations of the starboard half-wing [m], root to tip: where each strip's
                        control points sit and its values are sampled (the arithmetic strip centre
                        for uniform spacing, the cosine mid-angle station for cosine spacing)
    strip_width         spanwise width of each strip [m]
    chord               local chord at each strip centre [m]
    lift_per_span       q(y) [N/m], positive up
    moment_per_span     m(y) about the elastic axis [N*m/m], nose-up positive
    cl_local            sectional lift coefficient q / (0.5 rho V^2 c) [-]
    alpha_induced       induced angle [rad], downwash positive: drag_per_span = q * alpha_induced
    circulation         bound circulation of each strip (all chordwise panels summed) [m^2/s]
    elastic_axis        chord fraction of the elastic axis the moments refer to [-]
    drag_method         how induced drag was obtained ("trefftz" or "near-field")
    CDi_near_field      induced drag coefficient from Kutta-Joukowski on the bound vortices with the
                        velocity all vortices induce there (a cross-check of the Trefftz value; the
                        reported value itself for the free wake) [-]
    unsteady_lift_per_span  the free wake's share of lift_per_span from the unsteady Bernoulli
                        term rho dGamma/dt A n [N/m] (None for the steady lattice)
    """

    CL: float
    CDi: float
    lift: float
    induced_drag: float
    area: float
    alpha: float
    V: float
    rho: float
    y: np.ndarray
    strip_width: np.ndarray
    chord: np.ndarray
    lift_per_span: np.ndarray
    moment_per_span: np.ndarray
    cl_local: np.ndarray
    alpha_induced: np.ndarray
    circulation: np.ndarray
    elastic_axis: float
    drag_method: str
    CDi_near_field: float
    unsteady_lift_per_span: np.ndarray | None = None

    @property
    def lift_to_induced_drag(self) -> float:
        return self.lift / self.induced_drag if self.induced_drag > 0.0 else float("inf")


def check_flow(V: float, alpha: float, rho: float) -> None:
    """Reject non-physical flow conditions with an error naming the quantity."""
    if not np.isfinite(V) or V <= 0.0:
        raise ValueError(f"airspeed V must be a positive speed in m/s, got {V!r}")
    if not np.isfinite(rho) or rho <= 0.0:
        raise ValueError(f"air density rho must be positive in kg/m^3, got {rho!r}")
    if not np.isfinite(alpha) or abs(alpha) > np.radians(30.0):
        raise ValueError(f"angle of attack alpha must be within +-30 deg (radians), got {alpha!r}")
