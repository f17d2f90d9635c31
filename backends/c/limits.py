"""What the C backend cannot express (E0400), declared by the backend: a LIST has no
static-allocation C form; names its generated code cannot use (backends/c/symbols.py). Recursion,
which C without a heap-free bound cannot run either, is reported with the call cycle by
ir/passes/recursion.py."""

from aerolang.backends.c.symbols import check as check_names
from aerolang.ir import nodes
from aerolang.ir.types import List

from aerolang.diagnostics import Diagnostics, help_


def check(module: nodes.Module, diags: Diagnostics) -> None:
    for comp in module.components:
        for f in comp.fields:
            if isinstance(f.type, List):
                diags.error(
                    "E0400",
                    f"the C backend does not support LIST ('{f.name}')",
                    f.span,
                    help_("use a POOL<T, N> with a constant size"),
                )
    if not diags.has_errors:  # the names of a program that is otherwise valid
        check_names(module, diags)
