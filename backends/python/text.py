"""The only ways text from a program or its path reaches generated Python (issue 12): a string
literal (`string`: repr, which escapes quotes, backslashes and every unprintable character) and
the body of a `#` comment or docstring (`comment`: one physical line, no quote or backslash that
could end or change it). Names are Python identifiers made by names.py; numbers come from the
literal printer."""


def string(text: str) -> str:
    """A Python string literal whose value is `text`."""
    return repr(text)


def comment(text: str) -> str:
    """`text` for a `#` comment or inside a `\"\"\"` docstring: printable characters stay; a
    backslash, a double quote and every other character (line breaks of every kind: LF, CR,
    VT, FF, NEL, U+2028/9; NUL; ESC; bidirectional controls) become Python escapes, so the
    line cannot end early and a docstring's value is the text itself."""
    if text.isprintable() and "\\" not in text and '"' not in text:
        return text
    out = []
    for ch in text:
        if ch == "\\":
            out.append("\\\\")
        elif ch == '"':
            out.append('\\"')
        elif ch.isprintable():
            out.append(ch)
        else:
            code = ord(ch)
            out.append(
                f"\\x{code:02x}"
                if code < 0x100
                else f"\\u{code:04x}"
                if code < 0x10000
                else f"\\U{code:08x}"
            )
    return "".join(out)
