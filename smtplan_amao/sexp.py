"""Pass 1 of parsing: a Lisp tokenizer that keeps line:column for every node.

Atoms are lower-cased (PDDL names are case-insensitive), or with ``fold_case`` off only
the keywords are (:mod:`read_case`); the original spelling is kept for messages.
Comments run from ``;`` to the end of the line.
"""

from __future__ import annotations

from dataclasses import dataclass

from .errors import InputError, Position, UnsupportedFeature

MAX_DEPTH = 200  # deeper lists would exhaust Python's recursion in later passes

# every word the readers recognise; a name spelt like one of these is folded even when
# names are case-sensitive (``AND``, ``Increase``, ``?Duration``)
KEYWORDS = frozenset(
    """define domain problem and or not imply exists forall when at over all start end
    increase decrease assign scale-up scale-down either number object minimize maximize
    total-time is-violated preference always sometime within at-most-once sometime-after
    sometime-before always-within hold-during hold-after abs min max sqrt sin cos tan exp
    log #t ?duration""".split()
)


def name_text(lexeme: str, fold_case: bool) -> str:
    """The text a reader compares: lower case, or the lexeme itself for a case-sensitive
    name (keywords, ``:sections`` and requirements are folded either way)."""
    folded = lexeme.lower()
    if fold_case or folded in KEYWORDS or folded.startswith(":"):
        return folded
    return lexeme


@dataclass(frozen=True)
class SAtom:
    text: str  # lower-cased (with case-sensitive names: keywords only)
    raw: str
    pos: Position

    def describe(self) -> str:
        return f"'{self.raw}'"


@dataclass(frozen=True)
class SList:
    items: tuple[SExpr, ...]
    pos: Position

    def describe(self) -> str:
        head = self.items[0] if self.items else None
        if isinstance(head, SAtom):
            return f"'({head.raw} ...)'"
        return "'()'" if head is None else "a nested list"


SExpr = SAtom | SList


def _scan(text: str, filename: str, split: list[Position] | None = None):
    """Yield (kind, lexeme, position): kind is '(', ')' or 'atom'. A '?' inside a word
    starts a variable, as VAL's lexer reads it (``(=?duration 1)``, ``(at?a)``); each
    such place goes to ``split``."""
    line, col, i, n = 1, 1, 0, len(text)
    while i < n:
        ch = text[i]
        if ch == "\n":
            line, col, i = line + 1, 1, i + 1
        elif ch.isspace():
            col, i = col + 1, i + 1
        elif ch == ";":
            while i < n and text[i] != "\n":
                i += 1
        elif ch in "()":
            yield ch, ch, Position(filename, line, col)
            col, i = col + 1, i + 1
        else:
            start = i
            while i < n and not text[i].isspace() and text[i] not in "();":
                i += 1
                if i < n and text[i] == "?":  # no name holds a '?': a variable starts
                    if split is not None:
                        split.append(Position(filename, line, col + i - start))
                    break
            yield "atom", text[start:i], Position(filename, line, col)
            col += i - start


def parse_sexprs(
    text: str,
    filename: str,
    stray: list[Position] | None = None,
    joined: list[Position] | None = None,
    fold_case: bool = True,
    split: list[Position] | None = None,
) -> list[SExpr]:
    """All top-level s-expressions of ``text``; raises InputError when unbalanced.

    With ``stray`` given, a ``)`` too many after a complete top-level list (seen in
    published problem files) is recorded there instead of being an error. With
    ``joined`` given, a lone ``?`` followed by a name is read as one variable, as VAL's
    lexer does (``? duration`` in SMTPlan's Toricelli generator), and recorded there.
    With ``split`` given, every variable written against the word before it
    (``(=?duration 1)``: two words) is recorded there.
    """
    stack: list[tuple[Position, list[SExpr]]] = []
    top: list[SExpr] = []
    for kind, lexeme, pos in _scan(text, filename, split):
        if kind == "(":
            if len(stack) >= MAX_DEPTH:
                raise UnsupportedFeature(
                    f"unsupported PDDL+ feature: lists nested more than {MAX_DEPTH} deep",
                    pos,
                    found="'('",
                )
            stack.append((pos, []))
        elif kind == ")":
            if stack:
                open_pos, items = stack.pop()
                (stack[-1][1] if stack else top).append(SList(tuple(items), open_pos))
            elif stray is not None and top and isinstance(top[-1], SList):
                stray.append(pos)
            else:
                raise InputError(
                    "unbalanced parentheses", pos, expected="'(' or end of file", found="')'"
                )
        else:
            items = stack[-1][1] if stack else top
            atom = SAtom(name_text(lexeme, fold_case), lexeme, pos)
            if joined is not None and _joins(items, lexeme):
                prev = items.pop()
                atom = SAtom("?" + atom.text, "?" + lexeme, prev.pos)
                joined.append(prev.pos)
            items.append(atom)
    if stack:
        open_pos = stack[-1][0]
        end = _end_position(text, filename)
        raise InputError(
            f"unbalanced parentheses: '(' opened at {open_pos.line}:{open_pos.col} is never closed",
            end,
            expected="')'",
            found="end of file",
        )
    return top


def _joins(items: list[SExpr], lexeme: str) -> bool:
    prev = items[-1] if items else None
    name = lexeme[0].isalpha() or lexeme[0] == "_"
    return isinstance(prev, SAtom) and prev.text == "?" and name


def _end_position(text: str, filename: str) -> Position:
    lines = text.split("\n")
    return Position(filename, len(lines), len(lines[-1]) + 1)


def read_single(
    text: str,
    filename: str,
    what: str,
    stray: list[Position] | None = None,
    joined: list[Position] | None = None,
    fold_case: bool = True,
    split: list[Position] | None = None,
) -> SList:
    """The one top-level list a PDDL file must hold (``what`` names it for messages)."""
    exprs = parse_sexprs(text, filename, stray, joined, fold_case, split)
    if not exprs:
        raise InputError(
            f"empty {what} file",
            Position(filename, 1, 1),
            expected="'(define ...)'",
            found="nothing",
        )
    first = exprs[0]
    if not isinstance(first, SList):
        raise InputError(
            f"not a {what}", first.pos, expected="'(define ...)'", found=first.describe()
        )
    if len(exprs) > 1:
        extra = exprs[1]
        raise InputError(
            f"text after the end of the {what}",
            extra.pos,
            expected="end of file",
            found=extra.describe(),
        )
    return first
