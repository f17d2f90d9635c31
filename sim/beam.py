"""Cantilever Euler-Bernoulli wing beam: bending (EI w'')'' = q and torsion (GJ phi')' = -m.

The half-wing spar is a cantilever clamped at the symmetry plane (y = 0) and free at the tip
(y = L). Both equations are discretised with second-order central finite differences on a
uniform grid of `n_elements` elements; the boundary conditions use ghost nodes so they are
second-order too:

- root, bending: w(0) = 0 and w'(0) = 0        -> w[-1] = w[1]
- tip, bending:  M(L) = EI w''(L) = 0           -> w[N+1] = 2 w[N] - w[N-1]
                 V(L) = (EI w'')'(L) = 0        -> M[N+1] = M[N-1]
- root, torsion: phi(0) = 0
- tip, torsion:  T(L) = GJ phi'(L) = 0          -> phi[N+1] = phi[N-1]

Bending is a pentadiagonal and torsion a tridiagonal system; they are stacked block-diagonally and
solved by one `scipy.linalg.solve_banded` call (no dense matrix is formed or factorised).

Sign conventions: y spanwise outboard, w positive up, q the upward line load (N/m), phi the
nose-up twist about the elastic axis (rad), m the nose-up torque per span (N m/m). The torsion
equation GJ phi'' = -m is the equilibrium of the torque carried by the spar, T' = -m with
T = GJ phi': a nose-up torque twists the section nose up.
"""

from dataclasses import dataclass
from math import pi

import numpy as np
import scipy.linalg
import scipy.sparse


@dataclass(frozen=True, slots=True)
class TubeSpar:
    """A thin-walled circular tube spar; the wing's stiffness is the spar's alone.

    Defaults: a pultruded unidirectional carbon-fibre tube, 8 mm outside and 6 mm inside
    diameter (a common hobby/UAV spar for a 1 m, 1.25 kg wing). E = 125 GPa is the axial modulus
    of a ~60 % fibre-volume T700-class pultrusion (fibre 230 GPa x 0.6, less matrix losses); G =
    5 GPa is the in-plane shear modulus G12 of the same unidirectional laminate, which is what
    resists torsion in a UD tube. Foam core and skins are ignored: the wing is modelled at its
    most flexible.
    """

    outer_diameter: float = 0.008  # m
    inner_diameter: float = 0.006  # m
    youngs_modulus: float = 125e9  # Pa
    shear_modulus: float = 5.0e9  # Pa

    @property
    def second_moment(self) -> float:
        """I = pi (D^4 - d^4) / 64, m^4."""
        return pi * (self.outer_diameter**4 - self.inner_diameter**4) / 64.0

    @property
    def bending_stiffness(self) -> float:
        """EI, N m^2."""
        return self.youngs_modulus * self.second_moment

    @property
    def torsional_stiffness(self) -> float:
        """GJ with the polar moment J = 2 I of a circular tube, N m^2."""
        return self.shear_modulus * 2.0 * self.second_moment


@dataclass(frozen=True, slots=True)
class BeamResponse:
    """Nodal solution of the cantilever, root (index 0) to tip (index -1)."""

    y: np.ndarray  # node stations, m
    deflection: np.ndarray  # w, m, positive up
    slope: np.ndarray  # w' (bending slope), rad
    twist: np.ndarray  # phi, rad, positive nose up

    @property
    def tip_deflection(self) -> float:
        return float(self.deflection[-1])

    @property
    def tip_twist(self) -> float:
        return float(self.twist[-1])


def _to_banded(matrix: scipy.sparse.spmatrix, lower: int, upper: int) -> np.ndarray:
    """Diagonal-ordered form `ab[upper + i - j, j] = a[i, j]` expected by solve_banded."""
    n = matrix.shape[0]
    banded = np.zeros((lower + upper + 1, n))
    for offset in range(-lower, upper + 1):
        diagonal = matrix.diagonal(offset)
        if offset >= 0:
            banded[upper - offset, offset:] = diagonal
        else:
            banded[upper - offset, : n + offset] = diagonal
    return banded


def _nodal(value: float | np.ndarray, n_nodes: int, name: str) -> np.ndarray:
    array = np.broadcast_to(np.asarray(value, dtype=float), (n_nodes,)).copy()
    if not np.all(np.isfinite(array)) or np.any(array <= 0.0):
        raise ValueError(f"{name} must be finite and positive at every node")
    return array


@dataclass(frozen=True, slots=True)
class CantileverBeam:
    """The assembled finite-difference operators of one beam length; build with `create`.

    Bending (unknowns w[1..N]) and torsion (phi[1..N]) are independent, so they are stored as one
    block-diagonal banded matrix of bandwidth (2, 2) and solved together by one solve_banded call.
    """

    y: np.ndarray  # node stations 0 .. L, m
    banded: np.ndarray  # (5, 2N): pentadiagonal bending block, then tridiagonal torsion block

    @classmethod
    def create(
        cls,
        length: float,
        n_elements: int,
        bending_stiffness: float | np.ndarray,
        torsional_stiffness: float | np.ndarray,
    ) -> "CantileverBeam":
        """Assemble for a beam of `length` m; stiffnesses are scalars or nodal arrays (N m^2)."""
        if not length > 0.0:
            raise ValueError("beam length must be positive")
        if n_elements < 4:
            raise ValueError("the beam needs at least 4 elements")
        n = n_elements
        h = length / n
        y = np.linspace(0.0, length, n + 1)
        ei = _nodal(bending_stiffness, n + 1, "bending stiffness EI")
        gj = _nodal(torsional_stiffness, n + 1, "torsional stiffness GJ")
        banded = np.zeros((5, 2 * n))
        banded[:, :n] = _bending_operator(ei, h)
        banded[1:4, n:] = _torsion_operator(gj, h)
        return cls(y, banded)

    def with_length(self, length: float) -> "CantileverBeam":
        """The same beam (same nodal stiffnesses) stretched to `length` m.

        On a uniform grid h = L / N, so the operators scale exactly as L^-4 (bending) and L^-2
        (torsion); a telescoping wing needs no re-assembly when its span changes.
        """
        scale = length / self.y[-1]
        n = self.y.size - 1
        banded = self.banded.copy()
        banded[:, :n] /= scale**4
        banded[:, n:] /= scale**2
        return CantileverBeam(self.y * scale, banded)

    def solve_forces(self, forces: np.ndarray, torques: np.ndarray) -> BeamResponse:
        """The response to generalised nodal forces (N) and torques (N m), e.g. work-equivalent
        loads (`hat_integrals`); the root entries go straight into the clamp.

        Each finite-difference node equation is the equilibrium of its tributary length (h inside,
        h / 2 at the free tip), so nodal force F_i is the line load F_i / tributary there; the
        discrete root moment is then exactly sum F_i y_i and the root force sum F_i.
        """
        share = tributary_lengths(self.y)
        return self.solve(np.asarray(forces) / share, np.asarray(torques) / share)

    def solve(self, line_load: np.ndarray, torque_per_span: np.ndarray) -> BeamResponse:
        """Deflection, slope and twist at the nodes for the nodal upward line load q (N/m) and
        nose-up torque per span m (N m/m)."""
        n = self.y.size - 1
        rhs = np.empty(2 * n)
        rhs[:n] = np.asarray(line_load, dtype=float)[1:]
        rhs[n:] = -np.asarray(torque_per_span, dtype=float)[1:]
        solution = scipy.linalg.solve_banded((2, 2), self.banded, rhs, check_finite=False)
        w = np.concatenate([[0.0], solution[:n]])
        phi = np.concatenate([[0.0], solution[n:]])
        return BeamResponse(self.y, w, nodal_slope(self.y, w), phi)


def _bending_operator(ei: np.ndarray, h: float) -> np.ndarray:
    """Banded D2 . diag(EI) . D2 on the unknowns w[1..N] with the ghost-node conditions."""
    n = ei.size - 1
    # Curvature at nodes 0..N from w[1..N]: w[-1] = w[1] at the root, w[N+1] from M(N) = 0.
    rows = np.arange(n + 1)
    curvature = scipy.sparse.lil_matrix((n + 1, n))
    curvature[0, 0] = 2.0  # (w[-1] - 2 w[0] + w[1]) with w[-1] = w[1], w[0] = 0
    interior = rows[1:n]
    curvature[interior, interior - 1] = -2.0
    curvature[interior[1:], interior[1:] - 2] = 1.0
    curvature[interior, interior] = 1.0
    # Row N (tip) stays zero: the ghost node makes the tip moment vanish identically.
    moment = scipy.sparse.diags(ei) @ curvature.tocsr()
    # Node equations 1..N: M[i-1] - 2 M[i] + M[i+1], with M[N+1] = M[N-1] (zero tip shear).
    second = scipy.sparse.lil_matrix((n, n + 1))
    eqs = np.arange(n)
    second[eqs, eqs] = 1.0
    second[eqs, eqs + 1] = -2.0
    second[eqs[:-1], eqs[:-1] + 2] = 1.0
    second[n - 1, n - 1] += 1.0
    operator = (second.tocsr() @ moment) / h**4
    return _to_banded(operator.tocsr(), 2, 2)


def _torsion_operator(gj: np.ndarray, h: float) -> np.ndarray:
    """Banded (GJ phi')' on the unknowns phi[1..N], GJ averaged to the half nodes."""
    n = gj.size - 1
    half = 0.5 * (gj[:-1] + gj[1:])  # GJ[i + 1/2], i = 0..N-1
    main = np.empty(n)
    main[:-1] = -(half[:-1] + half[1:])
    main[-1] = -2.0 * half[-1]  # ghost phi[N+1] = phi[N-1] mirrors GJ[N-1/2]
    upper = half[1:].copy()
    lower = half[1:].copy()
    lower[-1] = 2.0 * half[-1]
    operator = scipy.sparse.diags([lower, main, upper], [-1, 0, 1]) / h**2
    return _to_banded(operator.tocsr(), 1, 1)


def nodal_slope(y: np.ndarray, w: np.ndarray) -> np.ndarray:
    """w' at the nodes of a uniform grid: central differences with the ghost nodes w[-1] = w[1]
    (clamped root) and w[N+1] = 2 w[N] - w[N-1] (zero tip moment)."""
    h = y[1] - y[0]
    slope = np.empty_like(w)
    slope[0] = 0.0
    slope[1:-1] = (w[2:] - w[:-2]) / (2.0 * h)
    slope[-1] = (w[-1] - w[-2]) / h
    return slope


def tributary_lengths(y: np.ndarray) -> np.ndarray:
    """Length each node of a grid stands for: half of each neighbouring element (h/2 at the ends)."""
    share = np.zeros_like(y, dtype=float)
    h = np.diff(y)
    share[:-1] += 0.5 * h
    share[1:] += 0.5 * h
    return share


def hat_values(nodes: np.ndarray, points: np.ndarray) -> np.ndarray:
    """N_i(points) of the piecewise-linear hat functions on `nodes`, shape (points, nodes); points
    outside the nodes take the end values."""
    points = np.clip(np.asarray(points, dtype=float), nodes[0], nodes[-1])
    h = np.diff(nodes)
    element = np.clip(np.searchsorted(nodes, points, side="right") - 1, 0, h.size - 1)
    t = (points - nodes[element]) / h[element]
    values = np.zeros((points.size, nodes.size))
    rows = np.arange(points.size)
    values[rows, element] = 1.0 - t
    values[rows, element + 1] += t
    return values


def hat_integrals(nodes: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """W[i, j] = integral of the hat function N_i over [edges[j], edges[j+1]], shape (nodes, strips).

    For a load constant on each strip, F = W q are its work-equivalent nodal forces: the hats sum
    to one and reproduce y, so sum F = integral q dy and sum F_i y_i = integral q y dy exactly.
    """
    antiderivative = _hat_antiderivative(nodes, np.clip(edges, nodes[0], nodes[-1]))
    return np.diff(antiderivative, axis=0).T


def _hat_antiderivative(nodes: np.ndarray, points: np.ndarray) -> np.ndarray:
    """A[p, i] = integral from nodes[0] to points[p] of N_i, exact (piecewise quadratic)."""
    h = np.diff(nodes)
    element = np.clip(np.searchsorted(nodes, points, side="right") - 1, 0, h.size - 1)
    t = (points - nodes[element]) / h[element]
    whole = np.zeros((nodes.size, nodes.size))  # whole[k, i]: integral of N_i up to node k
    for k in range(1, nodes.size):
        whole[k] = whole[k - 1]
        whole[k, k - 1] += 0.5 * h[k - 1]
        whole[k, k] += 0.5 * h[k - 1]
    result = whole[element].copy()
    rows = np.arange(points.size)
    result[rows, element] += h[element] * (t - 0.5 * t * t)
    result[rows, element + 1] += h[element] * 0.5 * t * t
    return result
