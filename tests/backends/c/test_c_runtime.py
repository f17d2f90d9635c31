"""runtime_c/aero_rt.h against the Python reference of the same rules (ir/semantics.py and the
contract's min/max/clamp), through a cffi build of the header's static inline functions."""

import math
import struct

import cffi
import pytest
from aerolang.backends.c import emit
from aerolang.ir import semantics
from hypothesis import given, settings
from hypothesis import strategies as st

from aerolang.toolchain.generated import import_file

I32 = st.integers(-(2**31), 2**31 - 1)
EDGE_I32 = st.sampled_from([0, 1, -1, 2, -2, 7, -7, 2**31 - 1, -(2**31), -(2**31) + 1])
F64 = st.floats(allow_nan=True, allow_infinity=True)
F32 = st.floats(width=32, allow_nan=True, allow_infinity=True)

FUNCTIONS = """
int32_t aero_add_i32(int32_t, int32_t); int32_t aero_sub_i32(int32_t, int32_t);
int32_t aero_mul_i32(int32_t, int32_t); int32_t aero_neg_i32(int32_t); int32_t aero_abs_i32(int32_t);
int32_t aero_div_i32(int32_t, int32_t); int32_t aero_mod_i32(int32_t, int32_t);
int32_t aero_i32_from_f64(double); int32_t aero_i32_from_f32(float);
float aero_min_f32(float, float); float aero_max_f32(float, float); float aero_clamp_f32(float, float, float);
double aero_min_f64(double, double); double aero_max_f64(double, double);
double aero_clamp_f64(double, double, double);
int32_t aero_min_i32(int32_t, int32_t); int32_t aero_clamp_i32(int32_t, int32_t, int32_t);
bool aero_is_nan_f32(float); bool aero_is_finite_f64(double);
int32_t aero_index(int32_t, int32_t, int32_t, int32_t *);
"""


@pytest.fixture(scope="module")
def rt(tmp_path_factory):
    work = tmp_path_factory.mktemp("aero_rt")
    ffi = cffi.FFI()
    ffi.cdef(FUNCTIONS)
    ffi.set_source(
        "_aero_rt_test",
        '#include "aero_rt.h"',
        include_dirs=[str(emit.runtime_dir())],
        extra_compile_args=["-std=c99", "-O2", "-ffp-contract=off", "-fno-wrapv"],
    )
    path = ffi.compile(tmpdir=str(work))
    return import_file(path, "_aero_rt_test").lib


def _same(a: float, b: float) -> bool:
    return (a != a and b != b) or struct.pack("<d", a) == struct.pack("<d", b)


@settings(max_examples=300, deadline=None)
@given(a=I32 | EDGE_I32, b=I32 | EDGE_I32)
def test_i32_arithmetic(rt, a, b):
    assert rt.aero_add_i32(a, b) == semantics.wrap_i32(a + b)
    assert rt.aero_sub_i32(a, b) == semantics.wrap_i32(a - b)
    assert rt.aero_mul_i32(a, b) == semantics.wrap_i32(a * b)
    assert rt.aero_div_i32(a, b) == semantics.floor_div_i32(a, b)
    assert rt.aero_mod_i32(a, b) == semantics.floor_mod_i32(a, b)
    assert rt.aero_neg_i32(a) == semantics.wrap_i32(-a)
    assert rt.aero_abs_i32(a) == semantics.wrap_i32(abs(a))
    assert rt.aero_min_i32(a, b) == (b if b < a else a)


@settings(max_examples=300, deadline=None)
@given(
    x=F64
    | st.sampled_from(
        [2147483647.0, 2147483647.5, 2147483648.0, -2147483648.0, -2147483649.0, -0.0]
    )
)
def test_saturating_conversion(rt, x):
    assert rt.aero_i32_from_f64(x) == semantics.i32_from_float(x)


@settings(max_examples=200, deadline=None)
@given(x=F32)
def test_saturating_conversion_f32(rt, x):
    assert rt.aero_i32_from_f32(x) == semantics.i32_from_float(x)
    assert rt.aero_is_nan_f32(x) == math.isnan(x)


@settings(max_examples=300, deadline=None)
@given(x=F64, lo=F64, hi=F64)
def test_min_max_clamp_follow_the_contract_with_nans(rt, x, lo, hi):
    def mn(a, b):
        return b if b < a else a

    def mx(a, b):
        return b if b > a else a

    assert _same(rt.aero_min_f64(x, lo), mn(x, lo))
    assert _same(rt.aero_max_f64(x, lo), mx(x, lo))
    assert _same(rt.aero_clamp_f64(x, lo, hi), mn(mx(x, lo), hi))
    assert rt.aero_is_finite_f64(x) == math.isfinite(x)


def test_index_saturates_and_keeps_the_first_fault(rt):
    ffi = cffi.FFI()
    fault = ffi.new("int32_t *", 0)
    assert rt.aero_index(3, 8, 10, fault) == 3 and fault[0] == 0
    assert rt.aero_index(8, 8, 11, fault) == 7 and fault[0] == 11
    assert rt.aero_index(-5, 8, 12, fault) == 0 and fault[0] == 11
