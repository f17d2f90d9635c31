"""Build build/typecheck/aerolang: the import package as setuptools installs it, made of symlinks.

pyproject.toml maps the fixed top-level layout (frontend/, ir/, backends/, runtime_c/, sim/) onto
aerolang.* through `package-dir`; mypy and import-linter find packages by directory, so they read
this tree instead (mypy_path in [tool.mypy], PYTHONPATH for lint-imports). The mapping is read from
pyproject.toml, so it has one home. Usage: python .ci/shadow_tree.py [OUT]
"""

from __future__ import annotations

import shutil
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def build(out: Path) -> Path:
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    mapping: dict[str, str] = config["tool"]["setuptools"]["package-dir"]
    if out.exists():
        shutil.rmtree(out)
    # Deepest first is not needed: a package whose directory is its parent's subdirectory under
    # the same name (aerolang.ir.passes = ir/passes) arrives through the parent's link.
    for package, directory in sorted(mapping.items()):
        parts = package.split(".")
        parent_package = ".".join(parts[:-1])
        if parent_package in mapping and Path(mapping[parent_package]) / parts[-1] == Path(
            directory
        ):
            continue
        source = ROOT / directory
        target = out.joinpath(*parts)
        if package == "aerolang":  # the root package's own directory: link its entries one by one
            target.mkdir(parents=True, exist_ok=True)
            for entry in source.iterdir():
                if entry.name != "__pycache__" and not (target / entry.name).exists():
                    (target / entry.name).symlink_to(entry)
            continue
        target.parent.mkdir(parents=True, exist_ok=True)
        if target.is_symlink():
            target.unlink()
        target.symlink_to(source, target_is_directory=True)
    return out


if __name__ == "__main__":
    print(build(Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "build" / "typecheck"))
