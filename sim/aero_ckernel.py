"""Biot-Savart kernels in C, compiled once through cffi and cached; numpy reference as fallback.

The lattice assembly evaluates some 10^4 point-segment pairs per geometry and the free wake some
10^5 per time step; numpy needs about 40 array passes per pair grid, C one. The C code is the same
formula as aerolang.sim.biot_savart (tests compare the two). If no C compiler is available the numpy
kernels are used and `ACCELERATED` is False.
"""

from __future__ import annotations

import os
import platform
import warnings
from importlib import resources
from pathlib import Path
from types import ModuleType

import numpy as np
from aerolang.sim import biot_savart

_KERNELS = ("aero_kernels.h", "aero_kernels.c")
_FLAGS = ("-O3", "-std=c99", "-fno-math-errno", "-fopenmp-simd", "-march=native")


def _cpu_fingerprint() -> str:
    """-march=native code is only valid on the CPU model it was built for."""
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return platform.machine() + platform.processor()
    return next(
        (line for line in text.splitlines() if line.startswith("flags")), platform.machine()
    )


def _cache_dir() -> Path:
    root = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(root) / "aerolang" / "kernels"


def _load_compiled() -> ModuleType | None:
    """Build the extension once per source version (cached, safe for parallel runs)."""
    try:
        from aerolang.toolchain.cffi_build import Extension, build_cached

        here = resources.files("aerolang.sim")
        files = {name: here.joinpath(name).read_bytes() for name in _KERNELS}
        extension = Extension(
            stem="_aero_kernel",
            cdef=files["aero_kernels.h"].decode(),
            preamble='#include "aero_kernels.h"',
            files=files,
            sources=("aero_kernels.c",),
            compile_args=_FLAGS,
            key=(_cpu_fingerprint(),),
        )
        return build_cached(extension, _cache_dir())
    except Exception as error:  # no compiler or unwritable cache: the numpy kernels remain
        warnings.warn(
            f"aerolang.sim: C Biot-Savart kernels not built ({error}); using the "
            "numpy kernels, about 20x slower",
            RuntimeWarning,
            stacklevel=2,
        )
        return None


_compiled = _load_compiled()
ACCELERATED = _compiled is not None


def segment_velocity(
    points: np.ndarray, a: np.ndarray, b: np.ndarray, core_radius: float, mirror: bool = False
) -> np.ndarray:
    """Same contract as biot_savart.segment_velocity."""
    if _compiled is None:
        return biot_savart.segment_velocity(points, a, b, core_radius, mirror)
    points, a, b = (np.ascontiguousarray(v, dtype=float).reshape(-1, 3) for v in (points, a, b))
    out = np.empty((points.shape[0], a.shape[0], 3))
    ffi, lib = _compiled.ffi, _compiled.lib
    lib.bs_segments(
        points.shape[0],
        ffi.from_buffer("double[]", points),
        a.shape[0],
        ffi.from_buffer("double[]", a),
        ffi.from_buffer("double[]", b),
        core_radius * core_radius,
        int(mirror),
        ffi.from_buffer("double[]", out),
    )
    return out


def semi_infinite_velocity(
    points: np.ndarray,
    a: np.ndarray,
    direction: np.ndarray,
    core_radius: float,
    mirror: bool = False,
) -> np.ndarray:
    """Same contract as biot_savart.semi_infinite_velocity."""
    if _compiled is None:
        return biot_savart.semi_infinite_velocity(points, a, direction, core_radius, mirror)
    points, a, direction = (
        np.ascontiguousarray(v, dtype=float).reshape(-1, 3) for v in (points, a, direction)
    )
    out = np.empty((points.shape[0], a.shape[0], 3))
    ffi, lib = _compiled.ffi, _compiled.lib
    lib.bs_semi_infinite(
        points.shape[0],
        ffi.from_buffer("double[]", points),
        a.shape[0],
        ffi.from_buffer("double[]", a),
        ffi.from_buffer("double[]", direction),
        core_radius * core_radius,
        int(mirror),
        ffi.from_buffer("double[]", out),
    )
    return out


def _as_points(v: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(v, dtype=float).reshape(-1, 3)


def ring_lattice_velocity(
    points: np.ndarray,
    rings: np.ndarray,
    core_radius: float,
    mirror: bool,
    steady_direction: np.ndarray | None = None,
) -> np.ndarray:
    """Velocity (P, n_r, n_s, 3) of each unit ring of the grid rings (n_r+1, n_s+1, 3); with
    steady_direction, the last row carries the steady wake (see biot_savart.ring_lattice_velocity)."""
    if _compiled is None:
        return biot_savart.ring_lattice_velocity(
            points, rings, core_radius, mirror, steady_direction
        )
    n_rows, n_cols = rings.shape[0] - 1, rings.shape[1] - 1
    points, flat = _as_points(points), _as_points(rings)
    direction = _as_points(np.zeros(3) if steady_direction is None else steady_direction)
    out = np.empty((points.shape[0], n_rows, n_cols, 3))
    ffi, lib = _compiled.ffi, _compiled.lib
    lib.bs_ring_lattice(
        points.shape[0],
        ffi.from_buffer("double[]", points),
        n_rows,
        n_cols,
        ffi.from_buffer("double[]", flat),
        int(steady_direction is not None),
        ffi.from_buffer("double[]", direction),
        core_radius * core_radius,
        int(mirror),
        ffi.from_buffer("double[]", out),
    )
    return out


def ring_field(
    points: np.ndarray, rings: np.ndarray, gamma: np.ndarray, core_radius: float, mirror: bool
) -> np.ndarray:
    """Velocity (P, 3) induced at points by the ring grid rings (n_r+1, n_s+1, 3) carrying the
    circulations gamma (n_r, n_s)."""
    if _compiled is None:
        return biot_savart.ring_field(points, rings, gamma, core_radius, mirror)
    n_rows, n_cols = rings.shape[0] - 1, rings.shape[1] - 1
    points, flat = _as_points(points), _as_points(rings)
    strengths = np.ascontiguousarray(gamma, dtype=float).reshape(-1)
    out = np.empty((points.shape[0], 3))
    ffi, lib = _compiled.ffi, _compiled.lib
    lib.bs_ring_field(
        points.shape[0],
        ffi.from_buffer("double[]", points),
        n_rows,
        n_cols,
        ffi.from_buffer("double[]", flat),
        ffi.from_buffer("double[]", strengths),
        core_radius * core_radius,
        int(mirror),
        ffi.from_buffer("double[]", out),
    )
    return out


def dense_lu_factor(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """LU factors (lu, pivots) of a square matrix in C, or None without the compiled kernels."""
    if _compiled is None:
        return None
    lu = np.array(matrix, dtype=float, order="C")
    pivots = np.empty(lu.shape[0], dtype=np.intc)
    ffi, lib = _compiled.ffi, _compiled.lib
    info = lib.dense_lu_factor(
        lu.shape[0], ffi.from_buffer("double[]", lu), ffi.from_buffer("int[]", pivots)
    )
    if info != 0:
        raise ArithmeticError(
            f"singular lattice influence matrix (zero pivot in column {info - 1})"
        )
    return lu, pivots


def dense_lu_solve(factors: tuple[np.ndarray, np.ndarray], rhs: np.ndarray) -> np.ndarray:
    """Solve with dense_lu_factor's factors; rhs (n,) or (n, k)."""
    lu, pivots = factors
    solution = np.array(rhs, dtype=float, order="C")
    ffi, lib = _compiled.ffi, _compiled.lib
    lib.dense_lu_solve(
        lu.shape[0],
        ffi.from_buffer("double[]", lu),
        ffi.from_buffer("int[]", pivots),
        1 if solution.ndim == 1 else solution.shape[1],
        ffi.from_buffer("double[]", solution),
    )
    return solution
