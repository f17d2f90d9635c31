"""Lark's LALR(1) analysis of aerolang.lark, flattened for the parser loop in frontend/lalr.py.

Lark computes the tables (and caches them); this module reads them once into plain lists and
dicts: Lark's own driver, with its tree building and position propagation, costs several times
the parse itself on a large program (docs/compiler.md). The child filtering (anonymous tokens
dropped, `_rule` children spliced, `[x]` placeholders, `?rule` inlining) follows Lark's
ParseTreeBuilder, so the AST builder sees exactly what a Lark transformer would.
"""

import re
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from importlib import resources

from lark import Lark
from lark.lexer import TerminalDef
from lark.parsers.lalr_analysis import Shift

# The lexer (frontend/lexing.py) drops newlines inside brackets, so every state must be able to
# read one, as with Lark's `always_accept`.
ALWAYS_ACCEPT = frozenset({"_NL"})


@dataclass(frozen=True, slots=True)
class Reduction:
    """One grammar rule as the parser loop applies it."""

    origin: str  # the nonterminal it goes to
    size: int  # how many stack entries it pops
    kept: tuple[tuple[int, bool, int], ...]  # (child index, splice it, None placeholders before it)
    nones_after: int
    builder: str | None  # AstBuilder method; None for a `_rule` whose children the parent splices
    passthrough: bool  # an inlined `?rule` alternative: its one kept child stands for it
    pick: (
        tuple[int, ...] | None
    )  # the kept children's indices, when no splice or placeholder is involved


@dataclass(frozen=True, slots=True)
class Scanner:
    """The lexer of one parser state: Lark's contextual lexer, which only tries the terminals that
    state accepts, so `-2` reads as SIGNED_INT after `m^` and as '-' and a NUMBER elsewhere."""

    match: Callable[[str, int], re.Match[str] | None]  # the compiled alternation's `match`
    keywords: dict[str, dict[str, str]]  # regex terminal -> {keyword text: keyword terminal}


class Tables:
    """Actions per state (a shift's target state, or ~index of a reduction), the reductions, and
    the scanners, each built the first time its state is met."""

    def __init__(self, lark: Lark):
        table = lark.parser.parser._parse_table  # Lark keeps no public handle on its LALR table
        self.start = table.start_states["start"]
        self.accept = table.end_states["start"]
        self.terminals: dict[str, TerminalDef] = {t.name: t for t in lark.terminals}
        self.ignore = frozenset(lark.lexer_conf.ignore)
        self.multiline = frozenset(
            t.name for t in lark.terminals if _may_match_newline(t.pattern.to_regexp())
        )
        self.reductions: list[Reduction] = []
        index: dict[object, int] = {}
        self.actions: list[dict[str, int]] = []
        for state in range(len(table.states)):
            row = {}
            for symbol, (action, arg) in table.states[state].items():
                if action is Shift:
                    row[symbol] = arg
                else:
                    if arg not in index:
                        index[arg] = len(self.reductions)
                        self.reductions.append(_reduction(arg))
                    row[symbol] = ~index[arg]
            self.actions.append(row)
        # Ignored terminals that stay on one line (blanks) are skipped by every scanner in the same
        # match as the token after them.
        blanks = [
            t.pattern.to_regexp()
            for t in lark.terminals
            if t.name in self.ignore and t.name not in self.multiline
        ]
        self._blanks = f"(?:{'|'.join(blanks)})*+" if blanks else ""
        self._blank_run = re.compile(self._blanks).match
        self._scanners: dict[frozenset[str], Scanner] = {}
        self.state_scanners: list[Scanner | None] = [None] * len(self.actions)
        self.root_scanner = self._scanner(frozenset(self.terminals))

    def after_inlined(self, below: int, top: int, lookahead: str) -> int:
        """The state after the run of `?rule: child` reductions that `lookahead` makes from `top`
        (with `below` under it, which such a reduction never changes)."""
        while True:
            action = self.actions[top].get(lookahead)
            if action is None or action >= 0 or top == self.accept:
                return top
            rule = self.reductions[~action]
            if not (rule.passthrough and rule.size == 1):
                return top
            top = self.actions[below][rule.origin]

    def after_blanks(self, text: str, pos: int) -> int:
        blanks = self._blank_run(text, pos)
        assert blanks is not None  # the pattern also matches the empty string
        return blanks.end()

    def expected(self, stack: list[int]) -> set[str]:
        """The terminals the parser could shift next from this stack of states, for an error
        message. The top state's own list is too long: LALR(1) merges states, so it also names
        tokens that follow the same phrase elsewhere (a `)` or `,` after the condition of an IF)."""
        return {t for t in self.actions[stack[-1]] if t.isupper() and self._would_shift(stack, t)}

    def _would_shift(self, stack: list[int], terminal: str) -> bool:
        states = list(stack)
        while True:
            action = self.actions[states[-1]].get(terminal)
            if action is None:
                return False
            if action >= 0:
                return True
            rule = self.reductions[~action]
            if rule.size:
                del states[-rule.size :]
            goto = self.actions[states[-1]].get(rule.origin)
            if goto is None:
                return False
            if goto == self.accept:
                return terminal == "$END"
            states.append(goto)

    def scanner(self, state: int) -> Scanner:
        found = self.state_scanners[state]
        if found is None:
            accepts = frozenset(s for s in self.actions[state] if s in self.terminals)
            found = self.state_scanners[state] = self._scanner(
                accepts | self.ignore | ALWAYS_ACCEPT
            )
        return found

    def _scanner(self, accepts: frozenset[str]) -> Scanner:
        """Lark's BasicLexer for these terminals: one alternation ordered by priority, then
        longest pattern; a keyword that a regex terminal also matches (END and NAME) is read by
        the regex and renamed afterwards."""
        if accepts in self._scanners:
            return self._scanners[accepts]
        terminals = sorted(
            (self.terminals[name] for name in accepts),
            key=lambda t: (-t.priority, -t.pattern.max_width, -len(t.pattern.value), t.name),
        )
        keywords: dict[str, dict[str, str]] = {}
        embedded = set()
        for regex in (t for t in terminals if t.pattern.type == "re"):
            for word in (
                t for t in terminals if t.pattern.type == "str" and t.priority == regex.priority
            ):
                found = re.match(regex.pattern.to_regexp(), word.pattern.value)
                if found and found.group(0) == word.pattern.value:
                    keywords.setdefault(regex.name, {})[word.pattern.value] = word.name
                    if set(word.pattern.flags) <= set(regex.pattern.flags):
                        embedded.add(word.name)
        alternation = "|".join(
            f"(?P<{t.name}>{t.pattern.to_regexp()})" for t in terminals if t.name not in embedded
        )
        scanner = self._scanners[accepts] = Scanner(
            re.compile(f"{self._blanks}(?:{alternation})").match, keywords
        )
        return scanner


def _may_match_newline(regexp: str) -> bool:
    """Whether a terminal's tokens may move the line count (Lark's test, erring on yes)."""
    return "\n" in regexp or "\\n" in regexp or "\\s" in regexp or "[^" in regexp or "(?s" in regexp


def _reduction(rule) -> Reduction:
    """Lark's ParseTreeBuilder chain for one rule (child filter, then `?rule` inlining)."""
    options = rule.options
    empty = options.empty_indices or (False,) * (len(rule.expansion) + 1)
    # Lark lists placeholder slots as True entries between the symbols' False ones.
    nones_at = [len(run) for run in "".join("1" if e else "0" for e in empty).split("0")]
    kept = []
    nones = 0
    for i, symbol in enumerate(rule.expansion):
        nones += nones_at[i]
        if options.keep_all_tokens or not (symbol.is_term and symbol.filter_out):
            kept.append((i, not symbol.is_term and symbol.name.startswith("_"), nones))
            nones = 0
    nones += nones_at[len(rule.expansion)]
    origin = rule.origin.name
    spliced = origin.startswith("_")
    passthrough = (
        bool(options.expand1)
        and not rule.alias
        and len(kept) == 1
        and not kept[0][1]
        and kept[0][2] == 0
        and nones == 0
    )
    simple = nones == 0 and not any(splice or before for _, splice, before in kept)
    return Reduction(
        origin,
        len(rule.expansion),
        tuple(kept),
        nones,
        None if spliced or passthrough else (rule.alias or origin),
        passthrough,
        tuple(i for i, _, _ in kept) if simple else None,
    )


@cache
def tables() -> Tables:
    grammar = resources.files("aerolang.frontend").joinpath("aerolang.lark").read_text("utf-8")
    return Tables(
        Lark(grammar, parser="lalr", lexer="contextual", maybe_placeholders=True, cache=True)
    )
