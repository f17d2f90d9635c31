"""Accuracy campaign behind the figures in docs/portable-math.md (not part of `make test`):

    .venv/bin/python tests/math/measure_accuracy.py [samples_per_variant] [seed]

prints, per function, the max ulp error of the binary64 and binary32 variants against
mpmath and the number of binary32 results that are not correctly rounded."""

import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from math_support import ALL64, HostMath, build_host_math, measure_accuracy


def main(argv: list[str]) -> int:
    samples = int(argv[0]) if argv else 100_000
    seed = int(argv[1]) if len(argv) > 1 else 11
    with tempfile.TemporaryDirectory() as tmp:
        host = HostMath(*build_host_math(Path(tmp)))
        print("| function | binary64 max ulp | binary32 max ulp | binary32 not correctly rounded |")
        print("| --- | --- | --- | --- |")
        for name in ALL64:
            start = time.perf_counter()
            fig = measure_accuracy(name, host, samples, seed)
            print(
                f"| {name} | {fig[name + '_max_ulp']:.3f} | {fig[name + 'f_max_ulp']:.6f} | "
                f"{fig[name + 'f_misrounded']} of {fig[name + 'f_samples']} |"
                f"  <!-- {fig[name + '_samples']} binary64 samples, {time.perf_counter() - start:.0f} s -->",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
