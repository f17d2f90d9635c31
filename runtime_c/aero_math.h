/*
 * aero_math.h - AeroLang's portable elementary functions (docs/language.md, "Execution model").
 *
 * Built from IEEE-754 + - * / and sqrt plus exact bit manipulations only, so the result
 * bits are the same on every IEEE platform compiled with -std=c99 -ffp-contract=off
 * (host x86-64, Cortex-M4F, Cortex-M3 soft-float) and in the Python mirror
 * ir/portable_math.py. The F32 variants evaluate in binary64 and round once.
 * Accuracy and argument ranges: docs/portable-math.md.
 */
#ifndef AERO_MATH_H
#define AERO_MATH_H

#include "aero_types.h"

float64_t aero_sin(float64_t x);
float64_t aero_cos(float64_t x);
float64_t aero_tan(float64_t x);
float64_t aero_asin(float64_t x);
float64_t aero_acos(float64_t x);
float64_t aero_atan(float64_t x);
float64_t aero_atan2(float64_t y, float64_t x);
float64_t aero_exp(float64_t x);
float64_t aero_log(float64_t x);
float64_t aero_hypot(float64_t x, float64_t y);

float32_t aero_sinf(float32_t x);
float32_t aero_cosf(float32_t x);
float32_t aero_tanf(float32_t x);
float32_t aero_asinf(float32_t x);
float32_t aero_acosf(float32_t x);
float32_t aero_atanf(float32_t x);
float32_t aero_atan2f(float32_t y, float32_t x);
float32_t aero_expf(float32_t x);
float32_t aero_logf(float32_t x);
float32_t aero_hypotf(float32_t x, float32_t y);

#endif /* AERO_MATH_H */
