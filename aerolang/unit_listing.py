"""`aerolangc units [QUERY]`: the built-in unit table as the compiler reads it (ir/unit_table.py):
each atom's dimension, exact scale and whether SI prefixes apply."""

from dataclasses import dataclass

from aerolang.ir.unit_table import (
    COHERENT,
    PREFIXABLE,
    SCALED,
    LookupError_,
    builtin_unit,
)
from aerolang.ir.units import Unit, format_dimension


@dataclass(frozen=True, slots=True)
class UnitRow:
    name: str
    dimension: str
    scale: str
    prefixes: bool


def _row(name: str, unit: Unit) -> UnitRow:
    return UnitRow(name, format_dimension(unit), str(unit.scale), name in PREFIXABLE)


def unit_rows(query: str | None = None) -> list[UnitRow] | LookupError_:
    """Every atom; or the unit a name means (prefixes read as the compiler reads them); or the
    atoms whose name contains the query or whose dimension is the query (`m/s`)."""
    atoms = [_row(n, u) for n, u in (*COHERENT.items(), *SCALED.items())]
    if not query:
        return atoms
    found = builtin_unit(query)
    if isinstance(found, Unit):
        return [_row(query, found)]
    matches = [r for r in atoms if query in r.name or r.dimension == query]
    return matches or found


def render(rows: list[UnitRow]) -> str:
    header = UnitRow("unit", "dimension", "scale to SI", False)
    width = [
        max(len(getattr(r, f)) for r in [header, *rows]) for f in ("name", "dimension", "scale")
    ]
    lines = []
    for r in [header, *rows]:
        prefix = "prefixes" if r is header else ("yes" if r.prefixes else "no")
        cells = (
            r.name.ljust(width[0]),
            r.dimension.ljust(width[1]),
            r.scale.ljust(width[2]),
            prefix,
        )
        lines.append("  ".join(cells).rstrip())
    return "\n".join(lines)
