"""Dense LU factorisation of lattice influence matrices.

The compiled kernel is used when available: OpenBLAS runs LAPACK's getrs (through trsm) on its
thread pool even for a 40 x 40 system, and waking the pool costs milliseconds on a loaded machine
for a solve that needs microseconds (measured: 10 ms against 5 us per solve). Without a compiler,
LAPACK through scipy is the fallback.
"""

from dataclasses import dataclass

import numpy as np
from aerolang.sim import aero_ckernel
from scipy.linalg import lapack


@dataclass(frozen=True, slots=True, eq=False)
class LUFactors:
    lu: np.ndarray
    pivots: np.ndarray
    compiled: bool  # from aero_ckernel (row-major) or from LAPACK


def lu_factor(matrix: np.ndarray) -> LUFactors:
    """LU factors of a lattice influence matrix (partial pivoting)."""
    factors = aero_ckernel.dense_lu_factor(matrix)
    if factors is not None:
        return LUFactors(*factors, compiled=True)
    lu, pivots, info = lapack.dgetrf(matrix)
    if info != 0:
        raise ArithmeticError(f"singular lattice influence matrix (LAPACK dgetrf info {info})")
    return LUFactors(lu, pivots, compiled=False)


def lu_solve(factors: LUFactors, rhs: np.ndarray) -> np.ndarray:
    """Solution of A x = rhs for rhs (n,) or (n, k)."""
    if factors.compiled:
        return aero_ckernel.dense_lu_solve((factors.lu, factors.pivots), rhs)
    solution, info = lapack.dgetrs(factors.lu, factors.pivots, rhs)
    if info != 0:
        raise ArithmeticError(f"lattice solve failed (LAPACK dgetrs info {info})")
    return solution
