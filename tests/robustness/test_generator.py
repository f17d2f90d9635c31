"""The program generator: seedable, and its programs use every construct the issue lists."""

import re

from aerolang.fuzz.generate import generate

CORPUS = [generate(seed, size=0) for seed in range(60)] + [generate(seed) for seed in range(60, 80)]
TEXT = "\n".join(CORPUS)


def test_same_seed_same_program():
    assert generate(7) == generate(7)
    assert generate(7) != generate(8)


def test_programs_cover_the_language():
    for construct in (
        "PARAM ",
        "INPUT ",
        "OUTPUT ",
        "STATE ",
        "POOL<",
        "INSTANCE sub",
        "PROC g",
        "PROC proc",
        " TO ",
        "^ (1/2)",
        "^ (1/3)",
        "^ -1",
        "FOR ",
        "IF ",
        "ELIF ",
        "ELSE",
        "WHILE ",
        "F64",
        "I32(",
        "F32(",
        "@EMBEDDED",
        "UNIT ",
        "CONST ",
        "PERIOD",
        " % ",
        " AND ",
        " OR ",
        "NOT ",
        "len(",
        "sub",
        "= 0\n",
    ):
        assert construct in TEXT, construct
    for func in (
        "sin",
        "cos",
        "tan",
        "asin",
        "acos",
        "atan",
        "atan2",
        "exp",
        "log",
        "sqrt",
        "hypot",
        "abs",
        "floor",
        "min",
        "max",
        "clamp",
        "is_nan",
        "is_finite",
    ):
        assert re.search(rf"\b{func}\(", TEXT), func


def test_several_commensurate_loops_per_component():
    loops = [len(re.findall(r"^  LOOP ", p, re.M)) for p in CORPUS]
    assert max(loops) >= 3 and sum(n >= 2 for n in loops) >= 10
    periods = set(re.findall(r"PERIOD ([0-9.]+\[[a-z]+\])", TEXT))
    assert {"ms", "s", "us"} <= {p.split("[")[1][:-1] for p in periods}
