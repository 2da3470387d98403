"""3D pictures of AMAO configurations (matplotlib, headless Agg; the ``viz`` extra).

* :func:`still` writes a PNG: a grid of frames, the initial configuration and, with a
  plan, the configuration after every happening, the last one marked ``final``; for
  a rejected plan the frames stop at the failure, drawn with a red title and a red
  cross on the tip.
* :func:`animation` writes a GIF (matplotlib's pillow writer): the trajectory
  sampled at a fixed step, plus every happening, so that gravity's sag and each
  wrap (an event such as ``back-to-zero``) can be seen.

In each frame the base is a black square at the origin, links are segments named
at their middle (blue; green when every goal threshold on them holds, orange when
one does not), goal thresholds are dashed grey ghosts of the link at the threshold
angle with its label, and the robot's grippers are drawn on the links they hold
(a red circle on the turned link, a purple square on the one kept still).
Matplotlib is imported only here, lazily: without it the CLI reports exit code 34.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

from . import ir
from .errors import UnsupportedFeature
from .kinematics import Chain, Point, end_points
from .roots import Num, to_float
from .scene import Frame, GoalMark, initial_frame, thin, trajectory_frames
from .trajectory import build
from .validate import ValidationReport

FRAME_INCHES = 3.2  # each frame of a still, square
GIF_INCHES = 5.0
DPI = 80
COLUMNS = 4
MAX_STILL_FRAMES = 24
MAX_GIF_FRAMES = 120
GIF_FRAMES_DEFAULT = 60  # the default step spreads about this many samples over the plan
GIF_MS_PER_FRAME = 150
_GRIP_STYLE = {"kept still": ("s", "purple"), "turns": ("o", "red")}


def pyplot() -> Any:
    """``matplotlib.pyplot`` on the Agg backend, or a clear error without the extra."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from mpl_toolkits.mplot3d import Axes3D  # noqa: F401 - registers the 3d projection
    except ImportError as exc:
        raise UnsupportedFeature(
            f"drawing needs matplotlib ({exc.name or exc} is missing)",
            hint="install the viz extra: pip install 'smtplan-amao[viz]'",
        ) from None
    return plt


def still_frames(
    task: ir.Task,
    chain: Chain,
    report: ValidationReport | None,
    length: float = 1.0,
    max_frames: int = MAX_STILL_FRAMES,
) -> tuple[list[Frame], list[GoalMark]]:
    """The frames of a still: initial, then every happening (up to a failure)."""
    from .scene import goal_marks

    marks = goal_marks(task, chain)
    frames = [initial_frame(task, chain, marks, length)]
    if report is not None:
        frames += trajectory_frames(task, build(task, report, chain), marks, length)
    return thin(frames, max_frames), marks


def gif_frames(
    task: ir.Task,
    chain: Chain,
    report: ValidationReport,
    step: Fraction | None = None,
    length: float = 1.0,
    max_frames: int = MAX_GIF_FRAMES,
) -> tuple[list[Frame], list[GoalMark]]:
    """The frames of an animation: the trajectory at every happening and every step."""
    from .scene import goal_marks
    from .trajectory import end_of

    marks = goal_marks(task, chain)
    if step is None:
        step = default_step(end_of(report))
    frames = trajectory_frames(task, build(task, report, chain, step), marks, length)
    return thin(frames, max_frames), marks


def default_step(end: Num, count: int = GIF_FRAMES_DEFAULT) -> Fraction:
    """A round step giving about ``count`` samples over ``[0, end]``."""
    span = end if isinstance(end, Fraction) else Fraction(to_float(end))
    if span <= 0:
        return Fraction(1)
    return max((span / count).limit_denominator(100), Fraction(1, 100))


Box = tuple[tuple[float, float, float], float]  # centre and half side of a cube


def _ghost_end(chain: Chain, frame: Frame, mark: GoalMark, length: float) -> Point:
    """Where the link ``mark`` constrains would end at the threshold angle."""
    i = chain.links.index(mark.link)
    theta, gamma = frame.angles[i]
    if mark.plane == chain.horizontal:
        theta = float(mark.value)
    else:
        gamma = float(mark.value)
    return end_points([(theta, gamma)], length, frame.points[i])[1]


def bounding_box(
    chain: Chain, frames: Sequence[Frame], marks: Sequence[GoalMark], length: float
) -> Box:
    """One cube holding every joint and threshold ghost of every frame."""
    pts = [p for f in frames for p in f.points]
    pts += [_ghost_end(chain, f, m, length) for f in frames for m in marks]
    low = [min(p[k] for p in pts) for k in range(3)]
    high = [max(p[k] for p in pts) for k in range(3)]
    centre = tuple((a + b) / 2 for a, b in zip(low, high, strict=True))
    half = max(max(b - a for a, b in zip(low, high, strict=True)) / 2 * 1.1, length / 2)
    return (centre[0], centre[1], centre[2]), half


def _limits(ax: Any, box: Box) -> None:
    (cx, cy, cz), half = box
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    ax.set_zlim(cz - half, cz + half)
    ax.set_box_aspect((1, 1, 1))
    for axis, name in ((ax.xaxis, "x"), (ax.yaxis, "y"), (ax.zaxis, "z")):
        axis.set_ticklabels([])
        axis.set_label_text(name, fontsize=7)
        axis.labelpad = -12


def _link_colour(met: bool | None) -> str:
    return "tab:blue" if met is None else "tab:green" if met else "tab:orange"


def _draw_goals(
    ax: Any, chain: Chain, frame: Frame, marks: Sequence[GoalMark], length: float
) -> None:
    for mark in marks:
        x0, y0, z0 = frame.points[chain.links.index(mark.link)]
        a, b, c = _ghost_end(chain, frame, mark, length)
        ax.plot([x0, a], [y0, b], [z0, c], linestyle="--", color="grey", linewidth=1)
        ax.text(a, b, c, f"{mark.link}: {mark.label}", fontsize=6, color="dimgrey")


def _draw_links(ax: Any, chain: Chain, frame: Frame) -> None:
    held = {g.link: g.role for g in frame.grips}
    for i, link in enumerate(chain.links):
        (x0, y0, z0), (x1, y1, z1) = frame.points[i], frame.points[i + 1]
        width = 4.5 if link in held else 2.5
        ax.plot([x0, x1], [y0, y1], [z0, z1], color=_link_colour(frame.goals_met[i]), lw=width)
        ax.scatter([x1], [y1], [z1], color="black", s=8)
        mx, my, mz = (x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2
        ax.text(mx, my, mz, f" {link}", fontsize=7)
        if link in held:
            marker, colour = _GRIP_STYLE["kept still" if held[link] == "kept still" else "turns"]
            ax.scatter([mx], [my], [mz], marker=marker, color=colour, s=60, depthshade=False)
    ax.scatter([0], [0], [0], marker="s", color="black", s=40)


def _grip_text(frame: Frame) -> str:
    if not frame.grips:
        return "grippers: free"
    return "; ".join(f"G{k + 1} {g.link} {g.role}" for k, g in enumerate(frame.grips))


def draw_frame(
    ax: Any, chain: Chain, frame: Frame, marks: Sequence[GoalMark], length: float, box: Box
) -> None:
    """One configuration on a 3D axis."""
    _limits(ax, box)
    _draw_goals(ax, chain, frame, marks, length)
    _draw_links(ax, chain, frame)
    colour = "red" if frame.failure else "black"
    ax.set_title(frame.caption, fontsize=7, color=colour, pad=0)
    ax.text2D(0.03, 0.03, _grip_text(frame), transform=ax.transAxes, fontsize=6, color="purple")
    if frame.failure:
        x, y, z = frame.points[-1]
        ax.scatter([x], [y], [z], marker="X", color="red", s=160, depthshade=False)


def grid_shape(count: int, columns: int = COLUMNS) -> tuple[int, int]:
    cols = max(1, min(columns, count))
    return -(-count // cols), cols


def write_still(
    frames: Sequence[Frame], marks: Sequence[GoalMark], chain: Chain, out: Path, length: float
) -> tuple[int, int]:
    """The frames as a PNG grid; returns its (width, height) in pixels."""
    plt = pyplot()
    rows, cols = grid_shape(len(frames))
    fig = plt.figure(figsize=(cols * FRAME_INCHES, rows * FRAME_INCHES), dpi=DPI)
    box = bounding_box(chain, frames, marks, length)
    for k, frame in enumerate(frames):
        ax = fig.add_subplot(rows, cols, k + 1, projection="3d")
        draw_frame(ax, chain, frame, marks, length, box)
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.02, top=0.9, wspace=0.0, hspace=0.2)
    fig.savefig(out, dpi=DPI)
    plt.close(fig)
    return cols * round(FRAME_INCHES * DPI), rows * round(FRAME_INCHES * DPI)


def write_gif(
    frames: Sequence[Frame], marks: Sequence[GoalMark], chain: Chain, out: Path, length: float
) -> int:
    """The frames as an animated GIF (pillow writer); returns the frame count."""
    plt = pyplot()
    from matplotlib.animation import PillowWriter

    fig = plt.figure(figsize=(GIF_INCHES, GIF_INCHES), dpi=DPI)
    writer = PillowWriter(fps=1000 / GIF_MS_PER_FRAME)
    box = bounding_box(chain, frames, marks, length)
    with writer.saving(fig, str(out), DPI):
        for frame in frames:
            fig.clear()
            ax = fig.add_subplot(1, 1, 1, projection="3d")
            draw_frame(ax, chain, frame, marks, length, box)
            fig.subplots_adjust(left=0.0, right=1.0, bottom=0.03, top=0.9)
            writer.grab_frame()
    plt.close(fig)
    return len(frames)
