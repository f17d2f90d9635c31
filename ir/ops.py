"""The IR's vocabulary: every operation an instruction can name.

`Op` names the operators of BinOp, UnOp and Logical; `Builtin` the functions of Call. What each
one computes is defined once, in ir/semantics.py; how each one is typed, in ir/builtins.py. The
values are the spellings of `--emit ir`.
"""

from enum import StrEnum


class Op(StrEnum):
    ADD = "add"
    SUB = "sub"
    MUL = "mul"
    DIV = "div"
    MOD = "mod"
    LT = "lt"
    LE = "le"
    GT = "gt"
    GE = "ge"
    EQ = "eq"
    NE = "ne"
    NEG = "neg"
    NOT = "not"
    AND = "and"
    OR = "or"

    @property
    def is_comparison(self) -> bool:
        return self in COMPARISONS

    @property
    def is_arithmetic(self) -> bool:
        return self in ARITHMETIC


ARITHMETIC = frozenset({Op.ADD, Op.SUB, Op.MUL, Op.DIV, Op.MOD})
COMPARISONS = frozenset({Op.LT, Op.LE, Op.GT, Op.GE, Op.EQ, Op.NE})
UNARY = frozenset({Op.NEG, Op.NOT})
LOGICAL = frozenset({Op.AND, Op.OR})

# The source operators of each IR operation ("Types and literals").
FROM_SOURCE = {
    "+": Op.ADD,
    "-": Op.SUB,
    "*": Op.MUL,
    "/": Op.DIV,
    "%": Op.MOD,
    "<": Op.LT,
    "<=": Op.LE,
    ">": Op.GT,
    ">=": Op.GE,
    "==": Op.EQ,
    "!=": Op.NE,
}


class Builtin(StrEnum):
    SIN = "sin"
    COS = "cos"
    TAN = "tan"
    ASIN = "asin"
    ACOS = "acos"
    ATAN = "atan"
    ATAN2 = "atan2"
    EXP = "exp"
    LOG = "log"
    HYPOT = "hypot"
    SQRT = "sqrt"
    ABS = "abs"
    FLOOR = "floor"
    MIN = "min"
    MAX = "max"
    CLAMP = "clamp"
    IS_NAN = "is_nan"
    IS_FINITE = "is_finite"
    LEN = "len"
