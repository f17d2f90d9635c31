"""The C runtime (host build) and the Python mirror give the same bits, function by function.

`make test` compares 1,000,000 arguments per function (binary64 and binary32 variants) spread
over the whole domain and the hard cases (math_support.unary_args). The longer campaign,
10,000,000 per function with other seeds, runs when AEROLANG_MATH_FUZZ=1 is set (`make fuzz`).
"""

import os

import pytest
from aerolang.ir import portable_math as pm
from math_support import (
    ALL32,
    ALL64,
    BINARY,
    binary_args,
    binary_args_f32,
    describe,
    mismatches,
    python_eval,
    unary_args,
    unary_args_f32,
)

FUZZ = os.environ.get("AEROLANG_MATH_FUZZ") == "1"
COUNT = 10_000_000 if FUZZ else 1_000_000
SEEDS = (101, 202) if FUZZ else (2026,)


def _args(name: str, seed: int):
    base = name[:-1] if name in ALL32 else name
    if name in ALL32:
        return (
            binary_args_f32(base, COUNT, seed)
            if base in BINARY
            else (unary_args_f32(base, COUNT, seed),)
        )
    return binary_args(base, COUNT, seed) if base in BINARY else (unary_args(base, COUNT, seed),)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("name", ALL64 + ALL32)
def test_c_and_python_mirror_agree_bit_for_bit(host_math, name, seed):
    args = _args(name, seed)
    assert len(args[0]) == COUNT
    base = name[:-1] if name in ALL32 else name
    c_result = host_math.binary(name, *args) if base in BINARY else host_math.unary(name, *args)
    py_result = python_eval(getattr(pm, name), *args)
    bad = mismatches(c_result, py_result)
    assert len(bad) == 0, describe(bad, args, c_result, py_result)
