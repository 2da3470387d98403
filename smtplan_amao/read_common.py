"""Shared pieces of the domain and problem readers: context, typed lists, type checks."""

from __future__ import annotations

from dataclasses import dataclass, field

from .errors import InputError, Position, UnsupportedFeature
from .sexp import SAtom, SExpr, SList
from .syntax import Domain, Param, Signature


@dataclass(frozen=True)
class Warning_:
    message: str
    position: Position | None

    def __str__(self) -> str:
        where = f"{self.position}: " if self.position else ""
        return f"{where}warning: {self.message}"


@dataclass
class Context:
    """Where the reader is: the breadcrumb trail and the warnings collected so far."""

    trail: tuple[str, ...]
    warnings: list[Warning_] = field(default_factory=list)

    def enter(self, step: str) -> Context:
        return Context(self.trail + (step,), self.warnings)

    def error(self, message: str, node: SExpr | Position | None, expected=None, found=None):
        pos = node if isinstance(node, Position) or node is None else node.pos
        if found is None and isinstance(node, (SAtom, SList)):
            found = node.describe()
        return InputError(message, pos, self.trail, expected, found)

    def unsupported(self, feature: str, node: SExpr) -> UnsupportedFeature:
        return UnsupportedFeature(
            f"unsupported PDDL+ feature: {feature}", node.pos, self.trail, found=node.describe()
        )

    def warn(self, message: str, pos: Position | None) -> None:
        self.warnings.append(Warning_(message, pos))


def expect_list(node: SExpr, ctx: Context, expected: str) -> SList:
    if not isinstance(node, SList):
        raise ctx.error(f"expected {expected}", node, expected=expected)
    return node


def expect_atom(node: SExpr, ctx: Context, expected: str) -> SAtom:
    if not isinstance(node, SAtom):
        raise ctx.error(f"expected {expected}", node, expected=expected)
    return node


def head_of(node: SList) -> str | None:
    return node.items[0].text if node.items and isinstance(node.items[0], SAtom) else None


def sections(root: SList, ctx: Context, allowed: tuple[str, ...], what: str, example: str):
    """Yield ``(keyword, list)`` for each section after ``(define (KIND NAME)``."""
    for section in root.items[2:]:
        lst = expect_list(section, ctx, f"a {what} section such as '{example}'")
        key = head_of(lst)
        if key not in allowed:
            raise ctx.error(
                f"unknown {what} section",
                lst.items[0] if lst.items else lst,
                expected="one of " + ", ".join(allowed),
            )
        yield key, lst


def expect_name(node: SExpr, ctx: Context, what: str) -> SAtom:
    atom = expect_atom(node, ctx, what)
    if atom.text.startswith(("?", ":", "-")) or atom.text[0].isdigit():
        raise ctx.error(f"expected {what}", atom, expected=what)
    return atom


def read_typed_list(items: tuple[SExpr, ...], ctx: Context, variables: bool) -> list[Param]:
    """``a b - t c`` or ``?x ?y -t``: names with their types (``object`` by default)."""
    result: list[Param] = []
    pending: list[SAtom] = []
    i = 0
    while i < len(items):
        node = items[i]
        if isinstance(node, SAtom) and node.text.startswith("-") and not _is_number(node.text):
            type_text = node.text[1:]
            if type_text:
                types: tuple[str, ...] = (type_text,)
            else:
                i += 1
                if i >= len(items):
                    raise ctx.error(
                        "missing type after '-'", node, expected="a type name", found="end of list"
                    )
                types = _read_type(items[i], ctx)
            if not pending:
                raise ctx.error("type given without names", node, expected="a name before '-'")
            result.extend(Param(a.text, types, a.pos) for a in pending)
            pending = []
        else:
            what = "a variable such as ?x" if variables else "a name"
            atom = expect_atom(node, ctx, what)
            if variables != atom.text.startswith("?"):
                raise ctx.error(f"expected {what}", atom, expected=what)
            taken = {p.name for p in result} | {a.text for a in pending}
            if variables and atom.text in taken:
                raise ctx.error(
                    f"variable '{atom.raw}' declared twice", atom, expected="distinct variables"
                )
            pending.append(atom)
        i += 1
    result.extend(Param(a.text, ("object",), a.pos) for a in pending)
    return result


def _read_type(node: SExpr, ctx: Context) -> tuple[str, ...]:
    if isinstance(node, SAtom):
        return (node.text,)
    if head_of(node) == "either" and len(node.items) > 1:
        return tuple(expect_name(t, ctx, "a type name").text for t in node.items[1:])
    raise ctx.error("bad type", node, expected="a type name or '(either t1 t2 ...)'")


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def supertypes(domain: Domain, type_name: str) -> set[str]:
    """The type and all its ancestors (``object`` included)."""
    seen = {type_name, "object"}
    stack = [type_name]
    while stack:
        for parent in domain.types.get(stack.pop(), ()):
            if parent not in seen:
                seen.add(parent)
                stack.append(parent)
    return seen


def types_compatible(domain: Domain, actual: tuple[str, ...], wanted: tuple[str, ...]) -> bool:
    """Whether every type an argument may have is (a subtype of) some wanted type."""
    if "object" in wanted:
        return True
    return all(supertypes(domain, t) & set(wanted) for t in actual)


def types_overlap(domain: Domain, actual: tuple[str, ...], wanted: tuple[str, ...]) -> bool:
    """Whether some type is below both an actual and a wanted type: objects of it fit."""
    candidates = set(domain.types) | set(actual) | set(wanted)
    above = (supertypes(domain, t) for t in candidates)
    return any(ups & set(actual) and ups & set(wanted) for ups in above)


def check_declared_types(domain: Domain, params: list[Param], ctx: Context) -> None:
    for p in params:
        for t in p.types:
            if t != "object" and t not in domain.types:
                raise ctx.error(
                    f"undeclared type '{t}'",
                    p.pos,
                    expected="a type declared in :types",
                    found=f"'{t}'",
                )


def keyword_fields(lst: SList, ctx: Context, allowed: tuple[str, ...]) -> dict:
    """The ``:key value`` pairs after ``(:kind NAME``, keys checked against ``allowed``."""
    fields = {}
    items = lst.items[2:]
    for i in range(0, len(items), 2):
        key = expect_atom(items[i], ctx, "a keyword such as :parameters")
        if key.text not in allowed:
            raise ctx.error("unknown keyword", key, expected=" or ".join(allowed))
        if i + 1 >= len(items):
            raise ctx.error(
                f"missing value after {key.raw}", key, expected="a list", found="end of list"
            )
        fields[key.text] = items[i + 1]
    return fields


def function_signature(domain: Domain, name: str, ctx: Context, pos: Position) -> Signature | None:
    """The declared function ``name``; or, with a warning, the one declared with '-'
    and '_' swapped (ENHSP's HVAC set declares ``air-flow`` and uses ``air_flow``)."""
    sig = domain.functions.get(name)
    if sig is not None:
        return sig
    key = name.replace("-", "_")
    variants = [n for n in domain.functions if n.replace("-", "_") == key]
    if len(variants) != 1:
        return None
    message = f"function '{name}' is not declared; read as the declared '{variants[0]}'"
    if all(w.message != message for w in ctx.warnings):
        ctx.warn(message, pos)
    return domain.functions[variants[0]]
