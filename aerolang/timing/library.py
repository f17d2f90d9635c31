"""Loop bounds of the library routines the generated code calls, shipped with the compiler.

Each annotation names the routine, the source file and line of the loop (from the line table of
the linked image) and the most iterations its body can run per entry, with the argument that
justifies it (docs/timing.md repeats them). They hold for the toolchain they were worked out
on: another arm-none-eabi-gcc or newlib may put a different loop on the same line, so the
annotations apply only when the toolchain's version is the one named here; otherwise these
loops are E0511 until someone checks the new library and adds its annotations.

The runtime's own loops (runtime_c/aero_math.c) are annotated the same way, by the source text
of their line rather than its number, so an edit elsewhere in the file does not move them.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class LibraryLoop:
    routine: str  # the symbol whose code holds the loop
    file: str
    line: int
    trip: int
    why: str


TOOLCHAIN = "arm-none-eabi-gcc 12.2.1 20221205, newlib 3.3.0 (Debian bookworm)"
GCC_VERSION = "12.2.1 20221205"

LIBRARY_LOOPS = (
    LibraryLoop(
        "__aeabi_dmul",
        "ieee754-df.S",
        802,
        52,
        "libgcc Lml_d (inside __aeabi_dmul, shared by __aeabi_ddiv): normalises a subnormal first operand one bit per iteration until bit 52 "
        "is set; zero operands left earlier (Lml_s), so a nonzero 52-bit fraction needs at most "
        "52 shifts",
    ),
    LibraryLoop(
        "__aeabi_dmul",
        "ieee754-df.S",
        813,
        52,
        "libgcc Lml_d: the same normalisation of the second operand",
    ),
    LibraryLoop(
        "__aeabi_ddiv",
        "ieee754-df.S",
        950,
        13,
        "libgcc __aeabi_ddiv: long division, four quotient bits per iteration with the marker "
        "ip shifted right by 4; first pass from bit 19 (5 iterations), then at most one second "
        "pass from bit 31 (8 iterations), entered only while bit 20 of the result is clear",
    ),
    LibraryLoop(
        "__ieee754_sqrt",
        "e_sqrt.c",
        122,
        2,
        "newlib sqrt, subnormal: `while(ix0==0)` moves 21 bits of the low word up per "
        "iteration; the argument is nonzero, so two moves bring a set bit into ix0",
    ),
    LibraryLoop(
        "__ieee754_sqrt",
        "e_sqrt.c",
        126,
        20,
        "newlib sqrt, subnormal: shifts the nonzero high word left until bit 20 is set",
    ),
    LibraryLoop(
        "__ieee754_sqrt",
        "e_sqrt.c",
        145,
        22,
        "newlib sqrt: `r = 0x00200000; while(r!=0) ... r>>=1`: 22 iterations",
    ),
    LibraryLoop(
        "__ieee754_sqrt",
        "e_sqrt.c",
        158,
        32,
        "newlib sqrt: `r = sign; while(r!=0) ... r>>=1`: 32 iterations",
    ),
    LibraryLoop(
        "__aeabi_fmul",
        "ieee754-sf.S",
        551,
        23,
        "libgcc single precision (Cortex-M3): normalises a subnormal first operand one bit per "
        "iteration until bit 23 is set; zero operands left earlier, so at most 23 shifts",
    ),
    LibraryLoop(
        "__aeabi_fmul",
        "ieee754-sf.S",
        559,
        23,
        "libgcc single precision: the same normalisation of the second operand",
    ),
    LibraryLoop(
        "__aeabi_fdiv",
        "ieee754-sf.S",
        670,
        6,
        "libgcc __aeabi_fdiv: long division, four quotient bits per iteration with the marker "
        "ip = 0x800000 shifted right by 4 until it is zero (bits 23, 19, ..., 3: 6 iterations)",
    ),
    LibraryLoop(
        "__aeabi_fdiv",
        "ieee754-sf.S",
        722,
        23,
        "libgcc __aeabi_fdiv: normalisation of a subnormal dividend, as in __aeabi_fmul",
    ),
    LibraryLoop(
        "__aeabi_fdiv",
        "ieee754-sf.S",
        730,
        23,
        "libgcc __aeabi_fdiv: normalisation of a subnormal divisor",
    ),
    LibraryLoop(
        "__ieee754_sqrtf",
        "ef_sqrt.c",
        49,
        23,
        "newlib sqrtf, subnormal: shifts the nonzero argument left until bit 23 is set",
    ),
    LibraryLoop(
        "__ieee754_sqrtf",
        "ef_sqrt.c",
        63,
        25,
        "newlib sqrtf: `r = 0x01000000; while(r!=0) ... r>>=1`: 25 iterations",
    ),
)


@dataclass(frozen=True, slots=True)
class RuntimeLoop:
    text: str  # the loop's source line in runtime_c/aero_math.c, stripped
    trip: int
    why: str


RUNTIME_FILE = "aero_math.c"
RUNTIME_LOOPS = (
    RuntimeLoop("for (k = 0U; k < 6U; k++) {", 6, "a counted loop over the six 32-bit words"),
    RuntimeLoop("for (k = 0U; k < 5U; k++) {", 5, "a counted loop over five words"),
    RuntimeLoop(
        "for (k = 6U; (k > 0U) && (!found); k--) {", 6,
        "counts k down from 6 to 1 (it may stop earlier)",
    ),
    RuntimeLoop(
        "while ((limb >> b) == 0U) {", 31,
        "entered with limb != 0 and b = 31, decrements b until bit b of limb is set: at most "
        "31 iterations",
    ),
)  # fmt: skip
