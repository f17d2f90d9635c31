"""AeroLang's portable elementary functions: the reference semantics of docs/language.md, "Execution model" (the IR owns
them; constant evaluation, the interpreter and the Python backend's --exact mode call them) and the
bit-identical mirror of runtime_c/aero_math.c.

Python floats are IEEE-754 binary64 with round-to-nearest and no fused multiply-add, so
repeating the C code's operations in the same order gives the same bits. Each function
below follows its C twin line for line; change both together (tests/math compares them).
Bit manipulations go through `struct`; the large-argument reduction uses Python integers,
which give the same exact integers as the C code's 32-bit limbs.

The binary32 variants (`sinf` ... `hypotf`) take Python floats holding binary32 values
(other values are first rounded to binary32, as a C call would), evaluate in binary64 and
return the binary64 result rounded once to binary32, as a Python float.
NaN results are NaN in both; their payload and sign bits are not specified.
"""

import struct
from math import isnan as _isnan
from math import sqrt as _sqrt  # IEEE-754 correctly rounded square root
from types import MappingProxyType

__all__ = [
    "F32",
    "F64",
    "acos",
    "acosf",
    "asin",
    "asinf",
    "atan",
    "atan2",
    "atan2f",
    "atanf",
    "cos",
    "cosf",
    "exp",
    "expf",
    "hypot",
    "hypotf",
    "log",
    "logf",
    "sin",
    "sinf",
    "tan",
    "tanf",
]

_pack_d = struct.Struct("<d").pack
_unpack_d = struct.Struct("<d").unpack
_pack_q = struct.Struct("<Q").pack
_unpack_q = struct.Struct("<Q").unpack
_pack_f = struct.Struct("<f").pack
_unpack_f = struct.Struct("<f").unpack

_INF = float("inf")
_NAN = float("nan")
_ABS_MASK = 0x7FFFFFFF
_EXP_INF = 0x7FF00000

# exact powers of two (Python has no hex float literals)
_TWO_P1023 = 8.98846567431158e307  # 0x1p1023
_TWO_M969 = 2.004168360008973e-292  # 0x1p-969
_TWO_M600 = 2.409919865102884e-181  # 0x1p-600
_TWO_P600 = 4.149515568880993e180  # 0x1p600
_TWO_P54 = 1.8014398509481984e16  # 0x1p54
_TWO_P1022 = 4.49423283715579e307  # 0x1p1022

_PIO2_HI = float.fromhex("0x1.921fb54442d18p+0")
_PIO2_LO = float.fromhex("0x1.1a62633145c07p-54")
_PIO4_HI = float.fromhex("0x1.921fb54442d18p-1")
_PI = float.fromhex("0x1.921fb54442d18p+1")
_PI_LO = float.fromhex("0x1.1a62633145c07p-53")


def _h(text: str) -> float:
    return float.fromhex(text)


# ---- exact bit manipulation -----------------------------------------------------------------


def _bits(x: float) -> int:
    return _unpack_q(_pack_d(x))[0]


def _high(x: float) -> int:
    return _unpack_q(_pack_d(x))[0] >> 32


def _with_high(x: float, high: int) -> float:
    return _unpack_d(_pack_q((high << 32) | (_unpack_q(_pack_d(x))[0] & 0xFFFFFFFF)))[0]


def _clear_low(x: float) -> float:
    return _unpack_d(_pack_q(_unpack_q(_pack_d(x))[0] & 0xFFFFFFFF00000000))[0]


def _pow2(k: int) -> float:
    """2^k for -1022 <= k <= 1023, from its bit pattern."""
    return _unpack_d(_pack_q((k + 1023) << 52))[0]


def _scale(y: float, k: int) -> float:
    """y * 2^k with one rounding, for 0.5 <= |y| < 2 and -1076 <= k <= 1024."""
    if k > 1023:
        return (y * _TWO_P1023) * _pow2(k - 1023)
    if k < -1022:
        return (y * _TWO_M969) * _pow2(k + 969)
    return y * _pow2(k)


def _to_f32(x: float) -> float:
    """Round a binary64 to the nearest binary32 (ties to even), as C's (float) cast does."""
    try:
        return _unpack_f(_pack_f(x))[0]
    except OverflowError:
        return _INF if x > 0.0 else -_INF


# ---- kernels on [-pi/4, pi/4] ---------------------------------------------------------------

_S1 = _h("-0x1.5555555555549p-3")
_S2 = _h("0x1.111111110f8a6p-7")
_S3 = _h("-0x1.a01a019c161d5p-13")
_S4 = _h("0x1.71de357b1fe7dp-19")
_S5 = _h("-0x1.ae5e68a2b9cebp-26")
_S6 = _h("0x1.5d93a5acfd57cp-33")


def _kernel_sin(x: float, y: float, has_tail: bool) -> float:
    z = x * x
    w = z * z
    r = (_S2 + (z * (_S3 + (z * _S4)))) + ((z * w) * (_S5 + (z * _S6)))
    v = z * x
    if has_tail:
        return x - (((z * ((0.5 * y) - (v * r))) - y) - (v * _S1))
    return x + (v * (_S1 + (z * r)))


_C1 = _h("0x1.555555555554cp-5")
_C2 = _h("-0x1.6c16c16c15177p-10")
_C3 = _h("0x1.a01a019cb1590p-16")
_C4 = _h("-0x1.27e4f809c52adp-22")
_C5 = _h("0x1.1ee9ebdb4b1c4p-29")
_C6 = _h("-0x1.8fae9be8838d4p-37")


def _kernel_cos(x: float, y: float) -> float:
    z = x * x
    w = z * z
    r = (z * (_C1 + (z * (_C2 + (z * _C3))))) + ((w * w) * (_C4 + (z * (_C5 + (z * _C6)))))
    hz = 0.5 * z
    one_minus_hz = 1.0 - hz
    return one_minus_hz + (((1.0 - one_minus_hz) - hz) + ((z * r) - (x * y)))


_T = tuple(
    _h(c)
    for c in (
        "0x1.5555555555563p-2",
        "0x1.111111110fe7ap-3",
        "0x1.ba1ba1bb341fep-5",
        "0x1.664f48406d637p-6",
        "0x1.226e3e96e8493p-7",
        "0x1.d6d22c9560328p-9",
        "0x1.7dbc8fee08315p-10",
        "0x1.344d8f2f26501p-11",
        "0x1.026f71a8d1068p-12",
        "0x1.47e88a03792a6p-14",
        "0x1.2b80f32f0a7e9p-14",
        "-0x1.375cbdb605373p-16",
        "0x1.b2a7074bf7ad4p-16",
    )
)
_PIO4_LO = _h("0x1.1a62633145c07p-55")


def _kernel_tan(x: float, y: float, want_tan: bool) -> float:
    t = _T
    high = _unpack_q(_pack_d(x))[0] >> 32
    negative = (high >> 31) != 0
    near_pio4 = (high & _ABS_MASK) >= 0x3FE59428
    if near_pio4:
        if negative:
            x = -x
            y = -y
        z = _PIO4_HI - x
        w = _PIO4_LO - y
        x = z + w
        y = 0.0
    z = x * x
    w = z * z
    r = t[1] + (w * (t[3] + (w * (t[5] + (w * (t[7] + (w * (t[9] + (w * t[11])))))))))
    v = z * (t[2] + (w * (t[4] + (w * (t[6] + (w * (t[8] + (w * (t[10] + (w * t[12]))))))))))
    s = z * x
    r = y + (z * ((s * (r + v)) + y))
    r = r + (t[0] * s)
    w = x + r
    if near_pio4:
        k = 1.0 if want_tan else -1.0
        sign = -1.0 if negative else 1.0
        return sign * (k - (2.0 * (x - (((w * w) / (w + k)) - r))))
    if want_tan:
        return w
    z = _clear_low(w)
    v = r - (z - x)
    a = -1.0 / w
    a_hi = _clear_low(a)
    s = 1.0 + (a_hi * z)
    return a_hi + (a * (s + (a_hi * v)))


# ---- argument reduction ---------------------------------------------------------------------

_SPLITTER = _h("0x1.0000002p27")


def _two_prod(a: float, b: float) -> tuple[float, float]:
    """a * b exactly as p + e (Dekker)."""
    ca = _SPLITTER * a
    a_hi = ca - (ca - a)
    a_lo = a - a_hi
    cb = _SPLITTER * b
    b_hi = cb - (cb - b)
    b_lo = b - b_hi
    p = a * b
    return p, ((((a_hi * b_hi) - p) + (a_hi * b_lo)) + (a_lo * b_hi)) + (a_lo * b_lo)


# Two zero words, then 1184 bits of 2/pi: the same 39 words as the C table.
_TWO_OVER_PI_WORDS = (
    0x00000000,
    0x00000000,
    0xA2F9836E,
    0x4E441529,
    0xFC2757D1,
    0xF534DDC0,
    0xDB629599,
    0x3C439041,
    0xFE5163AB,
    0xDEBBC561,
    0xB7246E3A,
    0x424DD2E0,
    0x06492EEA,
    0x09D1921C,
    0xFE1DEB1C,
    0xB129A73E,
    0xE88235F5,
    0x2EBB4484,
    0xE99C7026,
    0xB45F7E41,
    0x3991D639,
    0x835339F4,
    0x9C845F8B,
    0xBDF9283B,
    0x1FF897FF,
    0xDE05980F,
    0xEF2F118B,
    0x5A0A6D1F,
    0x6D367ECF,
    0x27CB09B7,
    0x4F463F66,
    0x9E5FEA2D,
    0x7527BAC7,
    0xEBE5F17B,
    0x3D0739F7,
    0x8A5292EA,
    0x6BFB5FB1,
    0x1F8D5D08,
    0x56033046,
)
_TWO_OVER_PI = int.from_bytes(b"".join(w.to_bytes(4, "big") for w in _TWO_OVER_PI_WORDS), "big")
_TWO_OVER_PI_BITS = 32 * len(_TWO_OVER_PI_WORDS)
_MASK192 = (1 << 192) - 1
_MASK190 = (1 << 190) - 1
_MASK53 = (1 << 53) - 1


def _reduce_large(ax: float) -> tuple[int, float, float]:
    """Payne-Hanek reduction of a finite |x| >= 2^20 pi/2 (see am_reduce_large)."""
    bits = _bits(ax)
    m = (bits & 0x000FFFFFFFFFFFFF) | 0x0010000000000000
    offset = (bits >> 52) - 1013
    g = (_TWO_OVER_PI >> (_TWO_OVER_PI_BITS - offset - 192)) & _MASK192
    f = (m * g) & _MASK192
    quadrant = f >> 190
    f &= _MASK190
    round_up = (f >> 189) != 0
    if round_up:
        quadrant += 1
        f = ((1 << 190) - f) & _MASK190
    if f == 0:
        return quadrant & 3, 0.0, 0.0
    top = f.bit_length() - 1
    lead = (f >> (top - 52)) if top >= 52 else (f << (52 - top))
    nxt = ((f >> (top - 105)) if top >= 105 else (f << (105 - top))) & _MASK53
    frac_hi = float(lead) * _pow2(top - 242)
    frac_lo = float(nxt) * _pow2(top - 295)
    p, e = _two_prod(frac_hi, _PIO2_HI)
    tail = e + ((frac_hi * _PIO2_LO) + (frac_lo * _PIO2_HI))
    hi = p + tail
    lo = tail - (hi - p)
    if round_up:
        return quadrant & 3, -hi, -lo
    return quadrant & 3, hi, lo


_INV_PIO2 = _h("0x1.45f306dc9c883p-1")
_PIO2_1 = _h("0x1.921fb54400000p+0")
_PIO2_1T = _h("0x1.0b4611a626331p-34")
_PIO2_2 = _h("0x1.0b4611a600000p-34")
_PIO2_2T = _h("0x1.3198a2e037073p-69")
_PIO2_3 = _h("0x1.3198a2e000000p-69")
_PIO2_3T = _h("0x1.b839a252049c1p-104")
_ROUND_SHIFT = 6755399441055744.0  # 0x1.8p52: adding it rounds to an integer


def _rem_pio2(x: float, high: int) -> tuple[int, float, float]:
    """(n mod 4, y0, y1) with y0 + y1 = x - n pi/2, for pi/4 < |x| < inf; high: x's high word."""
    ix = high & _ABS_MASK
    if ix < 0x413921FB:
        fn = ((x * _INV_PIO2) + _ROUND_SHIFT) - _ROUND_SHIFT
        exp_x = ix >> 20
        r = x - (fn * _PIO2_1)
        w = fn * _PIO2_1T
        n = int(fn)
        y0 = r - w
        if exp_x - ((_unpack_q(_pack_d(y0))[0] >> 52) & 0x7FF) > 16:
            t = r
            w = fn * _PIO2_2
            r = t - w
            w = (fn * _PIO2_2T) - ((t - r) - w)
            y0 = r - w
            if exp_x - ((_unpack_q(_pack_d(y0))[0] >> 52) & 0x7FF) > 49:
                t = r
                w = fn * _PIO2_3
                r = t - w
                w = (fn * _PIO2_3T) - ((t - r) - w)
                y0 = r - w
        return n & 3, y0, (r - y0) - w
    n, hi, lo = _reduce_large(abs(x))
    if (high >> 31) != 0:
        return (4 - n) & 3, -hi, -lo
    return n, hi, lo


# ---- sin, cos, tan --------------------------------------------------------------------------


def sin(x: float) -> float:
    high = _unpack_q(_pack_d(x))[0] >> 32
    ix = high & _ABS_MASK
    if ix <= 0x3FE921FB:
        return x if ix < 0x3E500000 else _kernel_sin(x, 0.0, False)
    if ix >= _EXP_INF:
        return x - x
    n, y0, y1 = _rem_pio2(x, high)
    if n == 0:
        return _kernel_sin(y0, y1, True)
    if n == 1:
        return _kernel_cos(y0, y1)
    if n == 2:
        return -_kernel_sin(y0, y1, True)
    return -_kernel_cos(y0, y1)


def cos(x: float) -> float:
    high = _unpack_q(_pack_d(x))[0] >> 32
    ix = high & _ABS_MASK
    if ix <= 0x3FE921FB:
        return 1.0 if ix < 0x3E46A09E else _kernel_cos(x, 0.0)
    if ix >= _EXP_INF:
        return x - x
    n, y0, y1 = _rem_pio2(x, high)
    if n == 0:
        return _kernel_cos(y0, y1)
    if n == 1:
        return -_kernel_sin(y0, y1, True)
    if n == 2:
        return -_kernel_cos(y0, y1)
    return _kernel_sin(y0, y1, True)


def tan(x: float) -> float:
    high = _unpack_q(_pack_d(x))[0] >> 32
    ix = high & _ABS_MASK
    if ix <= 0x3FE921FB:
        return x if ix < 0x3E400000 else _kernel_tan(x, 0.0, True)
    if ix >= _EXP_INF:
        return x - x
    n, y0, y1 = _rem_pio2(x, high)
    return _kernel_tan(y0, y1, (n & 1) == 0)


# ---- asin, acos -----------------------------------------------------------------------------

_P0 = _h("0x1.5555555555555p-3")
_P1 = _h("-0x1.4d61203eb6f7dp-2")
_P2 = _h("0x1.9c1550e884455p-3")
_P3 = _h("-0x1.48228b5688f3bp-5")
_P4 = _h("0x1.9efe07501b288p-11")
_P5 = _h("0x1.23de10dfdf709p-15")
_Q1 = _h("-0x1.33a271c8a2d4bp+1")
_Q2 = _h("0x1.02ae59c598ac8p+1")
_Q3 = _h("-0x1.6066c1b8d0159p-1")
_Q4 = _h("0x1.3b8c5b12e9282p-4")


def _asin_ratio(z: float) -> float:
    p = z * (_P0 + (z * (_P1 + (z * (_P2 + (z * (_P3 + (z * (_P4 + (z * _P5))))))))))
    q = 1.0 + (z * (_Q1 + (z * (_Q2 + (z * (_Q3 + (z * _Q4)))))))
    return p / q


def asin(x: float) -> float:
    bits = _bits(x)
    high = bits >> 32
    ix = high & _ABS_MASK
    if ix >= 0x3FF00000:
        if ((ix - 0x3FF00000) | (bits & 0xFFFFFFFF)) == 0:
            return (x * _PIO2_HI) + (x * _PIO2_LO)
        return _NAN
    if ix < 0x3FE00000:
        if ix < 0x3E500000:
            return x
        return x + (x * _asin_ratio(x * x))
    t = (1.0 - abs(x)) * 0.5
    r = _asin_ratio(t)
    s = _sqrt(t)
    if ix >= 0x3FEF3333:
        v = _PIO2_HI - ((2.0 * (s + (s * r))) - _PIO2_LO)
    else:
        s_hi = _clear_low(s)
        c = (t - (s_hi * s_hi)) / (s + s_hi)
        p = ((2.0 * s) * r) - (_PIO2_LO - (2.0 * c))
        q = _PIO4_HI - (2.0 * s_hi)
        v = _PIO4_HI - (p - q)
    return -v if (high >> 31) != 0 else v


def acos(x: float) -> float:
    bits = _bits(x)
    high = bits >> 32
    ix = high & _ABS_MASK
    negative = (high >> 31) != 0
    if ix >= 0x3FF00000:
        if ((ix - 0x3FF00000) | (bits & 0xFFFFFFFF)) == 0:
            return (_PI + (2.0 * _PIO2_LO)) if negative else 0.0
        return _NAN
    if ix < 0x3FE00000:
        if ix <= 0x3C600000:
            return _PIO2_HI + _PIO2_LO
        return _PIO2_HI - (x - (_PIO2_LO - (x * _asin_ratio(x * x))))
    if negative:
        z = (1.0 + x) * 0.5
        s = _sqrt(z)
        w = (_asin_ratio(z) * s) - _PIO2_LO
        return _PI - (2.0 * (s + w))
    z = (1.0 - x) * 0.5
    s = _sqrt(z)
    s_hi = _clear_low(s)
    c = (z - (s_hi * s_hi)) / (s + s_hi)
    w = (_asin_ratio(z) * s) + c
    return 2.0 * (s_hi + w)


# ---- atan, atan2 ----------------------------------------------------------------------------

_ATAN_HI = tuple(
    _h(c)
    for c in (
        "0x1.dac670561bb4fp-2",
        "0x1.921fb54442d18p-1",
        "0x1.f730bd281f69bp-1",
        "0x1.921fb54442d18p+0",
    )
)
_ATAN_LO = tuple(
    _h(c)
    for c in (
        "0x1.a2b7f222f65e2p-56",
        "0x1.1a62633145c07p-55",
        "0x1.007887af0cbbdp-56",
        "0x1.1a62633145c07p-54",
    )
)
_A = tuple(
    _h(c)
    for c in (
        "0x1.555555555550dp-2",
        "-0x1.999999998ebc4p-3",
        "0x1.24924920083ffp-3",
        "-0x1.c71c6fe231671p-4",
        "0x1.745cdc54c206ep-4",
        "-0x1.3b0f2af749a6dp-4",
        "0x1.10d66a0d03d51p-4",
        "-0x1.dde2d52defd9ap-5",
        "0x1.97b4b24760debp-5",
        "-0x1.2b4442c6a6c2fp-5",
        "0x1.0ad3ae322da11p-6",
    )
)


def _atan_parts(x: float, corr: float) -> tuple[float, float]:
    """atan(x) + corr = hi + lo for finite x >= 0 and a tiny corr; hi is an exact table value or 0."""
    a = _A
    ix = _unpack_q(_pack_d(x))[0] >> 32
    if ix >= 0x44100000:
        return _ATAN_HI[3], _ATAN_LO[3]
    if ix < 0x3E400000 and corr == 0.0:
        return 0.0, x
    ident = 4
    if ix >= 0x3FDC0000:
        if ix < 0x3FE60000:
            ident = 0
            x = ((2.0 * x) - 1.0) / (2.0 + x)
        elif ix < 0x3FF30000:
            ident = 1
            x = (x - 1.0) / (x + 1.0)
        elif ix < 0x40038000:
            ident = 2
            x = (x - 1.5) / (1.0 + (1.5 * x))
        else:
            ident = 3
            x = -1.0 / x
    z = x * x
    w = z * z
    s1 = z * (a[0] + (w * (a[2] + (w * (a[4] + (w * (a[6] + (w * (a[8] + (w * a[10]))))))))))
    s2 = w * (a[1] + (w * (a[3] + (w * (a[5] + (w * (a[7] + (w * a[9]))))))))
    if ident == 4:
        return 0.0, x - ((x * (s1 + s2)) - corr)
    return _ATAN_HI[ident], -(((x * (s1 + s2)) - (_ATAN_LO[ident] + corr)) - x)


def _atan_abs(x: float, corr: float) -> float:
    hi, lo = _atan_parts(x, corr)
    return lo if hi == 0.0 else hi + lo


def atan(x: float) -> float:
    if _isnan(x):
        return x + x
    v = _atan_abs(abs(x), 0.0)
    return -v if (_high(x) >> 31) != 0 else v


_PIO4 = _h("0x1.921fb54442d18p-1")


def atan2(y: float, x: float) -> float:
    bx = _bits(x)
    by = _bits(y)
    hx = bx >> 32
    hy = by >> 32
    ix = hx & _ABS_MASK
    iy = hy & _ABS_MASK
    x_negative = (hx >> 31) != 0
    if _isnan(x) or _isnan(y):
        return x + y
    if (by & 0x7FFFFFFFFFFFFFFF) == 0:
        angle = _PI if x_negative else 0.0
    elif (bx & 0x7FFFFFFFFFFFFFFF) == 0:
        angle = _PIO2_HI
    elif ix == _EXP_INF:
        if iy == _EXP_INF:
            angle = (3.0 * _PIO4) if x_negative else _PIO4
        else:
            angle = _PI if x_negative else 0.0
    elif iy == _EXP_INF:
        angle = _PIO2_HI
    else:
        k = (iy >> 20) - (ix >> 20)
        if k > 60:
            angle = _PIO2_HI + (0.5 * _PI_LO)
        elif x_negative and k < -60:
            angle = _PI
        else:
            ax = abs(x)
            ay = abs(y)
            if k < -60:
                z = _atan_abs(ay / ax, 0.0)
            else:
                if ix >= 0x70000000:
                    ax = ax * _TWO_M600
                    ay = ay * _TWO_M600
                elif ix < 0x10000000:
                    ax = ax * _TWO_P600
                    ay = ay * _TWO_P600
                q = ay / ax
                p, e = _two_prod(q, ax)
                z_hi, z_lo = _atan_parts(q, ((ay - p) - e) / (ax * (1.0 + (q * q))))
                if x_negative:
                    d = _PI - z_hi
                    d_virt = d - _PI
                    d_err = (_PI - (d - d_virt)) + ((-z_hi) - d_virt)
                    z = d + ((d_err + _PI_LO) - z_lo)
                else:
                    z = z_lo if z_hi == 0.0 else z_hi + z_lo
            angle = z
    return -angle if (hy >> 31) != 0 else angle


# ---- exp, log -------------------------------------------------------------------------------

_LN2_HI = _h("0x1.62e42fee00000p-1")
_LN2_LO = _h("0x1.a39ef35793c76p-33")
_INV_LN2 = _h("0x1.71547652b82fep+0")
_E1 = _h("0x1.555555555553ep-3")
_E2 = _h("-0x1.6c16c16bebd93p-9")
_E3 = _h("0x1.1566aaf25de2cp-14")
_E4 = _h("-0x1.bbd41c5d26bf1p-20")
_E5 = _h("0x1.6376972bea4d0p-25")
_OVERFLOW_AT = _h("0x1.62e42fefa39efp+9")
_UNDERFLOW_AT = _h("-0x1.74910d52d3051p+9")


def exp(x: float) -> float:
    if _isnan(x):
        return x + x
    if x > _OVERFLOW_AT:
        return x * _TWO_P1023
    if x < _UNDERFLOW_AT:
        return 0.0
    high = _high(x)
    ix = high & _ABS_MASK
    if ix <= 0x3E300000:
        return 1.0 + x
    k = 0
    hi = x
    lo = 0.0
    r = x
    if ix > 0x3FD62E42:
        negative = (high >> 31) != 0
        if ix >= 0x3FF0A2B2:
            k = int((_INV_LN2 * x) + (-0.5 if negative else 0.5))
        else:
            k = -1 if negative else 1
        hi = x - (float(k) * _LN2_HI)
        lo = float(k) * _LN2_LO
        r = hi - lo
    rr = r * r
    c = r - (rr * (_E1 + (rr * (_E2 + (rr * (_E3 + (rr * (_E4 + (rr * _E5)))))))))
    y = 1.0 + ((((r * c) / (2.0 - c)) - lo) + hi)
    return y if k == 0 else _scale(y, k)


_LG1 = _h("0x1.5555555555593p-1")
_LG2 = _h("0x1.999999997fa04p-2")
_LG3 = _h("0x1.2492494229359p-2")
_LG4 = _h("0x1.c71c51d8e78afp-3")
_LG5 = _h("0x1.7466496cb03dep-3")
_LG6 = _h("0x1.39a09d078c69fp-3")
_LG7 = _h("0x1.2f112df3e5244p-3")
_THIRD = _h("0x1.5555555555555p-2")


def log(x: float) -> float:
    bits = _bits(x)
    hx = bits >> 32
    k = 0
    if (hx >> 31) != 0:
        if (bits & 0x7FFFFFFFFFFFFFFF) == 0:
            return -_INF
        if _isnan(x):
            return x + x
        return _NAN
    if hx < 0x00100000:
        if bits == 0:
            return -_INF
        k = -54
        x = x * _TWO_P54
        hx = _high(x)
    elif hx >= _EXP_INF:
        return x + x
    mant_high = hx & 0x000FFFFF
    half_up = (mant_high + 0x95F64) & 0x100000
    k += ((hx >> 20) - 1023) + (half_up >> 20)
    x = _with_high(x, mant_high | (half_up ^ 0x3FF00000))
    f = x - 1.0
    dk = float(k)
    if ((2 + mant_high) & 0x000FFFFF) < 3:
        if f == 0.0:
            return 0.0 if k == 0 else ((dk * _LN2_HI) + (dk * _LN2_LO))
        r = (f * f) * (0.5 - (_THIRD * f))
        return (f - r) if k == 0 else ((dk * _LN2_HI) - ((r - (dk * _LN2_LO)) - f))
    s = f / (2.0 + f)
    z = s * s
    w = z * z
    t1 = w * (_LG2 + (w * (_LG4 + (w * _LG6))))
    t2 = z * (_LG1 + (w * (_LG3 + (w * (_LG5 + (w * _LG7))))))
    r = t2 + t1
    if 0x6147A <= mant_high <= 0x6B851:
        hfsq = (0.5 * f) * f
        if k == 0:
            return f - (hfsq - (s * (hfsq + r)))
        return (dk * _LN2_HI) - ((hfsq - ((s * (hfsq + r)) + (dk * _LN2_LO))) - f)
    if k == 0:
        return f - (s * (f - r))
    return (dk * _LN2_HI) - (((s * (f - r)) - (dk * _LN2_LO)) - f)


# ---- hypot ----------------------------------------------------------------------------------


def hypot(x: float, y: float) -> float:
    ha = _high(x) & _ABS_MASK
    hb = _high(y) & _ABS_MASK
    if hb > ha:
        ha, hb = hb, ha
        a = abs(y)
        b = abs(x)
    else:
        a = abs(x)
        b = abs(y)
    k = 0
    if (ha - hb) > 0x3C00000:
        return a + b
    if ha > 0x5F300000:
        if ha >= _EXP_INF:
            if a == _INF:
                return a
            if b == _INF:
                return b
            return abs(x + 0.0) - abs(y + 0.0)
        ha -= 0x25800000
        hb -= 0x25800000
        k = 600
        a = _with_high(a, ha)
        b = _with_high(b, hb)
    if hb < 0x20B00000:
        if hb <= 0x000FFFFF:
            if b == 0.0:
                return a
            b = b * _TWO_P1022
            a = a * _TWO_P1022
            k -= 1022
        else:
            ha += 0x25800000
            hb += 0x25800000
            k -= 600
            a = _with_high(a, ha)
            b = _with_high(b, hb)
    w = a - b
    if w > b:
        t1 = _clear_low(a)
        t2 = a - t1
        root = _sqrt((t1 * t1) - ((b * (-b)) - (t2 * (a + t1))))
    else:
        a2 = a + a
        y1 = _clear_low(b)
        y2 = b - y1
        t1 = _clear_low(a2)
        t2 = a2 - t1
        root = _sqrt((t1 * y1) - ((w * (-w)) - ((t1 * y2) + (t2 * b))))
    return root if k == 0 else root * _pow2(k)


# ---- binary32: evaluate in binary64, round once ---------------------------------------------


def sinf(x: float) -> float:
    return _to_f32(sin(_to_f32(x)))


def cosf(x: float) -> float:
    return _to_f32(cos(_to_f32(x)))


def tanf(x: float) -> float:
    return _to_f32(tan(_to_f32(x)))


def asinf(x: float) -> float:
    return _to_f32(asin(_to_f32(x)))


def acosf(x: float) -> float:
    return _to_f32(acos(_to_f32(x)))


def atanf(x: float) -> float:
    return _to_f32(atan(_to_f32(x)))


def atan2f(y: float, x: float) -> float:
    return _to_f32(atan2(_to_f32(y), _to_f32(x)))


def expf(x: float) -> float:
    return _to_f32(exp(_to_f32(x)))


def logf(x: float) -> float:
    return _to_f32(log(_to_f32(x)))


def hypotf(x: float, y: float) -> float:
    return _to_f32(hypot(_to_f32(x), _to_f32(y)))


# AeroLang builtin name -> implementation, per precision (for the Python backend's --exact mode)
F64 = MappingProxyType(
    {
        "sin": sin,
        "cos": cos,
        "tan": tan,
        "asin": asin,
        "acos": acos,
        "atan": atan,
        "atan2": atan2,
        "exp": exp,
        "log": log,
        "hypot": hypot,
    }
)
F32 = MappingProxyType(
    {
        "sin": sinf,
        "cos": cosf,
        "tan": tanf,
        "asin": asinf,
        "acos": acosf,
        "atan": atanf,
        "atan2": atan2f,
        "exp": expf,
        "log": logf,
        "hypot": hypotf,
    }
)
