"""Run the simulator with single-threaded OpenBLAS, restoring the caller's setting afterwards.

The lattice and beam systems are tens of unknowns; OpenBLAS threads cannot speed them up, and on a
loaded machine their spin-waiting makes each small LU solve several times slower (measured: a 16 s
closed-loop run took 4.7 s single-threaded and 26.5 s with two threads at a load average of 5.7 on
2 cores). numpy and scipy each bundle their own OpenBLAS, so both are found among the loaded
libraries (Linux /proc/self/maps) and set through their exported thread-count functions. Where no
OpenBLAS is found (another BLAS, another OS) this does nothing.
"""

import ctypes
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

# (getter, setter) names exported by the OpenBLAS builds numpy and scipy ship, and by plain OpenBLAS.
_SYMBOLS = (
    ("scipy_openblas_get_num_threads64_", "scipy_openblas_set_num_threads64_"),
    ("scipy_openblas_get_num_threads", "scipy_openblas_set_num_threads"),
    ("openblas_get_num_threads64_", "openblas_set_num_threads64_"),
    ("openblas_get_num_threads", "openblas_set_num_threads"),
)


def _controls() -> tuple[tuple, ...]:
    maps = Path("/proc/self/maps")
    if not maps.exists():
        return ()
    paths = sorted(
        {
            line.split()[-1]
            for line in maps.read_text().splitlines()
            if "openblas" in line.lower() and line.rstrip().endswith(".so")
        }
    )
    controls = []
    for path in paths:
        library = ctypes.CDLL(path)
        for getter, setter in _SYMBOLS:
            if hasattr(library, getter) and hasattr(library, setter):
                controls.append((getattr(library, getter), getattr(library, setter)))
                break
    return tuple(controls)


@contextmanager
def single_threaded_blas() -> Iterator[None]:
    """Within the block every loaded OpenBLAS uses one thread."""
    controls = _controls()
    previous = [get() for get, _ in controls]
    for _, set_threads in controls:
        set_threads(1)
    try:
        yield
    finally:
        for (_, set_threads), count in zip(controls, previous):
            set_threads(count)
