"""Forward kinematics of an AMAO articulated object from its absolute link angles.

Convention (the paper's Figure 1, robot-centred frame, degrees, ``z`` up):

* ``theta`` is a link's angle on the *horizontal* plane: the azimuth of its vertical
  plane, measured from ``+x`` towards ``+y``.
* ``gamma`` is its angle on the *vertical* plane, measured from straight *down*
  (``-z``, the rest position under gravity, 0 = 360) towards the azimuth direction:
  90 is horizontal along ``theta``, 180 is straight up along ``z`` (the unstable
  position gravity turns away from), 270 is horizontal along ``theta + 180``. So the
  unit direction of a link is ``(sin g cos t, sin g sin t, -cos g)``.

The chain is drawn from the base: the first link of :attr:`Chain.links` starts at the
origin, each next one starts at the end of the previous one. In the AMAO domains the
robot keeps a link still and turns the one it is connected to, which carries every
link it ``affects``; the base is therefore the link that affects the others (``l_n``
in the generated problems) and the free tip is ``l1``. The order is read from the
static ``connected``/``affects`` facts; without them the links are taken in natural
name order.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction

from . import ir
from .errors import InputError
from .roots import Num, to_float

ANGLE_FUNCTION = "angle"
HORIZONTAL_NAMES = ("h", "horizontal", "hor", "xy", "xaxes", "x", "yaxes", "y")
VERTICAL_NAMES = ("v", "vertical", "ver", "vert", "zaxes", "z")
CONVENTION = (
    "degrees; horizontal angle: azimuth from +x towards +y; vertical angle: from straight "
    "down (0 = 360, rest under gravity) towards the azimuth, 90 horizontal, 180 up along z; "
    "links drawn base first, base link from the origin"
)
Point = tuple[float, float, float]
_ATOM = re.compile(r"^\((\S+)((?:\s+\S+)*)\)$")


def split_atom(name: str) -> tuple[str, tuple[str, ...]]:
    """``"(angle l1 h)"`` -> ``("angle", ("l1", "h"))``."""
    match = _ATOM.match(name.strip())
    if match is None:
        return name, ()
    return match.group(1).lower(), tuple(match.group(2).split())


@dataclass(frozen=True)
class Chain:
    """The links from the base to the tip, and the names of the two planes."""

    links: tuple[str, ...]
    horizontal: str
    vertical: str

    def fluent(self, link: str, plane: str) -> str:
        return f"({ANGLE_FUNCTION} {link} {plane})"

    def angles(self, values: Mapping[str, Num]) -> list[tuple[Num, Num]]:
        """Exact ``(theta, gamma)`` of every link, base first."""
        return [
            (values[self.fluent(link, self.horizontal)], values[self.fluent(link, self.vertical)])
            for link in self.links
        ]


def _natural(name: str) -> tuple:
    return tuple(int(p) if p.isdigit() else p for p in re.split(r"(\d+)", name))


def angle_arguments(task: ir.Task) -> tuple[list[str], list[str]]:
    """Links (first arguments of ``angle``) and planes (second), in natural order."""
    names = set(task.fluents) | set(task.init_values) | set(task.static_values)
    pairs = [split_atom(n) for n in names]
    args = [a for head, a in pairs if head == ANGLE_FUNCTION and len(a) == 2]
    links = sorted({a[0] for a in args}, key=_natural)
    planes = sorted({a[1] for a in args}, key=_natural)
    return links, planes


def _pick_plane(planes: Sequence[str], wanted: str | None, known: Sequence[str]) -> str | None:
    if wanted is not None:
        if wanted.lower() not in planes:
            raise InputError(f"no plane {wanted!r} among the angle planes {list(planes)}")
        return wanted.lower()
    return next((p for p in planes if p in known), None)


def identify_planes(
    planes: Sequence[str], horizontal: str | None = None, vertical: str | None = None
) -> tuple[str, str]:
    """Which plane is horizontal and which vertical: options first, then the names."""
    if len(planes) != 2:
        raise InputError(f"expected two angle planes (horizontal, vertical), found {list(planes)}")
    hor = _pick_plane(planes, horizontal, HORIZONTAL_NAMES)
    ver = _pick_plane(planes, vertical, VERTICAL_NAMES)
    if hor is None and ver is not None:
        hor = next(p for p in planes if p != ver)
    if ver is None and hor is not None:
        ver = next(p for p in planes if p != hor)
    if hor is None or ver is None or hor == ver:
        raise InputError(
            f"cannot tell the horizontal from the vertical plane among {list(planes)}",
            hint="name them with --horizontal-plane / --vertical-plane",
        )
    return hor, ver


def _static_pairs(task: ir.Task, predicate: str) -> list[tuple[str, str]]:
    facts = [split_atom(f) for f in set(task.static_true) | set(task.init_true)]
    return [(a[0], a[1]) for head, a in facts if head == predicate.lower() and len(a) == 2]


def chain_order(task: ir.Task, links: Sequence[str]) -> tuple[str, ...]:
    """Base first: walk ``connected`` from the link that affects the most others."""
    neighbours: dict[str, set[str]] = {link: set() for link in links}
    for a, b in _static_pairs(task, "connected"):
        if a in neighbours and b in neighbours:
            neighbours[a].add(b)
            neighbours[b].add(a)
    reach = {link: 0 for link in links}
    for a, _ in _static_pairs(task, "affects"):
        reach[a] = reach.get(a, 0) + 1
    ends = [link for link in links if len(neighbours[link]) <= 1]
    if not ends or any(len(n) > 2 for n in neighbours.values()):
        return tuple(links)
    start = max(ends, key=lambda link: (reach.get(link, 0), -links.index(link)))
    order, previous = [start], None
    while len(order) < len(links):
        following = sorted(neighbours[order[-1]] - {previous} - set(order), key=_natural)
        if not following:
            return tuple(links)  # not one connected chain: fall back to name order
        previous = order[-1]
        order.append(following[0])
    return tuple(order)


def discover_chain(
    task: ir.Task, horizontal: str | None = None, vertical: str | None = None
) -> Chain:
    """The chain of ``task``, read from its ``angle`` fluents and static facts."""
    links, planes = angle_arguments(task)
    if not links:
        raise InputError("the task has no (angle LINK PLANE) fluents to draw")
    hor, ver = identify_planes(planes, horizontal, vertical)
    return Chain(chain_order(task, links), hor, ver)


def cos_sin(degrees: Num) -> tuple[float, float]:
    """Cosine and sine of an exact angle in degrees, exact at multiples of 90."""
    if isinstance(degrees, (int, Fraction)):
        turn = Fraction(degrees) % 360
        exact = {0: (1.0, 0.0), 90: (0.0, 1.0), 180: (-1.0, 0.0), 270: (0.0, -1.0)}
        if turn in exact:
            return exact[int(turn)]
    rad = math.radians(to_float(degrees))
    return math.cos(rad), math.sin(rad)


def direction(theta: Num, gamma: Num) -> Point:
    """Unit vector of a link with azimuth ``theta`` and vertical angle ``gamma``."""
    ct, st = cos_sin(theta)
    cg, sg = cos_sin(gamma)
    return (sg * ct, sg * st, -cg)


def end_points(
    angles: Iterable[tuple[Num, Num]], length: float = 1.0, base: Point = (0.0, 0.0, 0.0)
) -> list[Point]:
    """Joint positions from the base (origin) to the tip: ``len(angles) + 1`` points."""
    points: list[Point] = [base]
    for theta, gamma in angles:
        d = direction(theta, gamma)
        x, y, z = points[-1]
        points.append((x + length * d[0], y + length * d[1], z + length * d[2]))
    return points
