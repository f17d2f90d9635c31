"""C names for AeroLang names: mangling of reserved words and the global names of a module.

A source name keeps its spelling unless C or the runtime could read it as something else: a
C keyword, a name the included standard headers define (math.h functions, stdint.h types,
macros), a name C reserves (_X, __x), the runtime's prefix aero_/AERO_, `self` (the generated
functions' first parameter) or the names of the generated temporaries (t1, t2, ...). Those get
a prefix or trailing underscores until the name is unique.
"""

import re

C_KEYWORDS = frozenset(
    [
        "auto",
        "break",
        "case",
        "char",
        "const",
        "continue",
        "default",
        "do",
        "double",
        "else",
        "enum",
        "extern",
        "float",
        "for",
        "goto",
        "if",
        "inline",
        "int",
        "long",
        "register",
        "restrict",
        "return",
        "short",
        "signed",
        "sizeof",
        "static",
        "struct",
        "switch",
        "typedef",
        "union",
        "unsigned",
        "void",
        "volatile",
        "while",
        "_Bool",
        "_Complex",
        "_Imaginary",
        "_Alignas",
        "_Alignof",
        "_Atomic",
        "_Generic",
        "_Noreturn",
        "_Static_assert",
        "_Thread_local",
    ]
)

# Names defined by <stdint.h>, <stdbool.h>, <float.h>, <math.h> and <stddef.h> that are not
# caught by the patterns below; a local with one of them would shadow or hit a macro.
HEADER_NAMES = frozenset(
    [
        "bool",
        "true",
        "false",
        "NULL",
        "offsetof",
        "size_t",
        "ptrdiff_t",
        "wchar_t",
        "errno",
        "acos",
        "acosf",
        "acosh",
        "acoshf",
        "acoshl",
        "acosl",
        "asin",
        "asinf",
        "asinh",
        "asinhf",
        "asinhl",
        "asinl",
        "atan",
        "atan2",
        "atan2f",
        "atan2l",
        "atanf",
        "atanh",
        "atanhf",
        "atanhl",
        "atanl",
        "cbrt",
        "cbrtf",
        "cbrtl",
        "ceil",
        "ceilf",
        "ceill",
        "copysign",
        "copysignf",
        "copysignl",
        "cos",
        "cosf",
        "cosh",
        "coshf",
        "coshl",
        "cosl",
        "erf",
        "erfc",
        "erfcf",
        "erfcl",
        "erff",
        "erfl",
        "exp",
        "exp2",
        "exp2f",
        "exp2l",
        "expf",
        "expl",
        "expm1",
        "expm1f",
        "expm1l",
        "fabs",
        "fabsf",
        "fabsl",
        "fdim",
        "fdimf",
        "fdiml",
        "floor",
        "floorf",
        "floorl",
        "fma",
        "fmaf",
        "fmal",
        "fmax",
        "fmaxf",
        "fmaxl",
        "fmin",
        "fminf",
        "fminl",
        "fmod",
        "fmodf",
        "fmodl",
        "fpclassify",
        "frexp",
        "frexpf",
        "frexpl",
        "hypot",
        "hypotf",
        "hypotl",
        "ilogb",
        "ilogbf",
        "ilogbl",
        "isfinite",
        "isgreater",
        "isgreaterequal",
        "isinf",
        "isless",
        "islessequal",
        "islessgreater",
        "isnan",
        "isnormal",
        "isunordered",
        "ldexp",
        "ldexpf",
        "ldexpl",
        "lgamma",
        "lgammaf",
        "lgammal",
        "llrint",
        "llrintf",
        "llrintl",
        "llround",
        "llroundf",
        "llroundl",
        "log",
        "log10",
        "log10f",
        "log10l",
        "log1p",
        "log1pf",
        "log1pl",
        "log2",
        "log2f",
        "log2l",
        "logb",
        "logbf",
        "logbl",
        "logf",
        "logl",
        "lrint",
        "lrintf",
        "lrintl",
        "lround",
        "lroundf",
        "lroundl",
        "modf",
        "modff",
        "modfl",
        "nan",
        "nanf",
        "nanl",
        "nearbyint",
        "nearbyintf",
        "nearbyintl",
        "nextafter",
        "nextafterf",
        "nextafterl",
        "nexttoward",
        "nexttowardf",
        "nexttowardl",
        "pow",
        "powf",
        "powl",
        "remainder",
        "remainderf",
        "remainderl",
        "remquo",
        "remquof",
        "remquol",
        "rint",
        "rintf",
        "rintl",
        "round",
        "roundf",
        "roundl",
        "scalbln",
        "scalblnf",
        "scalblnl",
        "scalbn",
        "scalbnf",
        "scalbnl",
        "signbit",
        "sin",
        "sinf",
        "sinh",
        "sinhf",
        "sinhl",
        "sinl",
        "sqrt",
        "sqrtf",
        "sqrtl",
        "tan",
        "tanf",
        "tanh",
        "tanhf",
        "tanhl",
        "tanl",
        "tgamma",
        "tgammaf",
        "tgammal",
        "trunc",
        "truncf",
        "truncl",
        "float_t",
        "double_t",
        "HUGE_VAL",
        "HUGE_VALF",
        "HUGE_VALL",
        "INFINITY",
        "NAN",
        "math_errhandling",
        "MATH_ERRNO",
        "MATH_ERREXCEPT",
        "FP_INFINITE",
        "FP_NAN",
        "FP_NORMAL",
        "FP_SUBNORMAL",
        "FP_ZERO",
        "FP_FAST_FMA",
        "FP_FAST_FMAF",
        "FP_FAST_FMAL",
        "FP_ILOGB0",
        "FP_ILOGBNAN",
        "FLT_RADIX",
        "FLT_ROUNDS",
        "FLT_EVAL_METHOD",
        "DECIMAL_DIG",
        "float32_t",
        "float64_t",
        "self",
        "main",
    ]
)

TEMP_PATTERN = re.compile(r"t[0-9]+")  # the generated temporaries
# Whole names matching these are reserved; a trailing underscore frees them.
RESERVED_PATTERNS = (
    re.compile(r"u?int(_least|_fast)?[0-9]+_t|u?int(max|ptr)_t"),
    re.compile(r"U?INT.*_(MAX|MIN|C)|(SIZE|PTRDIFF|SIG_ATOMIC|WCHAR|WINT)_(MAX|MIN)"),  # <stdint.h>
    re.compile(r"aero|AERO"),
    TEMP_PATTERN,
)
# Names starting with these are reserved (C: _X, __x, _x at file scope; the runtime: aero_;
# <float.h>: FLT_, DBL_); a prefix frees them.
RESERVED_PREFIXES = ("_", "aero_", "AERO_", "FLT_", "DBL_", "LDBL_")


# Struct members live in their own name space: only keywords and macros can hit them.
MEMBER_FREE = frozenset({"self", "main"})


def is_reserved(name: str, member: bool = False) -> bool:
    if member and (name in MEMBER_FREE or TEMP_PATTERN.fullmatch(name)):
        return False
    return (
        name in C_KEYWORDS
        or name in HEADER_NAMES
        or name.startswith(RESERVED_PREFIXES)
        or any(p.fullmatch(name) for p in RESERVED_PATTERNS)
    )


def mangle_all(
    names: list[str], outer: set[str] | frozenset[str] = frozenset(), member: bool = False
) -> dict[str, str]:
    """A collision-free C spelling for each distinct source name of one scope; `outer` holds
    the names already used there (generated globals, the scope's other names)."""
    sources = set(names)
    taken: set[str] = set()  # besides `outer`, which is not copied: it may hold every global
    result: dict[str, str] = {}
    for name in dict.fromkeys(names):
        candidate = "user" + name if name.startswith("_") else name
        if candidate.startswith(RESERVED_PREFIXES):
            candidate = "user_" + candidate
        while (
            is_reserved(candidate, member)
            or candidate in taken
            or candidate in outer
            or (candidate != name and candidate in sources)
        ):
            candidate += "_"
        taken.add(candidate)
        result[name] = candidate
    return result
