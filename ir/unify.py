"""Solving a generic PROC's unit variables at a call (units of measure as an abelian group).

Each typed argument gives one equation  param_unit(u, v, ...) = argument_unit. An equation with a
single unknown variable u, u^e * known = arg, gives u = (arg / known)^(1/e); solving repeats until
no equation makes progress (Kennedy's inference reduces to this for the one-parameter-per-
variable signatures PROCs have). Conflicts are left for the argument check to report.
"""

from fractions import Fraction
from functools import lru_cache

from aerolang.ir.types import Float, Type
from aerolang.ir.units import Unit


def solve_unit_variables(pairs: list[tuple[Type, Type | None]]) -> dict[str, Unit]:
    """The unit variables fixed by (parameter type, argument type) pairs (None: not typed yet)."""
    return dict(_solve(tuple(pairs)))


@lru_cache(maxsize=4096)  # a program calls its generic PROCs with the same few argument types
def _solve(pairs: tuple[tuple[Type, Type | None], ...]) -> tuple[tuple[str, Unit], ...]:
    binding: dict[str, Unit] = {}
    pending = [
        (p.unit, a.unit)
        for p, a in pairs
        if isinstance(p, Float) and isinstance(a, Float) and p.unit.has_variables
    ]
    progress = True
    while pending and progress:
        progress = False
        for eq in list(pending):
            param, arg = eq
            partial = param.substitute(binding)
            unknown = partial.variables
            if not unknown:
                pending.remove(eq)
                continue
            if len(unknown) == 1:
                name, exponent = unknown[0]
                known = Unit(partial.dims, partial.scale)
                binding[name] = (arg / known) ** (Fraction(1) / exponent)
                pending.remove(eq)
                progress = True
    return tuple(binding.items())
