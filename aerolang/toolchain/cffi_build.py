"""Build a cffi API-mode extension once and cache it by a hash of everything that goes into it.

One helper for the C loader (generated programs) and the simulator's C kernels. A build happens in
a temporary directory inside the cache and is published by renaming a staged directory named by
the digest: atomic, so concurrent builds of the same key keep the first and never see half a file.
This module imports nothing of the compiler (the simulator's physics uses it).
"""

from __future__ import annotations

import hashlib
import itertools
import os
import shutil
import sys
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType

import cffi

from aerolang.toolchain.generated import import_file


class BuildError(RuntimeError):
    """The C compiler failed or could not be run; the message carries its reason."""


@dataclass(frozen=True, slots=True)
class Extension:
    """What goes into one extension module.

    `files` are written into the build directory (headers and sources by name), `sources` name the
    ones among them that are compiled besides cffi's own module source, which is `preamble`.
    `key` holds anything else the result depends on (compiler version, CPU model)."""

    stem: str
    cdef: str
    preamble: str
    files: Mapping[str, bytes] = field(default_factory=dict)
    sources: Sequence[str] = ()
    compile_args: Sequence[str] = ()
    libraries: Sequence[str] = ()
    key: Sequence[str] = ()

    def digest(self) -> str:
        h = hashlib.sha256()
        parts: Iterable[bytes] = (
            self.cdef.encode(),
            self.preamble.encode(),
            *(name.encode() + b"\0" + self.files[name] for name in sorted(self.files)),
            " ".join(self.sources).encode(),
            " ".join(self.compile_args).encode(),
            " ".join(self.libraries).encode(),
            *(k.encode() for k in self.key),
            cffi.__version__.encode(),
            sys.version.encode(),
        )
        for part in parts:
            h.update(part)
            h.update(b"\0")
        return h.hexdigest()[:24]


def build_cached(ext: Extension, cache: Path, fresh: bool = False) -> ModuleType:
    """The extension's module (its `ffi` and `lib`), built into cache/<digest>/ unless it is there.

    The cache must be private (created 0700; refused when another user owns it or others may
    write to it), and an entry is used only when the SHA-256 recorded beside its `.so` when it was
    built still matches: a corrupt or half-removed entry (no `.so`, a truncated one, one that will
    not import) is removed and built again. `fresh`: a module whose C globals are independent of
    any earlier load in this process (a second load of the same program), built under a name of
    its own, since one shared object is loaded once per process."""
    cache = cache.resolve()  # cffi compiles from inside the build directory: no relative paths
    _private(cache)
    digest = ext.digest()
    name = f"{ext.stem}_{digest}"
    if fresh:
        name = f"{name}_{next(_LOADS)}"
    elif name in sys.modules:
        return sys.modules[name]
    target = cache / (digest if not fresh else name.removeprefix(f"{ext.stem}_"))
    library = _verified(target, name)
    if library is None:
        shutil.rmtree(target, ignore_errors=True)
        library = _build(ext, name, cache, target)
    try:
        return import_file(library, name)
    except ImportError:
        # Verified yet unloadable (built by another cffi, say): build once more, then give up.
        shutil.rmtree(target, ignore_errors=True)
        return import_file(_build(ext, name, cache, target), name)


_LOADS = itertools.count(1)


def _private(cache: Path) -> None:
    try:
        cache.mkdir(mode=0o700, parents=True, exist_ok=True)
        info = cache.stat()
    except OSError as err:
        raise BuildError(f"cannot use the build cache {cache}: {err.strerror or err}") from None
    if hasattr(os, "getuid") and info.st_uid != os.getuid():
        raise BuildError(f"the build cache {cache} belongs to another user; use a private one")
    if info.st_mode & 0o022:
        raise BuildError(
            f"others may write to the build cache {cache} (mode {info.st_mode & 0o777:o}); "
            "it must be private (chmod 700)"
        )


def _digest_of(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _verified(target: Path, name: str) -> Path | None:
    """The entry's `.so` when its recorded SHA-256 matches, else None."""
    library = next(target.glob(f"{name}*.so"), None) if target.is_dir() else None
    if library is None:
        return None
    recorded = library.with_name(library.name + ".sha256")
    try:
        return library if recorded.read_text().strip() == _digest_of(library) else None
    except OSError:
        return None


def _build(ext: Extension, name: str, cache: Path, target: Path) -> Path:
    cache.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="build-", dir=cache) as tmp:
        work = Path(tmp)
        for file_name, data in ext.files.items():
            (work / file_name).write_bytes(data)
        ffi = cffi.FFI()
        ffi.cdef(ext.cdef)
        ffi.set_source(
            name,
            ext.preamble,
            sources=[str(work / s) for s in ext.sources],
            include_dirs=[str(work)],
            extra_compile_args=list(ext.compile_args),
            libraries=list(ext.libraries),
        )
        try:
            built = Path(ffi.compile(tmpdir=str(work), verbose=False))
        except Exception as err:  # distutils/setuptools raise their own CompileError types
            raise BuildError(str(err)) from None
        staged = work / "staged"
        staged.mkdir()
        shutil.copy2(built, staged / built.name)
        (staged / (built.name + ".sha256")).write_text(_digest_of(built) + "\n")
        try:
            staged.rename(target)  # atomic: a concurrent build of the same key keeps the first
        except OSError:
            if not target.is_dir():
                raise
    library = _verified(target, name)
    if library is None:
        raise BuildError(f"the build cache entry {target} is not what was just built")
    return library
