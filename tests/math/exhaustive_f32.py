"""Exhaustive binary32 campaign (not part of `make test`; minutes per function):

    .venv/bin/python tests/math/exhaustive_f32.py [stride] [function ...]

runs exhaustive_f32.c over every finite binary32 argument (or every stride-th bit pattern),
then settles each difference from the long double reference with mpmath at 160 bits and
prints how many aero_*f results are not correctly rounded."""

import struct
import subprocess
import sys
import tempfile
from pathlib import Path

import mpmath
import numpy as np
from aerolang.ir import portable_math as pm

HERE = Path(__file__).resolve().parent
RUNTIME = HERE.parents[1] / "runtime_c"
FUNCTIONS = ("expf", "logf", "sinf", "cosf", "atanf", "asinf", "acosf", "tanf")
MP = {
    "sinf": mpmath.sin,
    "cosf": mpmath.cos,
    "tanf": mpmath.tan,
    "asinf": mpmath.asin,
    "acosf": mpmath.acos,
    "atanf": mpmath.atan,
    "expf": mpmath.exp,
    "logf": mpmath.log,
}


def _f32(bits: int) -> float:
    return struct.unpack("<f", struct.pack("<I", bits))[0]


def _correctly_rounded(name: str, x: float) -> float:
    """The binary32 nearest to f(x) (ties cannot occur for these transcendental values)."""
    with mpmath.workprec(160):
        exact = MP[name](mpmath.mpf(x))
        lo = float(np.float32(float(exact)))  # within one binary32 step of the answer
        candidates = [
            float(np.nextafter(np.float32(lo), np.float32(-np.inf))),
            lo,
            float(np.nextafter(np.float32(lo), np.float32(np.inf))),
        ]
        return min(candidates, key=lambda c: abs(mpmath.mpf(c) - exact))


def main(argv: list[str]) -> int:
    stride = int(argv[0], 0) if argv else 1
    names = argv[1:] or list(FUNCTIONS)
    with tempfile.TemporaryDirectory() as tmp:
        exe = Path(tmp) / "exhaustive_f32"
        subprocess.run(
            [
                "gcc",
                "-std=c99",
                "-O2",
                "-ffp-contract=off",
                f"-I{RUNTIME}",
                str(HERE / "exhaustive_f32.c"),
                str(RUNTIME / "aero_math.c"),
                "-lm",
                "-o",
                str(exe),
            ],
            check=True,
        )
        for name in names:
            out = subprocess.run(
                [str(exe), name, str(stride)], capture_output=True, text=True, check=True
            ).stdout
            lines = out.splitlines()
            summary = lines[-1]
            misrounded = []
            for line in lines[:-1]:
                x = _f32(int(line, 16))
                got = getattr(pm, name)(x)
                if got != _correctly_rounded(name, x):
                    misrounded.append(x)
            print(
                f"{summary} misrounded={len(misrounded)} {[x.hex() for x in misrounded[:5]]}",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
