"""Helpers shared by the Python backend tests: compile a program with the real compiler and
import the generated module."""

import itertools
from pathlib import Path

from aerolang.backends.python.emit import emit_module

from aerolang.compiler import compile_source
from aerolang.toolchain import generated

ROOT = Path(__file__).resolve().parents[3]
PROGRAMS = ROOT / "tests" / "programs" / "py"
_unique = itertools.count()


def compile_program(path: Path, out_dir: Path, exact: bool) -> Path:
    """Compile `path` (relative to the repository, as a user would name it) into out_dir."""
    relative = path.relative_to(ROOT).as_posix()
    result = compile_source(path.read_bytes(), relative, "py")
    assert result.ok, [d.message for d in result.diagnostics.sorted()]
    out_dir.mkdir(parents=True, exist_ok=True)
    (written,) = emit_module(result.module, out_dir, exact=exact)
    return written


def import_file(path: Path):
    name = f"aero_test_{path.stem}_{next(_unique)}"
    return generated.import_file(path, name)
