"""Mutation mode: inject one unit error into a well-typed generated program (swap a unit, drop a
conversion, change an exponent, ...) and require the compiler to reject it with the right
E01xx code at the mutated line, and nowhere else."""

from dataclasses import dataclass

from aerolang.compiler import compile_source
from aerolang.fuzz.generate import Mutation, ProgramGenerator


@dataclass(frozen=True, slots=True)
class MutationResult:
    seed: int
    mutation: Mutation
    line: int
    source: str  # the mutated program
    found: tuple[tuple[int, str], ...]  # (line, code) of every error reported

    @property
    def ok(self) -> bool:
        return (
            bool(self.found)
            and all(line == self.line for line, _ in self.found)
            and any(code == self.mutation.code for _, code in self.found)
        )

    def describe(self) -> str:
        return (
            f"seed {self.seed} {self.mutation.kind}: line {self.line} `{self.mutation.mutant}` should give "
            f"{self.mutation.code} there; got {', '.join(f'{c} at line {n}' for n, c in self.found) or 'no error'}"
        )


def mutants(seed: int, size: int = 1) -> tuple[str, list[tuple[Mutation, int, str]]]:
    """The well-typed program for `seed` and, for each mutation site, (mutation, line, mutated source)."""
    gen = ProgramGenerator(seed, size=size, mutations=True)
    source = gen.program()
    lines = source.splitlines()
    found = []
    for m in gen.mutations:
        marker = f"# @mutant{m.key}"
        index = next(i for i, line in enumerate(lines) if line.endswith(marker))
        mutated = lines[index].replace(m.original, m.mutant, 1)
        assert mutated != lines[index], m
        found.append(
            (m, index + 1, "\n".join(lines[:index] + [mutated] + lines[index + 1 :]) + "\n")
        )
    return source, found


def check_mutants(seed: int, size: int = 1) -> tuple[bool, list[MutationResult]]:
    """(did the unmutated program compile, the result of every mutation)."""
    source, sites = mutants(seed, size)
    if not compile_source(source.encode(), f"mutant{seed}.aero").ok:
        return False, []
    results = []
    for m, line, mutated in sites:
        result = compile_source(mutated.encode(), f"mutant{seed}.aero")
        errors = tuple(
            (d.span.line, d.code) for d in result.diagnostics.sorted() if d.severity == "error"
        )
        results.append(MutationResult(seed, m, line, mutated, errors))
    return True, results
