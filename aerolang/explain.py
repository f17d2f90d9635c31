"""`aerolangc --explain CODE`: what a diagnostic code means, with the example program of
docs/language.md that gives it, what the compiler says, and the fix. The text is the reference's
own (shipped with the package as aerolang/reference/language.md), so the two never disagree."""

import re
from importlib.resources import files

from aerolang.diagnostic_codes import CODES

_SECTION = re.compile(r"^### ([EW]\d{4}):[^\n]*\n(.*?)(?=^### |^## |\Z)", re.M | re.S)


def _sections() -> dict[str, str]:
    text = files("aerolang").joinpath("reference/language.md").read_text(encoding="utf-8")
    return {code: body.strip() for code, body in _SECTION.findall(text)}


def explanation(code: str) -> str | None:
    """The explanation of a registered code, None for an unknown one."""
    code = code.strip().upper()
    entry = CODES.get(code)
    if entry is None:
        return None
    head = f"{code} ({entry.severity}, since {entry.since}): {entry.meaning}"
    if entry.status == "planned":
        head += f"\n\nNot reported yet: it belongs to {entry.feature}."
    body = _sections().get(code)
    return head if body is None else f"{head}\n\n{body}"
