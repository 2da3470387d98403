"""What a picture of an AMAO configuration shows, as plain data (no matplotlib here).

A :class:`Frame` is one configuration: its time and caption, the joint positions from
forward kinematics, the grippers (which links the robot holds: the links that are
not ``freeToMove``; the one turned on a plane by an ``increasing``/``decreasing``
atom, the other kept still), and, for a rejected plan, the failure. :class:`GoalMark`
is a goal threshold ``(op (angle LINK PLANE) value)`` read from the goal's
comparisons, drawn on the link it constrains.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from . import ir
from .evaluate import State, holds, initial_state
from .kinematics import Chain, Point, end_points, split_atom
from .plan import format_time
from .roots import Num, to_float
from .trajectory import Row, Trajectory

_FLIP = {"<": ">", "<=": ">=", ">": "<", ">=": "<=", "=": "=", "!=": "!="}


@dataclass(frozen=True)
class GoalMark:
    link: str
    plane: str
    op: str
    value: Fraction
    condition: ir.Compare

    @property
    def label(self) -> str:
        return f"{self.plane} {self.op} {format_time(self.value).rstrip('0').rstrip('.')}"


@dataclass(frozen=True)
class Grip:
    link: str
    role: str  # "kept still" or "turns h +" / "turns v -"


@dataclass(frozen=True)
class Frame:
    time: Num
    kind: str  # "initial", "happening", "sample", "final", "failure"
    caption: str
    angles: tuple[tuple[float, float], ...]
    points: tuple[Point, ...]
    grips: tuple[Grip, ...]
    goals_met: tuple[bool | None, ...]  # per link: None when no goal constrains it
    failure: str | None = None

    @property
    def time_float(self) -> float:
        return to_float(self.time)


def _threshold(cmp: ir.Compare, chain: Chain) -> GoalMark | None:
    """``a * angle + b OP 0`` with one angle fluent -> ``angle OP' -b / a``."""
    if not cmp.expr.is_linear() or len(cmp.expr.variables()) != 1:
        return None
    ((fluent, coeff),) = cmp.expr.linear_coefficients().items()
    head, args = split_atom(fluent)
    if len(args) != 2 or args[0] not in chain.links or fluent != chain.fluent(*args):
        return None
    op = cmp.op if coeff > 0 else _FLIP[cmp.op]
    return GoalMark(args[0], args[1], op, -cmp.expr.constant_value() / coeff, cmp)


def _compares(cond: ir.Condition) -> list[ir.Compare]:
    if isinstance(cond, ir.Compare):
        return [cond]
    if isinstance(cond, ir.And):
        return [c for item in cond.items for c in _compares(item)]
    return []  # thresholds under or/not are not one link's bound: not drawn


def goal_marks(task: ir.Task, chain: Chain) -> list[GoalMark]:
    marks = [_threshold(c, chain) for c in _compares(task.goal)]
    return [m for m in marks if m is not None]


def grips(task: ir.Task, chain: Chain, state: State) -> tuple[Grip, ...]:
    """The robot's grippers in ``state``: held links, the turned one first."""
    free_known = any(split_atom(a)[0] == "freetomove" for a in task.atoms)
    held = (
        [] if not free_known else [x for x in chain.links if f"(freetomove {x})" not in state.true]
    )
    planes = {chain.horizontal, chain.vertical}
    turned: dict[str, str] = {}
    for atom in sorted(state.true):
        head, args = split_atom(atom)
        if len(args) == 2 and args[0] in chain.links and args[1] in planes:
            sign = "-" if "decreas" in head else "+" if "increas" in head else None
            if sign:
                turned[args[0]] = f"turns {args[1]} {sign}"
    ordered = [x for x in held if x in turned] + [x for x in held if x not in turned]
    ordered += [x for x in turned if x not in held]
    return tuple(Grip(x, turned.get(x, "kept still")) for x in ordered)


def goals_met(chain: Chain, marks: list[GoalMark], state: State) -> tuple[bool | None, ...]:
    out: list[bool | None] = []
    for link in chain.links:
        mine = [m for m in marks if m.link == link]
        out.append(all(holds(m.condition, state) for m in mine) if mine else None)
    return tuple(out)


def time_text(time: Num) -> str:
    """A readable time: exact when it is a short decimal, else a 3-place float."""
    exact = format_time(time)
    return exact if len(exact) <= 9 and "/" not in exact else f"{to_float(time):.3f}"


def caption_for(row: Row) -> str:
    what = list(row.actions) + [e for e in row.events if "reset" not in e]
    text = f"t = {time_text(row.time)}"
    if row.kind == "happening" and row.happening is not None:
        text += f"  (happening {row.happening})"
    return text + ("\n" + "\n".join(what[:3]) if what else "")


def make_frame(
    task: ir.Task,
    chain: Chain,
    marks: list[GoalMark],
    state: State,
    time: Num,
    kind: str,
    caption: str,
    length: float,
    failure: str | None = None,
) -> Frame:
    exact = chain.angles(state.values)
    floats = tuple((to_float(t), to_float(g)) for t, g in exact)
    points = tuple(end_points(exact, length))
    met = goals_met(chain, marks, state)
    return Frame(time, kind, caption, floats, points, grips(task, chain, state), met, failure)


def initial_frame(task: ir.Task, chain: Chain, marks: list[GoalMark], length: float) -> Frame:
    state = initial_state(task)
    return make_frame(task, chain, marks, state, Fraction(0), "initial", "initial", length)


def trajectory_frames(
    task: ir.Task, traj: Trajectory, marks: list[GoalMark], length: float
) -> list[Frame]:
    """One frame per trajectory row; the last is ``final`` (or ``failure``)."""
    frames: list[Frame] = []
    for i, row in enumerate(traj.rows):
        kind, caption, failure = row.kind, caption_for(row), None
        if row.kind == "failure":
            failure = traj.failure
            caption = f"t = {time_text(row.time)}  FAILURE\n{traj.failure}"
        elif i == len(traj.rows) - 1:
            kind, caption = "final", caption.replace("t = ", "final, t = ", 1)
        frames.append(
            make_frame(task, traj.chain, marks, row.state, row.time, kind, caption, length, failure)
        )
    return frames


def _even(items: list, count: int) -> list:
    if len(items) <= count:
        return items
    if count <= 1:
        return items[:count] if count > 0 else []
    return [items[round(i * (len(items) - 1) / (count - 1))] for i in range(count)]


def _inner(indices: list[int], count: int, size: int) -> list[int]:
    """``count`` of ``indices`` (inside ``0 .. size - 1``) spread as if the ends were taken."""
    return [i for i in _even([0, *indices, size - 1], count + 2) if 0 < i < size - 1]


def thin(frames: list[Frame], limit: int) -> list[Frame]:
    """At most ``limit`` frames, first and last kept; happenings (wraps, actions,
    the failure) are kept before time samples, each kind evenly spread."""
    if limit < 2 or len(frames) <= limit:
        return frames
    ends = {0, len(frames) - 1}
    keys = [i for i in range(1, len(frames) - 1) if frames[i].kind != "sample"]
    rest = [i for i in range(1, len(frames) - 1) if frames[i].kind == "sample"]
    chosen = set(_inner(keys, limit - 2, len(frames)))
    chosen |= set(_inner(rest, limit - 2 - len(chosen), len(frames)))
    return [frames[i] for i in sorted(ends | chosen)]
