/*
 * aero_math.c - AeroLang's portable elementary functions in binary64 (and binary32 by one
 * final rounding). Only IEEE-754 + - * /, sqrt and exact bit manipulations are used, each
 * operation rounded to binary64, so the bits are reproducible on any IEEE platform built
 * with -std=c99 -ffp-contract=off. ir/portable_math.py mirrors every operation
 * in the same order; change both together (tests/math checks them bit for bit).
 *
 * Algorithms and minimax coefficients follow Sun's fdlibm (k_sin, k_cos, k_tan, e_asin,
 * e_acos, s_atan, e_exp, e_log, e_hypot), whose licence reads:
 *   Copyright (C) 1993, 2004 by Sun Microsystems, Inc. All rights reserved.
 *   Developed at SunSoft, a Sun Microsystems, Inc. business.
 *   Permission to use, copy, modify, and distribute this software is freely granted,
 *   provided that this notice is preserved.
 * The code here is a rewrite: single exit, no unions, no recursion, unsigned bit fields,
 * its own large-argument reduction and a double-double atan2 quotient. See
 * docs/portable-math.md for the error bounds measured against mpmath.
 */
#include <string.h>
#include <math.h> /* sqrt only: IEEE-754 requires it correctly rounded */

#include "aero_math.h"

#define AM_ABS_MASK 0x7FFFFFFFU       /* high word without the sign bit */
#define AM_EXP_INF 0x7FF00000U        /* high word of +inf */

static const float64_t am_pio2_hi = 0x1.921fb54442d18p+0; /* pi/2 rounded */
static const float64_t am_pio2_lo = 0x1.1a62633145c07p-54; /* pi/2 - am_pio2_hi */
static const float64_t am_pio4_hi = 0x1.921fb54442d18p-1;  /* pi/4 rounded */
static const float64_t am_pi = 0x1.921fb54442d18p+1;       /* pi rounded */

/* ---- exact bit manipulation ------------------------------------------------------------ */

static uint64_t am_bits(float64_t x)
{
    uint64_t u;
    /* cppcheck-suppress misra-c2012-21.15 ; DEV-M001 bit pattern of a float64_t */
    (void)memcpy(&u, &x, sizeof(u));
    return u;
}

static float64_t am_from_bits(uint64_t u)
{
    float64_t x;
    /* cppcheck-suppress misra-c2012-21.15 ; DEV-M001 bit pattern of a float64_t */
    (void)memcpy(&x, &u, sizeof(x));
    return x;
}

static uint32_t am_high(float64_t x)
{
    return (uint32_t)(am_bits(x) >> 32U);
}

static uint32_t am_low(float64_t x)
{
    return (uint32_t)(am_bits(x) & 0xFFFFFFFFU);
}

/* x with its high word replaced: an exact change of exponent or of the leading bits */
static float64_t am_with_high(float64_t x, uint32_t high)
{
    return am_from_bits(((uint64_t)high << 32U) | (uint64_t)am_low(x));
}

/* x with the low 32 bits of its significand cleared, so products of such values are exact */
static float64_t am_clear_low(float64_t x)
{
    return am_from_bits(am_bits(x) & 0xFFFFFFFF00000000ULL);
}

static float64_t am_fabs(float64_t x)
{
    return am_from_bits(am_bits(x) & 0x7FFFFFFFFFFFFFFFULL);
}

/* the biased exponent field of a high word, as a signed number for differences */
static int32_t am_exponent(uint32_t high)
{
    const uint32_t field = (high >> 20U) & 0x7FFU;
    return (int32_t)field;
}

static bool am_is_nan(float64_t x)
{
    return (am_bits(x) & 0x7FFFFFFFFFFFFFFFULL) > 0x7FF0000000000000ULL;
}

/* 2^k for -1022 <= k <= 1023, built from its bit pattern */
static float64_t am_pow2(int32_t k)
{
    const int32_t biased = k + 1023;
    return am_from_bits((uint64_t)biased << 52U);
}

/* y * 2^k with one rounding, for 0.5 <= |y| < 2 and -1076 <= k <= 1024 */
static float64_t am_scale(float64_t y, int32_t k)
{
    float64_t result;
    if (k > 1023) {
        result = (y * 0x1p1023) * am_pow2(k - 1023);
    } else if (k < -1022) {
        /* the first product is exact and normal; only the second one rounds */
        result = (y * 0x1p-969) * am_pow2(k + 969);
    } else {
        result = y * am_pow2(k);
    }
    return result;
}

/* ---- kernels on [-pi/4, pi/4], x + y the reduced argument (fdlibm k_sin, k_cos, k_tan) ---- */

static float64_t am_kernel_sin(float64_t x, float64_t y, bool has_tail)
{
    static const float64_t s1 = -0x1.5555555555549p-3;
    static const float64_t s2 = 0x1.111111110f8a6p-7;
    static const float64_t s3 = -0x1.a01a019c161d5p-13;
    static const float64_t s4 = 0x1.71de357b1fe7dp-19;
    static const float64_t s5 = -0x1.ae5e68a2b9cebp-26;
    static const float64_t s6 = 0x1.5d93a5acfd57cp-33;
    const float64_t z = x * x;
    const float64_t w = z * z;
    const float64_t r = (s2 + (z * (s3 + (z * s4)))) + ((z * w) * (s5 + (z * s6)));
    const float64_t v = z * x;
    float64_t result;
    if (has_tail) {
        result = x - (((z * ((0.5 * y) - (v * r))) - y) - (v * s1));
    } else {
        result = x + (v * (s1 + (z * r)));
    }
    return result;
}

static float64_t am_kernel_cos(float64_t x, float64_t y)
{
    static const float64_t c1 = 0x1.555555555554cp-5;
    static const float64_t c2 = -0x1.6c16c16c15177p-10;
    static const float64_t c3 = 0x1.a01a019cb1590p-16;
    static const float64_t c4 = -0x1.27e4f809c52adp-22;
    static const float64_t c5 = 0x1.1ee9ebdb4b1c4p-29;
    static const float64_t c6 = -0x1.8fae9be8838d4p-37;
    const float64_t z = x * x;
    const float64_t w = z * z;
    const float64_t r = (z * (c1 + (z * (c2 + (z * c3))))) + ((w * w) * (c4 + (z * (c5 + (z * c6)))));
    const float64_t hz = 0.5 * z;
    const float64_t one_minus_hz = 1.0 - hz;
    /* ((1 - one_minus_hz) - hz) recovers the rounding error of one_minus_hz exactly */
    return one_minus_hz + (((1.0 - one_minus_hz) - hz) + ((z * r) - (x * y)));
}

/* tan(x + y) when want_tan, else -1 / tan(x + y); |x| >= 2^-27 */
static float64_t am_kernel_tan(float64_t x_in, float64_t y_in, bool want_tan)
{
    static const float64_t t[13] = {
        0x1.5555555555563p-2, 0x1.111111110fe7ap-3, 0x1.ba1ba1bb341fep-5, 0x1.664f48406d637p-6,
        0x1.226e3e96e8493p-7, 0x1.d6d22c9560328p-9, 0x1.7dbc8fee08315p-10, 0x1.344d8f2f26501p-11,
        0x1.026f71a8d1068p-12, 0x1.47e88a03792a6p-14, 0x1.2b80f32f0a7e9p-14, -0x1.375cbdb605373p-16,
        0x1.b2a7074bf7ad4p-16};
    static const float64_t pio4_lo = 0x1.1a62633145c07p-55;
    const uint32_t high = am_high(x_in);
    const bool negative = (high >> 31U) != 0U;
    /* beyond 0.6744 the series converges slowly: use tan(pi/4 - x) instead */
    const bool near_pio4 = (high & AM_ABS_MASK) >= 0x3FE59428U;
    float64_t x = x_in;
    float64_t y = y_in;
    float64_t z;
    float64_t w;
    float64_t r;
    float64_t v;
    float64_t s;
    float64_t result;
    if (near_pio4) {
        if (negative) {
            x = -x;
            y = -y;
        }
        z = am_pio4_hi - x;
        w = pio4_lo - y;
        x = z + w;
        y = 0.0;
    }
    z = x * x;
    w = z * z;
    r = t[1] + (w * (t[3] + (w * (t[5] + (w * (t[7] + (w * (t[9] + (w * t[11])))))))));
    v = z * (t[2] + (w * (t[4] + (w * (t[6] + (w * (t[8] + (w * (t[10] + (w * t[12]))))))))));
    s = z * x;
    r = y + (z * ((s * (r + v)) + y));
    r = r + (t[0] * s);
    w = x + r;
    if (near_pio4) {
        const float64_t k = want_tan ? 1.0 : -1.0;
        const float64_t sign = negative ? -1.0 : 1.0;
        result = sign * (k - (2.0 * (x - (((w * w) / (w + k)) - r))));
    } else if (want_tan) {
        result = w;
    } else {
        /* -1 / (x + r) with a correction, because w carries the rounding error of x + r */
        float64_t a;
        float64_t a_hi;
        z = am_clear_low(w);
        v = r - (z - x);
        a = -1.0 / w;
        a_hi = am_clear_low(a);
        s = 1.0 + (a_hi * z);
        result = a_hi + (a * (s + (a_hi * v)));
    }
    return result;
}

/* ---- argument reduction x = n * pi/2 + (y[0] + y[1]) ----------------------------------- */

/* a * b = p + e exactly (Dekker's product, no fused multiply-add) when nothing over- or underflows */
static void am_two_prod(float64_t a, float64_t b, float64_t *p, float64_t *e)
{
    static const float64_t splitter = 0x1.0000002p27; /* 2^27 + 1 (Veltkamp) */
    const float64_t ca = splitter * a;
    const float64_t a_hi = ca - (ca - a);
    const float64_t a_lo = a - a_hi;
    const float64_t cb = splitter * b;
    const float64_t b_hi = cb - (cb - b);
    const float64_t b_lo = b - b_hi;
    const float64_t prod = a * b;
    *p = prod;
    *e = ((((a_hi * b_hi) - prod) + (a_hi * b_lo)) + (a_lo * b_hi)) + (a_lo * b_lo);
}

/* bits [lo, lo + 31] of a 192-bit number held in 6 little-endian words; bits below 0 read 0 */
static uint32_t am_word_at(const uint32_t v[6], int32_t lo)
{
    uint32_t result = 0U;
    if (lo >= 0) {
        const uint32_t index = (uint32_t)lo / 32U;
        const uint32_t shift = (uint32_t)lo % 32U;
        if (index < 6U) {
            result = v[index] >> shift;
            if ((shift != 0U) && ((index + 1U) < 6U)) {
                result |= v[index + 1U] << (32U - shift);
            }
        }
    } else if (lo > -32) {
        result = v[0] << (uint32_t)(-lo);
    } else {
        result = 0U;
    }
    return result;
}

/*
 * Payne-Hanek reduction of a finite |x| >= 2^20 * pi/2 in exact integer arithmetic:
 * |x| = m * 2^e, and the 192 bits of 2/pi starting at weight 2^(1-e) give
 * |x| * 2/pi mod 4 to 190 fractional bits, more than the 61 + 53 a binary64 can need.
 */
static uint32_t am_reduce_large(float64_t ax, float64_t *r_hi, float64_t *r_lo)
{
    /* two zero words, then 2/pi = 0.A2F9836E 4E441529 ... (1184 bits) */
    static const uint32_t two_over_pi[39] = {
        0x00000000U, 0x00000000U, 0xA2F9836EU, 0x4E441529U, 0xFC2757D1U, 0xF534DDC0U,
        0xDB629599U, 0x3C439041U, 0xFE5163ABU, 0xDEBBC561U, 0xB7246E3AU, 0x424DD2E0U,
        0x06492EEAU, 0x09D1921CU, 0xFE1DEB1CU, 0xB129A73EU, 0xE88235F5U, 0x2EBB4484U,
        0xE99C7026U, 0xB45F7E41U, 0x3991D639U, 0x835339F4U, 0x9C845F8BU, 0xBDF9283BU,
        0x1FF897FFU, 0xDE05980FU, 0xEF2F118BU, 0x5A0A6D1FU, 0x6D367ECFU, 0x27CB09B7U,
        0x4F463F66U, 0x9E5FEA2DU, 0x7527BAC7U, 0xEBE5F17BU, 0x3D0739F7U, 0x8A5292EAU,
        0x6BFB5FB1U, 0x1F8D5D08U, 0x56033046U};
    const uint64_t bits = am_bits(ax);
    const uint32_t biased_exp = (uint32_t)(bits >> 52U);
    const uint64_t m = (bits & 0x000FFFFFFFFFFFFFULL) | 0x0010000000000000ULL;
    const uint32_t m_lo = (uint32_t)(m & 0xFFFFFFFFU);
    const uint32_t m_hi = (uint32_t)(m >> 32U);
    /* bit offset, counted from the top of two_over_pi[0], of the 2/pi bit of weight 2^(1-e) */
    const uint32_t offset = biased_exp - 1013U;
    const uint32_t word = offset / 32U;
    const uint32_t shift = offset % 32U;
    uint32_t g[6];
    uint32_t f[6];
    uint64_t acc = 0U;
    uint32_t quadrant;
    bool round_up;
    uint32_t k;
    int32_t top = -1;
    bool found = false;
    for (k = 0U; k < 6U; k++) {
        const uint32_t upper = two_over_pi[(word + 5U) - k];
        const uint32_t lower = two_over_pi[(word + 6U) - k];
        g[k] = (shift == 0U) ? upper : ((upper << shift) | (lower >> (32U - shift)));
    }
    /* f = (m * g) mod 2^192 */
    for (k = 0U; k < 6U; k++) {
        acc = ((uint64_t)g[k] * m_lo) + (acc >> 32U);
        f[k] = (uint32_t)(acc & 0xFFFFFFFFU);
    }
    acc = 0U;
    for (k = 0U; k < 5U; k++) {
        acc = ((uint64_t)g[k] * m_hi) + (uint64_t)f[k + 1U] + (acc >> 32U);
        f[k + 1U] = (uint32_t)(acc & 0xFFFFFFFFU);
    }
    /* top two bits: quadrant; the other 190: fraction, rounded to the nearest quadrant */
    quadrant = f[5] >> 30U;
    round_up = (f[5] & 0x20000000U) != 0U;
    f[5] &= 0x3FFFFFFFU;
    if (round_up) {
        /* 2^192 - f = ~f + 1, the carry rippling up through the words */
        bool carry = true;
        quadrant += 1U;
        for (k = 0U; k < 6U; k++) {
            if (carry) {
                f[k] = ~f[k] + 1U;
                carry = f[k] == 0U;
            } else {
                f[k] = ~f[k];
            }
        }
        f[5] &= 0x3FFFFFFFU;
    }
    for (k = 6U; (k > 0U) && (!found); k--) {
        const uint32_t limb = f[k - 1U];
        if (limb != 0U) {
            uint32_t b = 31U;
            while ((limb >> b) == 0U) {
                b--;
            }
            const uint32_t position = ((k - 1U) * 32U) + b;
            top = (int32_t)position;
            found = true;
        }
    }
    if (!found) {
        *r_hi = 0.0;
        *r_lo = 0.0;
    } else {
        /* the fraction's leading 53 bits and the next 53, each an exact binary64 */
        const uint64_t w1 = ((uint64_t)am_word_at(f, top - 31) << 32U) | (uint64_t)am_word_at(f, top - 63);
        const uint64_t w2 = ((uint64_t)am_word_at(f, top - 95) << 32U) | (uint64_t)am_word_at(f, top - 127);
        const uint64_t lead = w1 >> 11U;
        const uint64_t next = ((w1 & 0x7FFU) << 42U) | (w2 >> 22U);
        const float64_t frac_hi = (float64_t)lead * am_pow2(top - 242);
        const float64_t frac_lo = (float64_t)next * am_pow2(top - 295);
        float64_t p;
        float64_t e;
        float64_t tail;
        float64_t hi;
        am_two_prod(frac_hi, am_pio2_hi, &p, &e);
        tail = e + ((frac_hi * am_pio2_lo) + (frac_lo * am_pio2_hi));
        hi = p + tail;
        *r_lo = tail - (hi - p);
        *r_hi = round_up ? -hi : hi;
        if (round_up) {
            *r_lo = -*r_lo;
        }
    }
    return quadrant & 3U;
}

/*
 * Quadrant n (mod 4) and y[0] + y[1] = x - n * pi/2 for pi/4 < |x| < inf.
 * Below 2^20 * pi/2: Cody-Waite with pi/2 in three 33-bit pieces, each n * piece exact,
 * adding pieces until the cancellation is covered (fdlibm's medium case). Beyond: exact.
 */
static uint32_t am_rem_pio2(float64_t x, float64_t y[2])
{
    static const float64_t inv_pio2 = 0x1.45f306dc9c883p-1;
    static const float64_t pio2_1 = 0x1.921fb54400000p+0;
    static const float64_t pio2_1t = 0x1.0b4611a626331p-34;
    static const float64_t pio2_2 = 0x1.0b4611a600000p-34;
    static const float64_t pio2_2t = 0x1.3198a2e037073p-69;
    static const float64_t pio2_3 = 0x1.3198a2e000000p-69;
    static const float64_t pio2_3t = 0x1.b839a252049c1p-104;
    static const float64_t round_shift = 0x1.8p52; /* adding it rounds to an integer */
    const uint32_t high = am_high(x);
    const uint32_t ix = high & AM_ABS_MASK;
    uint32_t n;
    if (ix < 0x413921FBU) {
        const float64_t fn = ((x * inv_pio2) + round_shift) - round_shift;
        const int32_t exp_x = am_exponent(ix);
        float64_t r = x - (fn * pio2_1);
        float64_t w = fn * pio2_1t;
        int32_t lost;
        n = (uint32_t)(int32_t)fn;
        y[0] = r - w;
        lost = exp_x - am_exponent(am_high(y[0]));
        if (lost > 16) {
            float64_t t = r;
            w = fn * pio2_2;
            r = t - w;
            w = (fn * pio2_2t) - ((t - r) - w);
            y[0] = r - w;
            lost = exp_x - am_exponent(am_high(y[0]));
            if (lost > 49) {
                t = r;
                w = fn * pio2_3;
                r = t - w;
                w = (fn * pio2_3t) - ((t - r) - w);
                y[0] = r - w;
            }
        }
        y[1] = (r - y[0]) - w;
    } else {
        float64_t hi;
        float64_t lo;
        n = am_reduce_large(am_fabs(x), &hi, &lo);
        if ((high >> 31U) != 0U) {
            y[0] = -hi;
            y[1] = -lo;
            n = (4U - n) & 3U;
        } else {
            y[0] = hi;
            y[1] = lo;
        }
    }
    return n & 3U;
}

/* ---- sin, cos, tan ---------------------------------------------------------------------- */

/* cppcheck-suppress misra-c2012-8.7 ; DEV-M003 public runtime API, called from generated code */
float64_t aero_sin(float64_t x)
{
    const uint32_t ix = am_high(x) & AM_ABS_MASK;
    float64_t result;
    if (ix <= 0x3FE921FBU) {
        /* |x| < 2^-26: sin(x) rounds to x, which also keeps -0 and subnormals exact */
        result = (ix < 0x3E500000U) ? x : am_kernel_sin(x, 0.0, false);
    } else if (ix >= AM_EXP_INF) {
        result = x - x; /* NaN for inf and NaN */
    } else {
        float64_t y[2];
        const uint32_t n = am_rem_pio2(x, y);
        if (n == 0U) {
            result = am_kernel_sin(y[0], y[1], true);
        } else if (n == 1U) {
            result = am_kernel_cos(y[0], y[1]);
        } else if (n == 2U) {
            result = -am_kernel_sin(y[0], y[1], true);
        } else {
            result = -am_kernel_cos(y[0], y[1]);
        }
    }
    return result;
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-M003 public runtime API, called from generated code */
float64_t aero_cos(float64_t x)
{
    const uint32_t ix = am_high(x) & AM_ABS_MASK;
    float64_t result;
    if (ix <= 0x3FE921FBU) {
        /* |x| < 2^-27 * sqrt(2): cos(x) rounds to 1 */
        result = (ix < 0x3E46A09EU) ? 1.0 : am_kernel_cos(x, 0.0);
    } else if (ix >= AM_EXP_INF) {
        result = x - x;
    } else {
        float64_t y[2];
        const uint32_t n = am_rem_pio2(x, y);
        if (n == 0U) {
            result = am_kernel_cos(y[0], y[1]);
        } else if (n == 1U) {
            result = -am_kernel_sin(y[0], y[1], true);
        } else if (n == 2U) {
            result = -am_kernel_cos(y[0], y[1]);
        } else {
            result = am_kernel_sin(y[0], y[1], true);
        }
    }
    return result;
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-M003 public runtime API, called from generated code */
float64_t aero_tan(float64_t x)
{
    const uint32_t ix = am_high(x) & AM_ABS_MASK;
    float64_t result;
    if (ix <= 0x3FE921FBU) {
        result = (ix < 0x3E400000U) ? x : am_kernel_tan(x, 0.0, true);
    } else if (ix >= AM_EXP_INF) {
        result = x - x;
    } else {
        float64_t y[2];
        const uint32_t n = am_rem_pio2(x, y);
        result = am_kernel_tan(y[0], y[1], (n & 1U) == 0U);
    }
    return result;
}

/* ---- asin, acos (fdlibm e_asin, e_acos) ------------------------------------------------- */

/* (asin(s) - s) / s^3 as a rational function of z = s^2, for 0 <= z <= 0.25 */
static float64_t am_asin_ratio(float64_t z)
{
    static const float64_t p0 = 0x1.5555555555555p-3;
    static const float64_t p1 = -0x1.4d61203eb6f7dp-2;
    static const float64_t p2 = 0x1.9c1550e884455p-3;
    static const float64_t p3 = -0x1.48228b5688f3bp-5;
    static const float64_t p4 = 0x1.9efe07501b288p-11;
    static const float64_t p5 = 0x1.23de10dfdf709p-15;
    static const float64_t q1 = -0x1.33a271c8a2d4bp+1;
    static const float64_t q2 = 0x1.02ae59c598ac8p+1;
    static const float64_t q3 = -0x1.6066c1b8d0159p-1;
    static const float64_t q4 = 0x1.3b8c5b12e9282p-4;
    const float64_t p = z * (p0 + (z * (p1 + (z * (p2 + (z * (p3 + (z * (p4 + (z * p5))))))))));
    const float64_t q = 1.0 + (z * (q1 + (z * (q2 + (z * (q3 + (z * q4)))))));
    return p / q;
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-M003 public runtime API, called from generated code */
float64_t aero_asin(float64_t x)
{
    const uint32_t high = am_high(x);
    const uint32_t ix = high & AM_ABS_MASK;
    float64_t result;
    if (ix >= 0x3FF00000U) {
        if (((ix - 0x3FF00000U) | am_low(x)) == 0U) {
            result = (x * am_pio2_hi) + (x * am_pio2_lo); /* asin(+-1) = +-pi/2 */
        } else {
            result = (x - x) / (x - x); /* |x| > 1 or NaN */
        }
    } else if (ix < 0x3FE00000U) {
        if (ix < 0x3E500000U) {
            result = x; /* |x| < 2^-26 */
        } else {
            result = x + (x * am_asin_ratio(x * x));
        }
    } else {
        /* 0.5 <= |x| < 1: asin(x) = pi/2 - 2 asin(sqrt((1 - |x|) / 2)) */
        const float64_t t = (1.0 - am_fabs(x)) * 0.5;
        const float64_t r = am_asin_ratio(t);
        const float64_t s = sqrt(t);
        float64_t v;
        if (ix >= 0x3FEF3333U) {
            v = am_pio2_hi - ((2.0 * (s + (s * r))) - am_pio2_lo);
        } else {
            /* s = s_hi + c with s_hi exact to 21 bits, so 2 * s_hi is subtracted exactly */
            const float64_t s_hi = am_clear_low(s);
            const float64_t c = (t - (s_hi * s_hi)) / (s + s_hi);
            const float64_t p = ((2.0 * s) * r) - (am_pio2_lo - (2.0 * c));
            const float64_t q = am_pio4_hi - (2.0 * s_hi);
            v = am_pio4_hi - (p - q);
        }
        result = ((high >> 31U) != 0U) ? -v : v;
    }
    return result;
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-M003 public runtime API, called from generated code */
float64_t aero_acos(float64_t x)
{
    const uint32_t high = am_high(x);
    const uint32_t ix = high & AM_ABS_MASK;
    const bool negative = (high >> 31U) != 0U;
    float64_t result;
    if (ix >= 0x3FF00000U) {
        if (((ix - 0x3FF00000U) | am_low(x)) == 0U) {
            result = negative ? (am_pi + (2.0 * am_pio2_lo)) : 0.0;
        } else {
            result = (x - x) / (x - x);
        }
    } else if (ix < 0x3FE00000U) {
        if (ix <= 0x3C600000U) {
            result = am_pio2_hi + am_pio2_lo; /* |x| < 2^-57 */
        } else {
            result = am_pio2_hi - (x - (am_pio2_lo - (x * am_asin_ratio(x * x))));
        }
    } else if (negative) {
        /* acos(x) = pi - 2 asin(sqrt((1 + x) / 2)) */
        const float64_t z = (1.0 + x) * 0.5;
        const float64_t s = sqrt(z);
        const float64_t w = (am_asin_ratio(z) * s) - am_pio2_lo;
        result = am_pi - (2.0 * (s + w));
    } else {
        /* acos(x) = 2 asin(sqrt((1 - x) / 2)) with sqrt split as s_hi + c */
        const float64_t z = (1.0 - x) * 0.5;
        const float64_t s = sqrt(z);
        const float64_t s_hi = am_clear_low(s);
        const float64_t c = (z - (s_hi * s_hi)) / (s + s_hi);
        const float64_t w = (am_asin_ratio(z) * s) + c;
        result = 2.0 * (s_hi + w);
    }
    return result;
}

/* ---- atan, atan2 (fdlibm s_atan, e_atan2) ----------------------------------------------- */

/*
 * atan(|x|) + corr = *hi + *lo for finite x, where corr is a correction far below ulp(x)
 * (atan2's t / (1 + x^2) for an argument x + t; 0 for atan). *hi is an exact table value
 * atan(c) or 0, so callers can subtract it exactly; the sign of x is applied by the caller.
 */
static void am_atan_parts(float64_t ax_in, float64_t corr, float64_t *hi, float64_t *lo)
{
    static const float64_t atan_hi[4] = {0x1.dac670561bb4fp-2, 0x1.921fb54442d18p-1,
                                         0x1.f730bd281f69bp-1, 0x1.921fb54442d18p+0};
    static const float64_t atan_lo[4] = {0x1.a2b7f222f65e2p-56, 0x1.1a62633145c07p-55,
                                         0x1.007887af0cbbdp-56, 0x1.1a62633145c07p-54};
    static const float64_t a[11] = {
        0x1.555555555550dp-2, -0x1.999999998ebc4p-3, 0x1.24924920083ffp-3, -0x1.c71c6fe231671p-4,
        0x1.745cdc54c206ep-4, -0x1.3b0f2af749a6dp-4, 0x1.10d66a0d03d51p-4, -0x1.dde2d52defd9ap-5,
        0x1.97b4b24760debp-5, -0x1.2b4442c6a6c2fp-5, 0x1.0ad3ae322da11p-6};
    const uint32_t ix = am_high(ax_in);
    float64_t x = ax_in;
    if (ix >= 0x44100000U) {
        *hi = atan_hi[3]; /* |x| >= 2^66 */
        *lo = atan_lo[3];
    } else if ((ix < 0x3E400000U) && (corr == 0.0)) {
        *hi = 0.0; /* |x| < 2^-27 */
        *lo = x;
    } else {
        uint32_t id = 4U; /* 4: no reduction */
        float64_t z;
        float64_t w;
        float64_t s1;
        float64_t s2;
        if (ix >= 0x3FDC0000U) {
            /* atan(x) = atan(c) + atan((x - c) / (1 + c x)) for c in {0.5, 1, 1.5, inf} */
            if (ix < 0x3FE60000U) {
                id = 0U;
                x = ((2.0 * x) - 1.0) / (2.0 + x);
            } else if (ix < 0x3FF30000U) {
                id = 1U;
                x = (x - 1.0) / (x + 1.0);
            } else if (ix < 0x40038000U) {
                id = 2U;
                x = (x - 1.5) / (1.0 + (1.5 * x));
            } else {
                id = 3U;
                x = -1.0 / x;
            }
        }
        z = x * x;
        w = z * z;
        s1 = z * (a[0] + (w * (a[2] + (w * (a[4] + (w * (a[6] + (w * (a[8] + (w * a[10]))))))))));
        s2 = w * (a[1] + (w * (a[3] + (w * (a[5] + (w * (a[7] + (w * a[9]))))))));
        if (id == 4U) {
            *hi = 0.0;
            *lo = x - ((x * (s1 + s2)) - corr);
        } else {
            *hi = atan_hi[id];
            *lo = -(((x * (s1 + s2)) - (atan_lo[id] + corr)) - x);
        }
    }
}

/* atan(|x|) + corr rounded once */
static float64_t am_atan_abs(float64_t ax, float64_t corr)
{
    float64_t hi;
    float64_t lo;
    am_atan_parts(ax, corr, &hi, &lo);
    return (hi == 0.0) ? lo : (hi + lo);
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-M003 public runtime API, called from generated code */
float64_t aero_atan(float64_t x)
{
    float64_t result;
    if (am_is_nan(x)) {
        result = x + x;
    } else {
        const float64_t v = am_atan_abs(am_fabs(x), 0.0);
        result = ((am_high(x) >> 31U) != 0U) ? -v : v;
    }
    return result;
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-M003 public runtime API, called from generated code */
float64_t aero_atan2(float64_t y, float64_t x)
{
    static const float64_t pio4 = 0x1.921fb54442d18p-1;
    static const float64_t pi_lo = 0x1.1a62633145c07p-53; /* pi - am_pi */
    const uint32_t hx = am_high(x);
    const uint32_t hy = am_high(y);
    const uint32_t ix = hx & AM_ABS_MASK;
    const uint32_t iy = hy & AM_ABS_MASK;
    const bool x_negative = (hx >> 31U) != 0U;
    const bool y_negative = (hy >> 31U) != 0U;
    const bool x_zero = (ix | am_low(x)) == 0U;
    const bool y_zero = (iy | am_low(y)) == 0U;
    float64_t result;
    float64_t angle; /* in [0, pi], the sign of y applied last */
    if (am_is_nan(x) || am_is_nan(y)) {
        angle = x + y;
    } else if (y_zero) {
        angle = x_negative ? am_pi : 0.0; /* atan2(+-0, -0) = +-pi, atan2(+-0, +0) = +-0 */
    } else if (x_zero) {
        angle = am_pio2_hi;
    } else if (ix == AM_EXP_INF) {
        if ((iy == AM_EXP_INF) && x_negative) {
            angle = 3.0 * pio4;
        } else if (iy == AM_EXP_INF) {
            angle = pio4;
        } else {
            angle = x_negative ? am_pi : 0.0;
        }
    } else if (iy == AM_EXP_INF) {
        angle = am_pio2_hi;
    } else {
        const int32_t k = am_exponent(iy) - am_exponent(ix);
        if (k > 60) {
            angle = am_pio2_hi + (0.5 * pi_lo); /* |y / x| > 2^60 */
        } else if (x_negative && (k < -60)) {
            angle = am_pi; /* pi - tiny */
        } else {
            float64_t ax = am_fabs(x);
            float64_t ay = am_fabs(y);
            float64_t z;
            if (k < -60) {
                z = am_atan_abs(ay / ax, 0.0); /* atan(q) = q: one rounding of q is all */
            } else {
                float64_t z_hi;
                float64_t z_lo;
                /* |y| / |x| = q + t with t = remainder / |x| exactly (Dekker's product), and
                   atan(q + t) = atan(q) + t / (1 + q^2) to far below an ulp. The exact power-
                   of-2 scaling keeps the product free of overflow and underflow, since |y|
                   and |x| are within 2^61 of each other here. */
                float64_t q;
                float64_t p;
                float64_t e;
                if (ix >= 0x70000000U) {
                    ax = ax * 0x1p-600;
                    ay = ay * 0x1p-600;
                } else if (ix < 0x10000000U) {
                    ax = ax * 0x1p600;
                    ay = ay * 0x1p600;
                } else {
                    /* already in range */
                }
                q = ay / ax;
                am_two_prod(q, ax, &p, &e);
                am_atan_parts(q, ((ay - p) - e) / (ax * (1.0 + (q * q))), &z_hi, &z_lo);
                if (x_negative) {
                    /* pi - z with pi - z_hi summed exactly (Knuth's two-sum) */
                    const float64_t d = am_pi - z_hi;
                    const float64_t d_virt = d - am_pi;
                    const float64_t d_err = (am_pi - (d - d_virt)) + ((-z_hi) - d_virt);
                    z = d + ((d_err + pi_lo) - z_lo);
                } else {
                    z = (z_hi == 0.0) ? z_lo : (z_hi + z_lo);
                }
            }
            angle = z;
        }
    }
    if (am_is_nan(angle)) {
        result = angle;
    } else {
        result = y_negative ? -angle : angle;
    }
    return result;
}

/* ---- exp, log (fdlibm e_exp, e_log) ----------------------------------------------------- */

/* cppcheck-suppress misra-c2012-8.7 ; DEV-M003 public runtime API, called from generated code */
float64_t aero_exp(float64_t x)
{
    static const float64_t ln2_hi = 0x1.62e42fee00000p-1;
    static const float64_t ln2_lo = 0x1.a39ef35793c76p-33;
    static const float64_t inv_ln2 = 0x1.71547652b82fep+0;
    static const float64_t p1 = 0x1.555555555553ep-3;
    static const float64_t p2 = -0x1.6c16c16bebd93p-9;
    static const float64_t p3 = 0x1.1566aaf25de2cp-14;
    static const float64_t p4 = -0x1.bbd41c5d26bf1p-20;
    static const float64_t p5 = 0x1.6376972bea4d0p-25;
    static const float64_t overflow_at = 0x1.62e42fefa39efp+9;   /* above: exp(x) > DBL_MAX */
    static const float64_t underflow_at = -0x1.74910d52d3051p+9; /* below: exp(x) < 2^-1075 */
    const uint32_t high = am_high(x);
    const bool negative = (high >> 31U) != 0U;
    const uint32_t ix = high & AM_ABS_MASK;
    float64_t result;
    if (am_is_nan(x)) {
        result = x + x;
    } else if (x > overflow_at) {
        result = x * 0x1p1023; /* +inf */
    } else if (x < underflow_at) {
        result = 0.0;
    } else if (ix <= 0x3E300000U) {
        result = 1.0 + x; /* |x| <= 2^-28 */
    } else {
        /* x = k ln2 + (hi - lo), |hi - lo| <= ln2 / 2; k * ln2_hi is exact */
        int32_t k = 0;
        float64_t hi = x;
        float64_t lo = 0.0;
        float64_t r = x;
        float64_t rr;
        float64_t c;
        float64_t y;
        if (ix > 0x3FD62E42U) {
            if (ix >= 0x3FF0A2B2U) {
                const float64_t kf = (inv_ln2 * x) + (negative ? -0.5 : 0.5);
                k = (int32_t)kf; /* truncation: k = round(x / ln2) */
            } else if (negative) {
                k = -1;
            } else {
                k = 1;
            }
            hi = x - ((float64_t)k * ln2_hi);
            lo = (float64_t)k * ln2_lo;
            r = hi - lo;
        }
        rr = r * r;
        c = r - (rr * (p1 + (rr * (p2 + (rr * (p3 + (rr * (p4 + (rr * p5)))))))));
        y = 1.0 + ((((r * c) / (2.0 - c)) - lo) + hi);
        result = (k == 0) ? y : am_scale(y, k);
    }
    return result;
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-M003 public runtime API, called from generated code */
float64_t aero_log(float64_t x_in)
{
    static const float64_t ln2_hi = 0x1.62e42fee00000p-1;
    static const float64_t ln2_lo = 0x1.a39ef35793c76p-33;
    static const float64_t lg1 = 0x1.5555555555593p-1;
    static const float64_t lg2 = 0x1.999999997fa04p-2;
    static const float64_t lg3 = 0x1.2492494229359p-2;
    static const float64_t lg4 = 0x1.c71c51d8e78afp-3;
    static const float64_t lg5 = 0x1.7466496cb03dep-3;
    static const float64_t lg6 = 0x1.39a09d078c69fp-3;
    static const float64_t lg7 = 0x1.2f112df3e5244p-3;
    float64_t x = x_in;
    uint32_t hx = am_high(x);
    int32_t k = 0;
    float64_t result = 0.0;
    bool done = false;
    if ((hx >> 31U) != 0U) {
        done = true;
        if ((am_bits(x) << 1U) == 0U) {
            result = am_from_bits(0xFFF0000000000000ULL); /* log(-0) = -inf */
        } else if (am_is_nan(x)) {
            result = x + x;
        } else {
            result = am_from_bits(0x7FF8000000000000ULL); /* log(x < 0) = NaN */
        }
    } else if (hx < 0x00100000U) {
        if ((hx | am_low(x)) == 0U) {
            done = true;
            result = am_from_bits(0xFFF0000000000000ULL); /* log(+0) = -inf */
        } else {
            k = -54; /* subnormal: scale into the normal range exactly */
            x = x * 0x1p54;
            hx = am_high(x);
        }
    } else if (hx >= AM_EXP_INF) {
        done = true;
        result = x + x; /* +inf or NaN */
    } else {
        done = false;
    }
    if (!done) {
        /* x = 2^k (1 + f) with sqrt(2)/2 < 1 + f < sqrt(2) */
        const uint32_t mant_high = hx & 0x000FFFFFU;
        const uint32_t half_up = (mant_high + 0x95F64U) & 0x100000U;
        float64_t f;
        float64_t dk;
        const uint32_t half_bit = half_up >> 20U;
        k += (am_exponent(hx) - 1023) + (int32_t)half_bit;
        x = am_with_high(x, mant_high | (half_up ^ 0x3FF00000U));
        f = x - 1.0;
        dk = (float64_t)k;
        if (((2U + mant_high) & 0x000FFFFFU) < 3U) {
            /* |f| < 2^-20 */
            if (f == 0.0) {
                result = (k == 0) ? 0.0 : ((dk * ln2_hi) + (dk * ln2_lo));
            } else {
                const float64_t r = (f * f) * (0.5 - (0x1.5555555555555p-2 * f));
                if (k == 0) {
                    result = f - r;
                } else {
                    result = (dk * ln2_hi) - ((r - (dk * ln2_lo)) - f);
                }
            }
        } else {
            /* log(1 + f) = f - s (f - R) with s = f / (2 + f), R the Remez fit in s^2 */
            const float64_t s = f / (2.0 + f);
            const float64_t z = s * s;
            const float64_t w = z * z;
            const float64_t t1 = w * (lg2 + (w * (lg4 + (w * lg6))));
            const float64_t t2 = z * (lg1 + (w * (lg3 + (w * (lg5 + (w * lg7))))));
            const float64_t r = t2 + t1;
            if ((mant_high >= 0x6147AU) && (mant_high <= 0x6B851U)) {
                const float64_t hfsq = (0.5 * f) * f;
                result = (k == 0) ? (f - (hfsq - (s * (hfsq + r))))
                                  : ((dk * ln2_hi) - ((hfsq - ((s * (hfsq + r)) + (dk * ln2_lo))) - f));
            } else {
                result = (k == 0) ? (f - (s * (f - r))) : ((dk * ln2_hi) - (((s * (f - r)) - (dk * ln2_lo)) - f));
            }
        }
    }
    return result;
}

/* ---- hypot (fdlibm e_hypot) ------------------------------------------------------------- */

/* cppcheck-suppress misra-c2012-8.7 ; DEV-M003 public runtime API, called from generated code */
float64_t aero_hypot(float64_t x, float64_t y)
{
    uint32_t ha = am_high(x) & AM_ABS_MASK;
    uint32_t hb = am_high(y) & AM_ABS_MASK;
    float64_t a;
    float64_t b;
    float64_t result = 0.0;
    int32_t k = 0;
    bool done = false;
    if (hb > ha) {
        const uint32_t swap = ha;
        ha = hb;
        hb = swap;
        a = am_fabs(y);
        b = am_fabs(x);
    } else {
        a = am_fabs(x);
        b = am_fabs(y);
    }
    if ((ha - hb) > 0x3C00000U) {
        done = true;
        result = a + b; /* a / b > 2^60 */
    } else if (ha > 0x5F300000U) {
        if (ha >= AM_EXP_INF) {
            /* an infinity wins over a NaN */
            done = true;
            result = am_fabs(x + 0.0) - am_fabs(y + 0.0);
            if (am_bits(a) == 0x7FF0000000000000ULL) {
                result = a;
            }
            if (am_bits(b) == 0x7FF0000000000000ULL) {
                result = b;
            }
        } else {
            ha -= 0x25800000U; /* a, b > 2^500: scale by 2^-600 */
            hb -= 0x25800000U;
            k = 600;
            a = am_with_high(a, ha);
            b = am_with_high(b, hb);
        }
    } else {
        done = false;
    }
    if ((!done) && (hb < 0x20B00000U)) {
        if (hb <= 0x000FFFFFU) {
            if ((hb | am_low(b)) == 0U) {
                done = true;
                result = a;
            } else {
                b = b * 0x1p1022; /* subnormal b: scale both by 2^1022 */
                a = a * 0x1p1022;
                k -= 1022;
            }
        } else {
            ha += 0x25800000U; /* b < 2^-500: scale by 2^600 */
            hb += 0x25800000U;
            k -= 600;
            a = am_with_high(a, ha);
            b = am_with_high(b, hb);
        }
    }
    if (!done) {
        /* a*a + b*b with the large products split so that their rounding is recovered */
        const float64_t w = a - b;
        float64_t root;
        if (w > b) {
            const float64_t t1 = am_clear_low(a);
            const float64_t t2 = a - t1;
            root = sqrt((t1 * t1) - ((b * (-b)) - (t2 * (a + t1))));
        } else {
            const float64_t a2 = a + a;
            const float64_t y1 = am_clear_low(b);
            const float64_t y2 = b - y1;
            const float64_t t1 = am_clear_low(a2);
            const float64_t t2 = a2 - t1;
            root = sqrt((t1 * y1) - ((w * (-w)) - ((t1 * y2) + (t2 * b))));
        }
        result = (k == 0) ? root : (root * am_pow2(k));
    }
    return result;
}

/* ---- binary32: evaluate in binary64, round once ------------------------------------------ */

float32_t aero_sinf(float32_t x)
{
    return (float32_t)aero_sin((float64_t)x);
}

float32_t aero_cosf(float32_t x)
{
    return (float32_t)aero_cos((float64_t)x);
}

float32_t aero_tanf(float32_t x)
{
    return (float32_t)aero_tan((float64_t)x);
}

float32_t aero_asinf(float32_t x)
{
    return (float32_t)aero_asin((float64_t)x);
}

float32_t aero_acosf(float32_t x)
{
    return (float32_t)aero_acos((float64_t)x);
}

float32_t aero_atanf(float32_t x)
{
    return (float32_t)aero_atan((float64_t)x);
}

float32_t aero_atan2f(float32_t y, float32_t x)
{
    return (float32_t)aero_atan2((float64_t)y, (float64_t)x);
}

float32_t aero_expf(float32_t x)
{
    return (float32_t)aero_exp((float64_t)x);
}

float32_t aero_logf(float32_t x)
{
    return (float32_t)aero_log((float64_t)x);
}

float32_t aero_hypotf(float32_t x, float32_t y)
{
    return (float32_t)aero_hypot((float64_t)x, (float64_t)y);
}
