"""A component's static memory is limited (docs/language.md, `@EMBEDDED`): at most
MAX_STATIC_BYTES for its fields and, inside them, its sub-instances, as the C backend lays them
out; beyond it E0304. (A `POOL<F64, 2147483647>` was accepted even in @EMBEDDED code: 16 GiB.)"""

from aerolang.ir import nodes
from aerolang.ir.types import Bool, Float, Int, List, Pool, Type

from aerolang.diagnostics import Diagnostics, help_, note

MAX_STATIC_BYTES = 16 * 2**20  # 16 MiB per component, sub-instances included
_SCALAR_BYTES = {Int: 4, Bool: 1}


def size_of(t: Type) -> int:
    """Bytes of one field in C (float 4, double 8, int32_t 4, bool 1); a LIST holds nothing
    static (the C backend refuses it)."""
    if isinstance(t, Pool):
        return t.size * size_of(t.element)
    if isinstance(t, Float):
        return t.bits // 8
    if isinstance(t, List):
        return 0
    return _SCALAR_BYTES.get(type(t), 0)


def check(module: nodes.Module, diags: Diagnostics) -> None:
    comps = {c.name: c for c in module.components}
    sizes: dict[str, int] = {}

    def total(name: str, active: set[str]) -> int:
        # A component that contains itself is E0301 (recursion.py): counted once here.
        if name in sizes or name in active or name not in comps:
            return sizes.get(name, 0)
        active.add(name)
        comp = comps[name]
        n = sum(size_of(f.type) for f in comp.fields)
        n += sum(total(i.component, active) for i in comp.instances)
        active.discard(name)
        sizes[name] = n
        return n

    for comp in module.components:
        n = total(comp.name, set())
        if n <= MAX_STATIC_BYTES:
            continue
        parts = [(size_of(f.type), f"'{f.name}'", f.span) for f in comp.fields]
        parts += [
            (sizes.get(i.component, 0), f"sub-instance '{i.name}'", i.span) for i in comp.instances
        ]
        largest, what, span = max(parts, key=lambda p: p[0])
        diags.error(
            "E0304",
            f"COMPONENT {comp.name} needs {n} bytes of static memory, more than the "
            f"{MAX_STATIC_BYTES} ({MAX_STATIC_BYTES // 2**20} MiB) a component may have",
            comp.span,
            note(f"{what} takes {largest} bytes", span),
            help_("make the POOLs smaller"),
        )
