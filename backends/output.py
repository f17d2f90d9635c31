"""Writing generated files: all or nothing, and never through a link (issue 12, finding 11).

Every file of one compilation is first written to a temporary beside its target, in the output
folder, then each is renamed over its target (atomic on POSIX): a failure while writing (a full
disk, a permission) leaves the folder as it was, never a new `.h` beside a stale `.c`, and a
reader never sees half a file. A target that is a symbolic link is refused before anything is
written: following it would overwrite whatever it points to."""

import os
import tempfile
from pathlib import Path


class OutputError(OSError):
    """A generated file cannot be written; the message names it and why."""


def write_files(out_dir: Path, files: dict[str, bytes]) -> list[Path]:
    """Write `files` (name in out_dir -> content); return their paths, in the order given."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    targets = [out_dir / name for name in files]
    for target in targets:
        if target.is_symlink():
            raise OutputError(f"{target} is a symbolic link; refusing to write through it")
        if target.exists() and not target.is_file():
            raise OutputError(f"{target} exists and is not a regular file")
    temporaries: list[Path] = []
    try:
        for target, data in zip(targets, files.values(), strict=True):
            handle, name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=out_dir)
            temporaries.append(Path(name))
            with os.fdopen(handle, "wb") as f:
                f.write(data)
            os.chmod(name, 0o644 & ~_umask())
        for temporary, target in zip(temporaries, targets, strict=True):
            os.replace(temporary, target)
    finally:
        for temporary in temporaries:
            temporary.unlink(missing_ok=True)
    return targets


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
