"""Code generators behind one contract and one registry.

A backend (`Backend`) has a name (the `--target`), declares what it cannot express (`check`,
E0400: its own limits, run after the IR passes) and writes its files (`emit`). `BACKENDS` maps
each target to the module that provides it, imported only when that target is used; a new
backend (the FMU export, the timing analysis) registers itself with `register`. Backends never
import each other's internals; see backends/README.md.
"""

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

from aerolang.ir import nodes

from aerolang.diagnostics import Diagnostics


@dataclass(frozen=True, slots=True)
class Options:
    """What `aerolangc` passes to every backend; a backend ignores what does not concern it."""

    exact: bool = False  # Python: round every F32 operation to binary32 (bit-identical to C)
    check_contracts: bool = False  # compile REQUIRE/ENSURE/INVARIANT/ASSERT into run-time checks


class Backend(Protocol):
    name: str
    description: str

    def check(self, module: nodes.Module, diags: Diagnostics) -> None:
        """Report what this backend cannot express (E0400) in a checked module."""

    def emit(self, module: nodes.Module, out_dir: Path, options: Options) -> list[Path]:
        """Write the generated files into out_dir (which exists); return their paths."""


# target -> "module:attribute" of its Backend, imported on first use
_PROVIDERS: dict[str, str] = {
    "py": "aerolang.backends.python.backend:BACKEND",
    "c": "aerolang.backends.c.backend:BACKEND",
    "fmu": "aerolang.backends.fmu.backend:BACKEND",
}
_LOADED: dict[str, Backend] = {}


def register(name: str, provider: str | Callable[[], Backend]) -> None:
    """Make a backend available as `--target name` ("module:attribute", or a factory)."""
    if isinstance(provider, str):
        _PROVIDERS[name] = provider
    else:
        _LOADED[name] = provider()
        _PROVIDERS[name] = f"<{name}>"


def unregister(name: str) -> None:
    _PROVIDERS.pop(name, None)
    _LOADED.pop(name, None)


def names() -> tuple[str, ...]:
    return tuple(_PROVIDERS)


def backend(name: str) -> Backend:
    if name not in _LOADED:
        if name not in _PROVIDERS:
            raise ValueError(f"unknown target {name!r} (known: {', '.join(names())})")
        module, _, attribute = _PROVIDERS[name].partition(":")
        _LOADED[name] = getattr(importlib.import_module(module), attribute)
    return _LOADED[name]


def check(module: nodes.Module, target: str, diags: Diagnostics) -> None:
    """What only the backend can tell (E0400)."""
    backend(target).check(module, diags)


def generate(
    module: nodes.Module,
    target: str,
    out_dir: Path,
    exact: bool = False,
    check_contracts: bool = False,
) -> list[Path]:
    """Write the generated files for `target` into out_dir; return their paths."""
    out_dir.mkdir(parents=True, exist_ok=True)
    return backend(target).emit(module, out_dir, Options(exact, check_contracts))
