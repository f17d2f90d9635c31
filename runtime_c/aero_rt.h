/*
 * aero_rt.h - the non-IEEE semantics of AeroLang (docs/language.md, "Execution model") for generated C.
 *
 * Everything here is defined behaviour in ISO C99 on any platform with a 32-bit int or
 * narrower: I32 arithmetic wraps modulo 2^32 (computed in uint32_t, converted back without
 * an implementation-defined conversion), division is floor division and x / 0 == 0,
 * float-to-I32 conversion truncates, saturates and maps NaN to 0 (never left to the
 * hardware: x86 and ARM disagree), and min/max/clamp follow the language's definitions,
 * NaN behaviour included. ir/semantics.py is the Python reference of the same rules.
 *
 * The functions are static inline so that gcc -O2 compiles them to the same instructions a
 * hand-written controller would use. Names start with aero_; the generator never emits
 * that prefix for a user's name.
 */
#ifndef AERO_RT_H
#define AERO_RT_H

#include <math.h>

#include "aero_types.h"
#include "aero_math.h"

/* The runtime version this header implements; a generated file stops with #error when
   it was generated for another one (see the generated <module>.h). */
#if AERO_RUNTIME_VERSION != 100L
#error "aero_rt.h does not match aero_types.h: copy both from the same AeroLang release"
#endif

/* --- I32: wrapping arithmetic ------------------------------------------------------------ */

/* INT32_MIN spelled so that its essential type is signed 32-bit for the MISRA checker too
   (cppcheck's own INT32_MIN reads as a 64-bit constant) */
#define AERO_I32_MIN (-INT32_MAX - 1)

/* The int32_t with the same two's-complement bits as u (C99 6.3.1.3 leaves a direct cast
   of a value above INT32_MAX implementation-defined; this form is exact everywhere). */
static inline int32_t aero_i32_from_bits(uint32_t u)
{
    int32_t r;
    if (u <= (uint32_t)INT32_MAX) {
        r = (int32_t)u;
    } else {
        const uint32_t low = u - 0x80000000U;
        r = (int32_t)low + AERO_I32_MIN;
    }
    return r;
}

static inline int32_t aero_add_i32(int32_t a, int32_t b)
{
    const uint32_t sum = (uint32_t)a + (uint32_t)b;
    return aero_i32_from_bits(sum);
}

static inline int32_t aero_sub_i32(int32_t a, int32_t b)
{
    const uint32_t difference = (uint32_t)a - (uint32_t)b;
    return aero_i32_from_bits(difference);
}

static inline int32_t aero_mul_i32(int32_t a, int32_t b)
{
    const uint32_t product = (uint32_t)a * (uint32_t)b;
    return aero_i32_from_bits(product);
}

static inline int32_t aero_neg_i32(int32_t a)
{
    const uint32_t negated = 0U - (uint32_t)a;
    return aero_i32_from_bits(negated);
}

/* abs(INT32_MIN) == INT32_MIN, as in two's-complement wrap-around */
static inline int32_t aero_abs_i32(int32_t a)
{
    int32_t r = a;
    if (a < 0) {
        r = aero_neg_i32(a);
    }
    return r;
}

/* Floor division: rounds toward minus infinity; x / 0 == 0; INT32_MIN / -1 == INT32_MIN. */
static inline int32_t aero_div_i32(int32_t a, int32_t b)
{
    int32_t q;
    if (b == 0) {
        q = 0;
    } else if (b == -1) {
        q = aero_neg_i32(a);
    } else {
        q = a / b;
        if (((a % b) != 0) && ((a < 0) != (b < 0))) {
            q = q - 1;
        } else {
            /* exact, or truncation already rounded down */
        }
    }
    return q;
}

/* Floor modulo: the result has the sign of the divisor; x % 0 == 0. */
static inline int32_t aero_mod_i32(int32_t a, int32_t b)
{
    int32_t r;
    if ((b == 0) || (b == -1)) {
        r = 0;
    } else {
        r = a % b;
        if ((r != 0) && ((r < 0) != (b < 0))) {
            r = r + b;
        } else {
            /* already has the sign of the divisor */
        }
    }
    return r;
}

/* --- conversions --------------------------------------------------------------------------- */

/* I32(x): truncate toward zero, saturate outside the I32 range, NaN gives 0. */
static inline int32_t aero_i32_from_f64(float64_t x)
{
    int32_t r;
    if (isnan(x) != 0) {
        r = 0;
    } else if (x >= 0x1.fffffffcp+30) {
        r = INT32_MAX;
    } else if (x <= -0x1p+31) {
        r = AERO_I32_MIN;
    } else {
        r = (int32_t)x;
    }
    return r;
}

static inline int32_t aero_i32_from_f32(float32_t x)
{
    return aero_i32_from_f64((float64_t)x);
}

/* --- min, max, clamp: min(a, b) = (b < a) ? b : a, max(a, b) = (b > a) ? b : a ------------- */

static inline float32_t aero_min_f32(float32_t a, float32_t b)
{
    return (b < a) ? b : a;
}

static inline float32_t aero_max_f32(float32_t a, float32_t b)
{
    return (b > a) ? b : a;
}

static inline float32_t aero_clamp_f32(float32_t x, float32_t lo, float32_t hi)
{
    return aero_min_f32(aero_max_f32(x, lo), hi);
}

static inline float64_t aero_min_f64(float64_t a, float64_t b)
{
    return (b < a) ? b : a;
}

static inline float64_t aero_max_f64(float64_t a, float64_t b)
{
    return (b > a) ? b : a;
}

static inline float64_t aero_clamp_f64(float64_t x, float64_t lo, float64_t hi)
{
    return aero_min_f64(aero_max_f64(x, lo), hi);
}

static inline int32_t aero_min_i32(int32_t a, int32_t b)
{
    return (b < a) ? b : a;
}

static inline int32_t aero_max_i32(int32_t a, int32_t b)
{
    return (b > a) ? b : a;
}

static inline int32_t aero_clamp_i32(int32_t x, int32_t lo, int32_t hi)
{
    return aero_min_i32(aero_max_i32(x, lo), hi);
}

/* --- classification ------------------------------------------------------------------------ */

static inline bool aero_is_nan_f32(float32_t x)
{
    return isnan(x) != 0;
}

static inline bool aero_is_nan_f64(float64_t x)
{
    return isnan(x) != 0;
}

static inline bool aero_is_finite_f32(float32_t x)
{
    return isfinite(x) != 0;
}

static inline bool aero_is_finite_f64(float64_t x)
{
    return isfinite(x) != 0;
}

/* --- POOL index checked at run time (code outside @EMBEDDED) ------------------------------
 * An index outside [0, size) never reaches memory outside the pool: the access uses the
 * nearest element instead (a saturated index) and the source line of the access is
 * recorded in *fault, the component's aero_fault field, unless an earlier fault is already
 * recorded there (the first fault is kept until the application clears the field).
 */
static inline int32_t aero_index(int32_t i, int32_t size, int32_t line, int32_t *fault)
{
    int32_t r = i;
    if ((i < 0) || (i >= size)) {
        if (*fault == 0) {
            *fault = line;
        }
        r = (i < 0) ? 0 : (size - 1);
    }
    return r;
}

#endif /* AERO_RT_H */
