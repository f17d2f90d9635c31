"""The LALR(1) parser loop: tokens from frontend/lexing.py, tables from frontend/tables.py, and an
AST builder called once per rule, bottom up, with the rule's span and its kept children.

Three stacks run side by side with the states: values, spans (first child's start to last child's
end, keywords and brackets included) and nesting depth, so a program nested too deeply for the
recursive passes is refused here, at the first rule that crosses the limit.
"""

from aerolang.frontend.lexing import Lexer, MisplacedToken, Token
from aerolang.frontend.tables import Reduction, Tables

from aerolang.source import Span


class UnexpectedToken(Exception):
    """A token the parser cannot take; `expected` are the terminals it could, `previous` the token
    it took last."""

    def __init__(self, token: Token, expected: set[str], previous: Token | None):
        super().__init__(token.value)
        self.token, self.expected, self.previous = token, expected, previous


class TooDeep(Exception):
    def __init__(self, span: Span):
        super().__init__("too deep")
        self.span = span


def parse(text: str, tables: Tables, builder, max_depth: int):
    """The builder's value for the start rule. Raises UnexpectedToken, TooDeep, and the lexer's
    BadCharacter and NestingTooDeep."""
    actions = tables.actions
    # Per reduction, what the loop needs, unpacked at once: (size, origin, kind (below), kept
    # indices when they are all, builder method or None, the reduction for the general filter).
    plans = [
        (r.size, r.origin, _kind(r), r.pick, getattr(builder, r.builder) if r.builder else None, r)
        for r in tables.reductions
    ]
    lexer = Lexer(text, tables)
    next_token = lexer.next_token
    states, values, depths = [tables.start], [], []
    spans: list[Span | Token] = []  # a token has the four fields of a Span
    inlined: dict[tuple[int, int, str], int] = {}
    previous: Token | None = None
    try:
        tok = next_token(tables.start)
    except MisplacedToken as err:
        raise UnexpectedToken(err.token, tables.expected(states), None) from None
    while True:
        action = actions[states[-1]].get(tok.type)
        if action is None:
            raise UnexpectedToken(tok, tables.expected(states), previous)
        if action >= 0:  # shift
            states.append(action)
            values.append(tok)
            spans.append(tok)  # a token has the four fields of a Span
            depths.append(0)
            previous = tok
            try:
                tok = next_token(action)
            except MisplacedToken as err:
                raise UnexpectedToken(err.token, tables.expected(states), previous) from None
            continue
        size, origin, kind, pick, method, rule = plans[~action]
        if kind is _INLINED:
            # `?rule: child` only changes the state; a whole run of them (an operand climbing the
            # precedence levels) is looked up at once.
            key = (states[-2], states[-1], tok.type)
            goto = inlined.get(key)
            if goto is None:
                goto = inlined[key] = tables.after_inlined(*key)
            states[-1] = goto
        else:
            if size:
                children = values[-size:]
                first, last = spans[-size], spans[-1]
                span = Span(first.line, first.col, last.end_line, last.end_col)
                depth = max(depths[-size:])
                del states[-size:], values[-size:], spans[-size:], depths[-size:]
            else:
                children, depth = [], 0
                span = Span(tok.line, tok.col, tok.line, tok.col)
            if pick is not None:
                kept = children if len(pick) == size else [children[i] for i in pick]
            else:
                kept = _filtered(rule, children)
            if kind is _BUILT:
                value = method(span, *kept)
                depth += 1
                if depth > max_depth:
                    raise TooDeep(span)
            elif (
                kind is _BRACKETED
            ):  # `?rule: "(" child ")"`: the rules around it span the brackets
                value = kept[0]
            else:  # a `_rule`'s list, spliced into its parent's children
                value = kept
            goto = actions[states[-1]][origin]
            states.append(goto)
            values.append(value)
            spans.append(span)
            depths.append(depth)
        if goto == tables.accept and tok.type == "$END":
            return values[-1]


_INLINED, _BRACKETED, _SPLICED, _BUILT = "inlined", "bracketed", "spliced", "built"


def _kind(rule: Reduction) -> str:
    if rule.passthrough:
        return _INLINED if rule.size == 1 else _BRACKETED
    return _SPLICED if rule.builder is None else _BUILT


def _filtered(rule: Reduction, children: list) -> list:
    """The kept children with placeholders and spliced `_rule` lists, as Lark's child filter."""
    kept = []
    for i, splice, nones in rule.kept:
        if nones:
            kept += [None] * nones
        if splice and not kept:
            # The list of a left-recursive `_rule` (a block's statements), consumed here: grown in
            # place, as Lark does, so a long block costs linear time.
            kept = children[i]
        elif splice:
            kept += children[i]
        else:
            kept.append(children[i])
    if rule.nones_after:
        kept += [None] * rule.nones_after
    return kept
