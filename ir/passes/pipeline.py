"""The checks that run on the typed IR after lowering, in order."""

from aerolang.ir import nodes

from aerolang.diagnostics import Diagnostics


def run_checks(module: nodes.Module, diags: Diagnostics, target: str | None) -> None:
    from aerolang.ir.passes import backend_support, bounds, embedded, memory, recursion, subloops

    subloops.check(module, diags)
    recursion.check(module, diags, target)
    embedded.check(module, diags)
    bounds.check(module, diags)
    memory.check(module, diags)
    backend_support.check(module, diags, target)
