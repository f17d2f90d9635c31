"""The @EMBEDDED POOL index proof (docs/language.md, "@EMBEDDED"): what it accepts, and that it is sound."""

import pytest

from aerolang.compiler import compile_source


def codes(body: str, extra: str = "") -> list[str]:
    src = f"""@EMBEDDED
MODULE b
CONST N: I32 = 8
COMPONENT C
  INPUT k: I32
  STATE buf: POOL<F32, 8>
  STATE next: I32 = 0
  OUTPUT y: F32 = 0
{extra}  LOOP l PERIOD 1[s]
{body}  END
END
"""
    return [
        d.code
        for d in compile_source(src.encode(), "b.aero").diagnostics.items
        if d.severity == "error"
    ]


@pytest.mark.parametrize(
    "body",
    [
        "    y = buf[3]\n",
        "    FOR i IN 0..N\n      y = buf[i]\n    END\n",
        "    FOR i IN 1..N\n      y = buf[i - 1]\n    END\n",
        "    y = buf[k % N]\n",
        "    y = buf[clamp(k, 0, N - 1)]\n",
        "    y = buf[min(max(k, 0), 7)]\n",
        "    y = buf[next]\n    next = (next + 1) % N\n",
        "    LET j = 2\n    y = buf[j * 3]\n",
    ],
)
def test_provable_indices_are_accepted(body):
    assert codes(body) == []


@pytest.mark.parametrize(
    "body",
    [
        "    y = buf[k]\n",
        "    y = buf[8]\n",
        "    FOR i IN 0..N + 1\n      y = buf[i]\n    END\n",
        "    y = buf[k % 9]\n",
        "    y = buf[next]\n    next = next + 1\n",
        "    y = buf[clamp(k, 0, N)]\n",
    ],
)
def test_unprovable_indices_are_E0304(body):
    assert codes(body) == ["E0304"]


def test_a_proc_parameter_never_borrows_a_local_of_another_body():
    proc = "  PROC get(n: I32) -> F32\n    RETURN buf[n]\n  END\n"
    assert codes("    LET n = 0\n    y = get(n) + buf[n]\n", proc) == ["E0304"]


def test_a_for_variable_is_known_only_inside_its_loop():
    body = "    FOR i IN 0..N\n      y = buf[i]\n    END\n    FOR i IN 0..N + 2\n      y = y + buf[i]\n    END\n"
    assert codes(body) == ["E0304"]


def test_self_referential_locals_are_bounded_quickly():
    """`t = t + i` has no bound without a fixpoint: unknown, found without an exponential search."""
    updates = "".join(f"      t = t + {k}\n      t = t % 8\n" for k in range(12))
    body = f"    LET t: I32 = 0\n    FOR i IN 0..N\n{updates}      y = buf[t]\n    END\n"
    assert codes(body) == ["E0304"]


def test_a_state_is_bounded_by_the_locals_of_the_body_that_assigns_it():
    """Was unsound: `next = t` in one LOOP was bounded with the other LOOP's `t` (3), so a read
    `buf[next]` of 1000 in C was proven in range."""
    other = "  LOOP a PERIOD 2[s]\n    LET t: I32 = 1000\n    next = t\n  END\n"
    assert codes("    LET t: I32 = 3\n    y = buf[next]\n", other) == ["E0304"]


def test_a_state_is_bounded_by_the_for_loop_around_its_assignment():
    """Was unsound: `next = i` under `FOR i IN 0..1000` was bounded with the range of the FOR `i`
    in scope where `buf[next]` is read."""
    body = "    FOR i IN 0..1000\n      next = i\n    END\n    FOR i IN 0..N\n      y = buf[next]\n    END\n"
    assert codes(body) == ["E0304"]
    inside = "    FOR i IN 0..N\n      next = i\n      LET j = i\n      y = buf[next] + buf[j]\n    END\n"
    assert codes(inside) == []
