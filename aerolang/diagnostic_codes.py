"""The registry of diagnostic codes: the one list of what each code means and who reports it.

docs/language.md's table of codes is generated from it, and the tests check it against the tree:
every code the compiler reports is registered with the modules that report it (`raised_by`, the
places where the code's literal stands), has a program under tests/core/diagnostics/ that gives
it at a line and column, and a section in docs/language.md whose example gives exactly it. A code
whose feature is still being built is `planned`: registered (so nobody takes the number for
something else) and documented by its meaning, its example and case following with the feature.
Each code means one kind of mistake: E0001 is a syntax error and nothing else; "a constant is
needed" is E0206 (E0302 in a LOOP period, E0304 in a POOL size), never E0200 (undefined name).
"""

from dataclasses import dataclass
from typing import Literal

Status = Literal["raised", "planned"]


@dataclass(frozen=True, slots=True)
class Code:
    code: str
    meaning: str  # the heading of its docs/language.md section and its row in the table
    raised_by: tuple[str, ...]  # the modules where the code is written, relative to the repository
    status: Status = "raised"
    feature: str = ""  # for a planned code: the feature that will report it
    since: str = "v1"

    @property
    def severity(self) -> str:
        return "warning" if self.code.startswith("W") else "error"


_CODES = (
    Code(
        "E0001",
        "syntax error (what was found, what was expected)",
        ("frontend/build_ast.py", "frontend/parse.py", "ir/lower.py", "ir/lowering/body.py"),
    ),
    Code(
        "E0002", "input cannot be read as UTF-8 text, or nests too deeply", ("frontend/parse.py",)
    ),
    Code(
        "E0100",
        "unit mismatch between operands (`+ -`, comparison, min/max/clamp/atan2/hypot)",
        ("ir/builtins.py", "ir/lowering/expressions.py"),
    ),
    Code(
        "E0101",
        "unit mismatch in an assignment, initial value or argument",
        ("ir/lower.py", "ir/lowering/body.py", "ir/lowering/calls.py", "ir/lowering/tables.py"),
    ),
    Code(
        "E0102",
        "same dimension, different scale (the help shows the `TO` that fixes it)",
        ("ir/lowering/rules.py", "ir/lowering/tables.py"),
    ),
    Code("E0103", "`TO` between different dimensions", ("ir/lowering/expressions.py",)),
    Code(
        "E0104",
        "a function's argument has the wrong unit (sin of m, exp of s)",
        ("ir/builtins.py", "ir/lowering/expressions.py"),
    ),
    Code(
        "E0105",
        "exponent is not a constant rational",
        ("frontend/build_ast.py", "ir/lowering/expressions.py"),
    ),
    Code("E0106", "RETURN unit differs from the declared result", ("ir/lowering/body.py",)),
    Code("E0107", "unknown unit, offset unit, or bad prefix", ("ir/unit_resolve.py",)),
    Code(
        "E0108",
        "temperature point misused: point + point, a point scaled or multiplied, an offset unit "
        "inside a compound unit",
        (),
        "planned",
        "temperature points (docs/language.md, temperatures)",
        "v2",
    ),
    Code(
        "E0110",
        "frame mismatch: different frames in + - dot cross, a rotation applied to a vector of "
        "another frame, rotations whose frames do not chain",
        (),
        "planned",
        "vectors, rotations and reference frames",
        "v2",
    ),
    Code(
        "E0200",
        "undefined name",
        ("ir/context.py", "ir/lower.py", "ir/lowering/calls.py", "ir/lowering/expressions.py"),
    ),
    Code(
        "E0201",
        "duplicate definition",
        ("ir/lower.py", "ir/lowering/body.py", "ir/unit_resolve.py"),
    ),
    Code(
        "E0202",
        "write to a read-only name (PARAM, INPUT, CONST, a PROC parameter)",
        ("ir/lowering/body.py",),
    ),
    Code(
        "E0203",
        "type error other than units (BOOL vs number, F32 vs F64, I32 vs float)",
        (
            "frontend/build_ast.py",
            "ir/builtins.py",
            "ir/lower.py",
            "ir/lowering/body.py",
            "ir/lowering/calls.py",
            "ir/lowering/contracts.py",
            "ir/lowering/expressions.py",
            "ir/lowering/rules.py",
        ),
    ),
    Code(
        "E0204",
        "wrong number or names of arguments",
        ("frontend/build_ast.py", "ir/lower.py", "ir/lowering/calls.py"),
    ),
    Code(
        "E0205",
        "value required but the PROC returns nothing; missing RETURN",
        ("ir/lower.py", "ir/lowering/body.py", "ir/lowering/calls.py"),
    ),
    Code(
        "E0206",
        "a constant is needed (PARAM, INPUT or STATE where a compile-time constant must stand)",
        ("ir/context.py", "ir/lowering/body.py"),
        since="v2",
    ),
    Code(
        "E0207",
        "enumeration misused: values of two ENUMs compared, arithmetic on an ENUM, an unknown "
        "enumerator",
        ("ir/lowering/expressions.py", "ir/lowering/rules.py"),
        since="v2",
    ),
    Code(
        "E0208",
        "TABLE malformed: breakpoints not strictly increasing, lengths differ, fewer than 2 "
        "points, non-constant entries",
        ("ir/lowering/tables.py",),
        since="v2",
    ),
    Code(
        "E0209",
        "IMPORT: module not found, import cycle (the cycle is shown), a name it does not declare, "
        "a non-@EMBEDDED module imported by an @EMBEDDED one",
        (),
        "planned",
        "IMPORT",
        "v2",
    ),
    Code("E0300", "`@EMBEDDED`: dynamic memory", ("ir/passes/embedded.py",)),
    Code("E0301", "`@EMBEDDED`: recursion (the cycle is shown)", ("ir/passes/recursion.py",)),
    Code(
        "E0302",
        "loop period not a positive constant time, or periods not commensurate",
        ("ir/lower.py", "ir/passes/rates.py"),
    ),
    Code(
        "E0303",
        "`@EMBEDDED`: unbounded loop (WHILE, non-constant FOR bounds)",
        ("ir/passes/embedded.py",),
    ),
    Code(
        "E0304",
        "POOL size not a positive constant, or index out of bounds / not provably in bounds",
        ("ir/context.py", "ir/passes/bounds.py", "ir/passes/memory.py"),
    ),
    Code(
        "E0400",
        "construct not supported by the chosen backend (LIST in C)",
        (
            "backends/c/limits.py",
            "backends/c/symbols.py",
            "backends/python/limits.py",
            "ir/passes/recursion.py",
        ),
    ),
    Code(
        "E0500",
        "contract misused (REQUIRE over what is not an INPUT or PARAM, OLD outside a component "
        "ENSURE, RESULT outside a PROC ENSURE, a PROC call or a write in a condition)",
        ("ir/lower.py", "ir/lowering/contracts.py"),
        since="v2",
    ),
    Code(
        "E0501",
        "contract violated (from `aerolangc verify`: the counterexample follows as notes)",
        (),
        "planned",
        "contracts (`aerolangc verify`)",
        "v2",
    ),
    Code(
        "E0510",
        "timing: a LOOP misses its deadline, or the schedule overloads the processor (from "
        "`aerolangc analyze`)",
        (),
        "planned",
        "timing analysis (`aerolangc analyze`)",
        "v2",
    ),
    Code(
        "E0511",
        "timing: a loop or routine in the compiled code cannot be bounded (named, with where it "
        "is)",
        (),
        "planned",
        "timing analysis (`aerolangc analyze`)",
        "v2",
    ),
    Code(
        "W0001",
        "a sub-instance's LOOPs are not scheduled by its parent",
        ("ir/passes/subloops.py",),
    ),
    Code(
        "W0108",
        "a value in K or degR read as an absolute temperature by `TO degC` / `TO degF`",
        (),
        "planned",
        "temperature points (docs/language.md, temperatures)",
        "v2",
    ),
    Code(
        "W0501",
        "contract not proved and not refuted within the limits (`verify` says how far it checked)",
        (),
        "planned",
        "contracts (`aerolangc verify`)",
        "v2",
    ),
)

CODES: dict[str, Code] = {c.code: c for c in _CODES}
RAISED = frozenset(c.code for c in _CODES if c.status == "raised")


def docs_table() -> str:
    """The table of codes in docs/language.md (tests/core/test_docs.py keeps it in step)."""
    rows = ["| code | since | meaning |", "| --- | --- | --- |"]
    for c in _CODES:
        later = f" (not reported yet: {c.feature})" if c.status == "planned" else ""
        rows.append(f"| {c.code} | {c.since} | {c.meaning}{later} |")
    return "\n".join(rows) + "\n"
