"""Shared pieces of the portable-math tests: the host C build (cffi), argument sets that
cover each function's whole domain and its hard cases, bit comparison and ulp errors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from aerolang.toolchain.generated import import_file

REPO = Path(__file__).resolve().parents[2]
RUNTIME_DIR = REPO / "runtime_c"
AERO_MATH_C = RUNTIME_DIR / "aero_math.c"

UNARY = ("sin", "cos", "tan", "asin", "acos", "atan", "exp", "log")
BINARY = ("atan2", "hypot")
ALL64 = UNARY + BINARY
ALL32 = tuple(name + "f" for name in ALL64)

STRICT_CFLAGS = (
    "-std=c99",
    "-O2",
    "-Wall",
    "-Wextra",
    "-Wpedantic",
    "-Wconversion",
    "-Wdouble-promotion",
    "-Wshadow",
    "-Wcast-qual",
    "-Wmissing-prototypes",
    "-Wstrict-prototypes",
    "-Wundef",
    "-Werror",
    "-ffp-contract=off",
)

# ---- host build ---------------------------------------------------------------------------


def _wrappers() -> tuple[str, str]:
    """cdef and C source of array loops around every function (one C call per array)."""
    cdef, src = [], []
    for name in UNARY:
        for t, fn in (("double", f"aero_{name}"), ("float", f"aero_{name}f")):
            cdef.append(f"void vec_{fn}(const {t} *x, {t} *out, size_t n);")
            src.append(
                f"void vec_{fn}(const {t} *x, {t} *out, size_t n)"
                f"{{ size_t i; for (i = 0; i < n; i++) {{ out[i] = {fn}(x[i]); }} }}"
            )
    for name in BINARY:
        for t, fn in (("double", f"aero_{name}"), ("float", f"aero_{name}f")):
            cdef.append(f"void vec_{fn}(const {t} *a, const {t} *b, {t} *out, size_t n);")
            src.append(
                f"void vec_{fn}(const {t} *a, const {t} *b, {t} *out, size_t n)"
                f"{{ size_t i; for (i = 0; i < n; i++) {{ out[i] = {fn}(a[i], b[i]); }} }}"
            )
    for name in UNARY:
        cdef.append(f"double aero_{name}(double x); float aero_{name}f(float x);")
    for name in BINARY:
        cdef.append(
            f"double aero_{name}(double a, double b); float aero_{name}f(float a, float b);"
        )
    return "\n".join(cdef), '#include "aero_math.h"\n' + "\n".join(src)


def build_host_math(build_dir: Path):
    """Compile aero_math.c into a cffi API-mode module in build_dir and import it."""
    import cffi

    cdef, source = _wrappers()
    ffi = cffi.FFI()
    ffi.cdef(cdef)
    ffi.set_source(
        "_aero_math_host",
        source,
        sources=[str(AERO_MATH_C)],
        include_dirs=[str(RUNTIME_DIR)],
        extra_compile_args=["-std=c99", "-O2", "-ffp-contract=off"],
    )
    so_path = ffi.compile(tmpdir=str(build_dir))
    module = import_file(so_path, "_aero_math_host")
    return module.ffi, module.lib


class HostMath:
    """Vectorised calls into the host C build: numpy array in, numpy array out."""

    def __init__(self, ffi, lib) -> None:
        self.ffi = ffi
        self.lib = lib

    def unary(self, fn: str, x: np.ndarray) -> np.ndarray:
        out = np.empty_like(x)
        ctype = "double[]" if x.dtype == np.float64 else "float[]"
        getattr(self.lib, f"vec_aero_{fn}")(
            self.ffi.from_buffer(ctype, x), self.ffi.from_buffer(ctype, out), len(x)
        )
        return out

    def binary(self, fn: str, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        out = np.empty_like(a)
        ctype = "double[]" if a.dtype == np.float64 else "float[]"
        getattr(self.lib, f"vec_aero_{fn}")(
            self.ffi.from_buffer(ctype, a),
            self.ffi.from_buffer(ctype, b),
            self.ffi.from_buffer(ctype, out),
            len(a),
        )
        return out


# ---- argument sets ------------------------------------------------------------------------


def _from_fields(sign: np.ndarray, exponent: np.ndarray, mantissa: np.ndarray) -> np.ndarray:
    bits = (
        (sign.astype(np.uint64) << np.uint64(63))
        | (exponent.astype(np.uint64) << np.uint64(52))
        | (mantissa.astype(np.uint64) & np.uint64((1 << 52) - 1))
    )
    return bits.view(np.float64)


def raw_bits(rng: np.random.Generator, n: int) -> np.ndarray:
    """Uniform over bit patterns: every sign, exponent (NaN, inf, subnormal) and mantissa."""
    return rng.integers(0, 2**64, n, dtype=np.uint64).view(np.float64)


def log_uniform(
    rng: np.random.Generator, n: int, emin: int, emax: int, signed: bool = True
) -> np.ndarray:
    """Values with a uniformly drawn binary exponent in [emin, emax] and random mantissa."""
    sign = rng.integers(0, 2, n) if signed else np.zeros(n, dtype=np.int64)
    exponent = rng.integers(emin + 1023, emax + 1024, n)
    return _from_fields(sign, exponent, rng.integers(0, 2**52, n, dtype=np.uint64))


def subnormal(rng: np.random.Generator, n: int) -> np.ndarray:
    return _from_fields(
        rng.integers(0, 2, n),
        np.zeros(n, dtype=np.int64),
        rng.integers(1, 2**52, n, dtype=np.uint64),
    )


def nudge(values: np.ndarray, rng: np.random.Generator, max_ulps: int) -> np.ndarray:
    """values moved by up to max_ulps units in the last place (either direction)."""
    values = np.asarray(values, dtype=np.float64)
    mag = np.abs(values).view(np.int64)
    moved = np.clip(mag + rng.integers(-max_ulps, max_ulps + 1, len(values)), 0, 0x7FEFFFFFFFFFFFFF)
    return np.copysign(moved.view(np.float64), values)


SPECIALS = np.array(
    [
        0.0,
        -0.0,
        math.inf,
        -math.inf,
        math.nan,
        -math.nan,
        5e-324,
        -5e-324,
        2.2250738585072009e-308,
        2.2250738585072014e-308,
        -2.2250738585072014e-308,
        1.7976931348623157e308,
        -1.7976931348623157e308,
        1.0,
        -1.0,
        0.5,
        -0.5,
        2.0,
        math.pi,
        -math.pi,
        math.pi / 2,
        -math.pi / 2,
        math.pi / 4,
        math.e,
        2.0**-26,
        2.0**-27,
        2.0**-28,
        2.0**-57,
        2.0**20 * math.pi / 2,
        2.0**66,
        2.0**1023,
        709.782712893384,
        -745.1332191019411,
        -708.3964185322641,
        1e-300,
        1e300,
        0.975,
        0.4375,
        0.6875,
        1.1875,
        2.4375,
    ]
)

# The double closest to a multiple of pi/2 (Muller, Elementary Functions, table 11.1) and others
# of that list: the reduced argument is ~2^-61 of x's size, the hardest case for any reduction.
REDUCTION_WORST = np.array(
    [
        6381956970095103.0 * 2.0**797,
        5261692873635770.0 * 2.0**499,
        8566157654885072.0 * 2.0**-51,
        6411027962775774.0 * 2.0**-48,
        5431702499887471.0 * 2.0**-50,
        6980934213373062.0 * 2.0**-48,
    ]
)


def _trig_domain(rng: np.random.Generator, n: int) -> np.ndarray:
    q = n // 4
    k = rng.integers(-(2**22), 2**22, q).astype(np.float64)
    near_multiples = nudge(k * (math.pi / 2), rng, 4)
    big_k = rng.integers(1, 2**53, q).astype(np.float64) * np.ldexp(1.0, rng.integers(0, 900, q))
    return np.concatenate(
        [
            rng.uniform(-8.0, 8.0, q),
            near_multiples,
            np.where(
                rng.integers(0, 2, q) == 0,
                nudge(big_k * (math.pi / 2), rng, 2),
                log_uniform(rng, q, 0, 1023),
            ),
            nudge(
                np.resize(REDUCTION_WORST, n - 3 * q) * rng.choice([-1.0, 1.0], n - 3 * q),
                rng,
                1000,
            ),
        ]
    )


def _asin_domain(rng: np.random.Generator, n: int) -> np.ndarray:
    q = n // 4
    sign = rng.choice([-1.0, 1.0], q)
    return np.concatenate(
        [
            rng.uniform(-1.0, 1.0, q),
            sign * (1.0 - log_uniform(rng, q, -54, -1, signed=False)),
            nudge(rng.choice([0.5, -0.5, 0.975, -0.975, 1.0, -1.0], q), rng, 2**20),
            rng.uniform(-1.1, 1.1, n - 3 * q),
        ]
    )


def _atan_domain(rng: np.random.Generator, n: int) -> np.ndarray:
    q = n // 2
    bounds = np.array([7 / 16, 11 / 16, 19 / 16, 39 / 16, 2.0**66, 1.0, 0.5, 1.5])
    return np.concatenate(
        [
            log_uniform(rng, q, -30, 70),
            nudge(rng.choice(bounds, n - q) * rng.choice([-1.0, 1.0], n - q), rng, 2**22),
        ]
    )


def _exp_domain(rng: np.random.Generator, n: int) -> np.ndarray:
    q = n // 4
    edges = np.array(
        [
            709.782712893384,
            -745.1332191019411,
            -708.3964185322641,
            0.5 * math.log(2),
            -0.5 * math.log(2),
            1.5 * math.log(2),
            -1.5 * math.log(2),
            2.0**-28,
        ]
    )
    return np.concatenate(
        [
            rng.uniform(-746.0, 710.0, q),
            rng.uniform(-2.0, 2.0, q),
            log_uniform(rng, q, -60, 0),
            nudge(rng.choice(edges, n - 3 * q), rng, 2**16),
        ]
    )


def _log_domain(rng: np.random.Generator, n: int) -> np.ndarray:
    q = n // 4
    return np.concatenate(
        [
            log_uniform(rng, q, -1022, 1023, signed=False),
            1.0 + log_uniform(rng, q, -60, -2),
            rng.uniform(0.5, 2.0, q),
            np.concatenate(
                [
                    subnormal(rng, (n - 3 * q) // 2) * 1.0,
                    -log_uniform(rng, n - 3 * q - (n - 3 * q) // 2, -5, 5),
                ]
            ),
        ]
    )


_DOMAINS = {
    "sin": _trig_domain,
    "cos": _trig_domain,
    "tan": _trig_domain,
    "asin": _asin_domain,
    "acos": _asin_domain,
    "atan": _atan_domain,
    "exp": _exp_domain,
    "log": _log_domain,
}


def unary_args(name: str, n: int, seed: int) -> np.ndarray:
    """n binary64 arguments for `name`: 60 % its own domain and hard cases, 15 % raw bit
    patterns, 15 % log-uniform over all exponents, 10 % tiny and subnormal, plus specials."""
    rng = np.random.default_rng([seed, ALL64.index(name)])
    n_domain = (n * 6) // 10
    n_raw = (n * 15) // 100
    n_log = (n * 15) // 100
    specials = SPECIALS if len(SPECIALS) <= n // 10 else rng.permutation(SPECIALS)[: n // 10]
    n_tiny = n - n_domain - n_raw - n_log - len(specials)
    with np.errstate(all="ignore"):
        parts = [
            specials,
            _DOMAINS[name](rng, n_domain),
            raw_bits(rng, n_raw),
            log_uniform(rng, n_log, -1022, 1023),
            np.concatenate(
                [log_uniform(rng, n_tiny - n_tiny // 2, -1022, -20), subnormal(rng, n_tiny // 2)]
            ),
        ]
    return np.ascontiguousarray(np.concatenate(parts), dtype=np.float64)


def binary_args(name: str, n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """n argument pairs: independent magnitudes, controlled ratios (2^-70 ... 2^70), nearly
    equal magnitudes, raw bit patterns, and every pair of specials."""
    rng = np.random.default_rng([seed, ALL64.index(name)])
    spec_a, spec_b = (m.ravel() for m in np.meshgrid(SPECIALS, SPECIALS))
    if len(spec_a) > n // 4:  # small samples (the qemu run) take a random subset of the pairs
        keep = rng.permutation(len(spec_a))[: n // 4]
        spec_a, spec_b = spec_a[keep], spec_b[keep]
    q = (n - len(spec_a)) // 4
    rest = n - len(spec_a) - 3 * q
    with np.errstate(all="ignore"):
        x_ratio = log_uniform(rng, q, -1000, 1000)
        y_ratio = (
            x_ratio
            * np.ldexp(rng.uniform(1.0, 2.0, q), rng.integers(-70, 71, q))
            * rng.choice([-1.0, 1.0], q)
        )
        x_near = log_uniform(rng, q, -1022, 1023)
        y_near = nudge(x_near, rng, 2**30) * rng.choice([-1.0, 1.0], q)
        a = np.concatenate(
            [spec_a, log_uniform(rng, q, -1022, 1023), y_ratio, y_near, raw_bits(rng, rest)]
        )
        b = np.concatenate(
            [spec_b, log_uniform(rng, q, -1022, 1023), x_ratio, x_near, raw_bits(rng, rest)]
        )
    return np.ascontiguousarray(a), np.ascontiguousarray(b)


def to_f32(x: np.ndarray) -> np.ndarray:
    with np.errstate(all="ignore"):
        return np.ascontiguousarray(x.astype(np.float32))


def unary_args_f32(name: str, n: int, seed: int) -> np.ndarray:
    """binary32 arguments: the binary64 set rounded to binary32 plus raw 32-bit patterns."""
    rng = np.random.default_rng([seed, 100 + ALL64.index(name)])
    half = n // 2
    raw = rng.integers(0, 2**32, n - half, dtype=np.uint64).astype(np.uint32).view(np.float32)
    return np.ascontiguousarray(np.concatenate([to_f32(unary_args(name, half, seed + 1)), raw]))


def binary_args_f32(name: str, n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng([seed, 100 + ALL64.index(name)])
    half = n // 2
    a64, b64 = binary_args(name, half, seed + 1)
    raw_a = rng.integers(0, 2**32, n - half, dtype=np.uint64).astype(np.uint32).view(np.float32)
    raw_b = rng.integers(0, 2**32, n - half, dtype=np.uint64).astype(np.uint32).view(np.float32)
    return (
        np.ascontiguousarray(np.concatenate([to_f32(a64), raw_a])),
        np.ascontiguousarray(np.concatenate([to_f32(b64), raw_b])),
    )


# ---- comparison ---------------------------------------------------------------------------


def mismatches(expected: np.ndarray, got: np.ndarray) -> np.ndarray:
    """Indices where the bits differ; two NaNs count as equal (docs/language.md, "Execution model")."""
    uint = np.uint64 if expected.dtype == np.float64 else np.uint32
    same = (expected.view(uint) == got.view(uint)) | (np.isnan(expected) & np.isnan(got))
    return np.flatnonzero(~same)


def describe(
    index: np.ndarray, args: tuple[np.ndarray, ...], expected: np.ndarray, got: np.ndarray
) -> str:
    lines = []
    for i in index[:5]:
        shown = ", ".join(float(a[i]).hex() for a in args)
        lines.append(f"  f({shown}): C {float(expected[i]).hex()}  Python {float(got[i]).hex()}")
    return f"{len(index)} mismatches, first:\n" + "\n".join(lines)


def python_eval(fn, *args: np.ndarray) -> np.ndarray:
    """The Python mirror over arrays, one scalar call per element."""
    dtype = args[0].dtype
    if len(args) == 1:
        values = [fn(x) for x in args[0].tolist()]
    else:
        values = [fn(a, b) for a, b in zip(args[0].tolist(), args[1].tolist())]
    with np.errstate(all="ignore"):
        return np.array(values, dtype=np.float64).astype(dtype)


def fnv1a64_of_bits(values: np.ndarray) -> int:
    """FNV-1a over the little-endian bytes of each result, NaNs canonicalised first; the
    qemu test program computes the same hash on the target."""
    if values.dtype == np.float64:
        bits = values.view(np.uint64).copy()
        bits[np.isnan(values)] = 0x7FF8000000000000
        width = 8
    else:
        bits = values.view(np.uint32).astype(np.uint64)
        bits[np.isnan(values)] = 0x7FC00000
        width = 4
    h = 0xCBF29CE484222325
    for word in bits.tolist():
        for byte in word.to_bytes(width, "little"):
            h = ((h ^ byte) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


# ---- accuracy against mpmath --------------------------------------------------------------


def _mp_function(name: str):
    import mpmath

    return {
        "sin": mpmath.sin,
        "cos": mpmath.cos,
        "tan": mpmath.tan,
        "asin": mpmath.asin,
        "acos": mpmath.acos,
        "atan": mpmath.atan,
        "exp": mpmath.exp,
        "log": mpmath.log,
        "atan2": mpmath.atan2,
        "hypot": mpmath.hypot,
    }[name]


def ulp_error(got: float, args: tuple[float, ...], name: str, precision: int = 53) -> float:
    """|got - f(args)| in units of the last place of the exact value, for finite got and a
    finite exact value (mpmath at 160 bits); precision 53 is binary64, 24 binary32."""
    import mpmath

    emin = -1022 if precision == 53 else -126
    with mpmath.workprec(160):
        exact = _mp_function(name)(*(mpmath.mpf(a) for a in args))
        if exact == 0:
            return 0.0 if got == 0.0 else math.inf
        _, e = mpmath.frexp(exact)
        ulp = mpmath.ldexp(1, max(int(e) - 1, emin) - (precision - 1))
        return float(abs(mpmath.mpf(got) - exact) / ulp)


def finite_sample(
    name: str, args: tuple[np.ndarray, ...], results: np.ndarray, limit: int
) -> list[int]:
    """Indices (up to `limit`) where the arguments and the result are finite and the exact
    value is defined. Zero arguments are left out: mpmath has no signed zero, so it cannot
    rate atan2(+-0, x); the exact special values are checked in test_math_special.py."""
    ok = np.isfinite(results)
    for a in args:
        ok &= np.isfinite(a) & (a != 0)
    return np.flatnonzero(ok)[:limit].tolist()


def measure_accuracy(name: str, host_math: HostMath, count: int, seed: int) -> dict[str, float]:
    """Max ulp error of the binary64 and binary32 variants over `count` finite samples each,
    and how many binary32 results are not correctly rounded."""
    figures = {}
    for variant, precision in ((name, 53), (name + "f", 24)):
        if name in BINARY:
            args = (
                binary_args(name, 4 * count, seed)
                if precision == 53
                else binary_args_f32(name, 4 * count, seed)
            )
            res = host_math.binary(variant, *args)
        else:
            args = (
                unary_args(name, 4 * count, seed)
                if precision == 53
                else unary_args_f32(name, 4 * count, seed),
            )
            res = host_math.unary(variant, *args)
        idx = finite_sample(name, args, res, count)
        errors = [
            ulp_error(float(res[i]), tuple(float(a[i]) for a in args), name, precision) for i in idx
        ]
        figures[f"{variant}_max_ulp"] = max(errors)
        figures[f"{variant}_samples"] = len(errors)
        if precision == 24:
            figures[f"{variant}_misrounded"] = sum(1 for e in errors if e > 0.5)
    return figures
