"""The passes over the typed IR, in one registry: each declares what it needs and what it provides,
and `run` runs them in order (the order is checked against those declarations at import).

The lowering (ir/lower.py) provides `typed-ir`. A check reports diagnostics and leaves the module
as it is; a transform returns a new module (the IR is immutable). Every pass runs even when an
earlier one reported errors, so one run reports every error of a file. `aerolangc --verify-each`
runs the IR verifier after the lowering and after every pass, `--dump-ir-after PASS` prints the IR
after one; the tests verify after every pass (tests/core/test_passes.py).
"""

from collections.abc import Callable
from dataclasses import dataclass

from aerolang.ir import nodes
from aerolang.ir.passes import bounds, embedded, memory, rates, recursion, subloops

from aerolang.diagnostics import Diagnostics

LOWERING = "lower"
TYPED_IR = "typed-ir"  # what the lowering provides: every instruction typed, units checked

# run(module, diags, target) -> the new module of a transform, or None for a check
Run = Callable[[nodes.Module, Diagnostics, "str | None"], "nodes.Module | None"]


@dataclass(frozen=True, slots=True)
class Pass:
    name: str
    description: str
    needs: frozenset[str]
    provides: frozenset[str]
    run: Run


def _check(fn: Callable[[nodes.Module, Diagnostics], None]) -> Run:
    def run(module: nodes.Module, diags: Diagnostics, target: str | None) -> None:
        fn(module, diags)

    return run


def _recursion(module: nodes.Module, diags: Diagnostics, target: str | None) -> None:
    recursion.check(module, diags, target)


PASSES: tuple[Pass, ...] = (
    Pass(
        "rates",
        "each LOOP's period in exact seconds, the base tick and the schedule order (E0302)",
        frozenset({TYPED_IR}),
        frozenset({"schedule"}),
        rates.run,
    ),
    Pass(
        "subloops",
        "a sub-instance's LOOPs are not scheduled by its parent (W0001)",
        frozenset({TYPED_IR}),
        frozenset(),
        _check(subloops.check),
    ),
    Pass(
        "recursion",
        "no recursion in @EMBEDDED code or for C (E0301, E0400)",
        frozenset({TYPED_IR}),
        frozenset({"call-graph-checked"}),
        _recursion,
    ),
    Pass(
        "embedded",
        "the @EMBEDDED discipline: no dynamic memory, no unbounded loop (E0300, E0303)",
        frozenset({TYPED_IR}),
        frozenset({"embedded-checked"}),
        _check(embedded.check),
    ),
    Pass(
        "bounds",
        "POOL indices: constant ones in range, @EMBEDDED ones proved in range (E0304)",
        frozenset({TYPED_IR}),
        frozenset({"indices-checked"}),
        _check(bounds.check),
    ),
    Pass(
        "memory",
        "each component's static memory within the documented limit (E0304)",
        frozenset({TYPED_IR}),
        frozenset({"memory-checked"}),
        _check(memory.check),
    ),
)
BY_NAME = {p.name: p for p in PASSES}
NAMES = (LOWERING, *BY_NAME)


def _check_order() -> None:
    provided = {TYPED_IR}
    for p in PASSES:
        missing = p.needs - provided
        if missing:
            raise AssertionError(f"pass {p.name} needs {sorted(missing)}, provided later or never")
        provided |= p.provides


_check_order()

# observe(pass name, module, what the module provides so far, whether it is free of errors)
Observer = Callable[[str, nodes.Module, frozenset[str], bool], None]


def run(
    module: nodes.Module,
    diags: Diagnostics,
    target: str | None,
    observe: Observer | None = None,
) -> nodes.Module:
    """Every pass in order; `observe` sees the module after the lowering and after each pass."""
    provided = frozenset({TYPED_IR})
    if observe is not None:
        observe(LOWERING, module, provided, not diags.has_errors)
    for p in PASSES:
        changed = p.run(module, diags, target)
        if changed is not None:
            module = changed
        provided |= p.provides
        if observe is not None:
            observe(p.name, module, provided, not diags.has_errors)
    return module
