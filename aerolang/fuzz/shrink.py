"""Shrinking a failing program: delete statements, blocks and declarations (greedy delta
debugging over the indentation structure) while the failure persists, then save the result as
a regression test file."""

from collections.abc import Callable
from pathlib import Path

BLOCK_OPENERS = ("IF ", "FOR ", "WHILE ", "PROC ", "LOOP ", "COMPONENT ")


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip(" "))


def units(lines: list[str]) -> list[tuple[int, int]]:
    """(start, end) line ranges that can be deleted as a whole: a simple line, or a block from
    its opener to its END (ELIF/ELSE parts go with their IF)."""
    found = []
    for i, line in enumerate(lines):
        text = line.strip()
        if not text or text == "END" or text.startswith(("ELIF", "ELSE", "MODULE", "@")):
            continue
        if text.startswith(BLOCK_OPENERS):
            depth = _indent(line)
            end = next(
                (
                    j
                    for j in range(i + 1, len(lines))
                    if _indent(lines[j]) == depth and lines[j].strip() == "END"
                ),
                None,
            )
            if end is not None:
                found.append((i, end + 1))
            continue
        found.append((i, i + 1))
    return found


def _unwrapped(lines: list[str], start: int, end: int) -> list[str] | None:
    """An IF/FOR/WHILE block replaced by its first body (dedented), keeping the statements."""
    head = lines[start].strip()
    if not head.startswith(("IF ", "FOR ", "WHILE ")):
        return None
    depth = _indent(lines[start])
    body = []
    for line in lines[start + 1 : end - 1]:
        if _indent(line) == depth and line.strip().startswith(("ELIF", "ELSE")):
            break
        body.append(line[2:])
    return lines[:start] + body + lines[end:]


def shrink(source: str, still_fails: Callable[[str], bool], max_attempts: int = 2000) -> str:
    """The smallest program found by deleting units of `source` for which `still_fails` holds."""
    lines = source.splitlines()
    attempts = 0
    changed = True
    while changed and attempts < max_attempts:
        changed = False
        candidates = sorted(units(lines), key=lambda se: se[0] - se[1])  # biggest first
        for start, end in candidates:
            for trial in (lines[:start] + lines[end:], _unwrapped(lines, start, end)):
                if trial is None or attempts >= max_attempts:
                    continue
                attempts += 1
                if still_fails("\n".join(trial) + "\n"):
                    lines = trial
                    changed = True
                    break
            if changed:
                break
    return "\n".join(lines) + "\n"


def save_regression(source: str, directory: Path, name: str, description: str) -> Path:
    """Write the shrunk program with a header saying what failed; tests/robustness runs them all."""
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / f"{name}.aero"
    header = "".join(f"# {line}\n" for line in description.splitlines())
    path.write_text(header + source, encoding="utf-8")
    return path
