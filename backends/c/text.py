"""The only way text from a program or its path reaches generated C (issue 12): the body of a
`/* */` comment (`comment`). Names are C identifiers made by names.py and symbols.py; numbers
come from the literal printer; the generated C has no string literal made from source text."""

# Pairs that would end the comment (`*/`), open a nested one or a line comment (`/*` and `//`,
# MISRA C:2012 rule 3.1) or start a trigraph (`??`, under -trigraphs): a space goes between.
_PAIRS = ("*/", "/*", "//", "??")


def comment(text: str) -> str:
    """`text` inside `/* ... */` on one line: printable characters stay, the pairs above are
    broken up, and a backslash (which could splice lines) and every unprintable character (line
    breaks of every kind, NUL, ESC, bidirectional controls) are spelled `\\xNN` or `\\uNNNN`."""
    if text.isprintable() and "\\" not in text and not any(p in text for p in _PAIRS):
        return text
    out = []
    for ch in text:
        if ch == "\\" or not ch.isprintable():
            code = ord(ch)
            out.append(
                f"\\x{code:02x}"
                if code < 0x100
                else f"\\u{code:04x}"
                if code < 0x10000
                else f"\\U{code:08x}"
            )
        else:
            out.append(ch)
    result = "".join(out)
    while any(p in result for p in _PAIRS):
        for p in _PAIRS:
            result = result.replace(p, f"{p[0]} {p[1]}")
    return result
