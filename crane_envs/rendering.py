"""Renderers of the crane environments: pygame for the cranes, numpy for the spring models.

Rendering only reads a *scene* (a dict the env builds from its state) and
never touches the physics. World coordinates are SI metres, y up; pixels come
only through a view's transform (:meth:`CraneRenderer.to_pixels` for the main
view).

* :class:`CraneRenderer` (the ``render`` extra, pygame imported when it is
  built) draws ``PlanarCrane-v0`` in side view (a girder over the travel
  range, the trolley on its wheels, the cable, hook block and payload, the
  target and a scale bar) and ``TowerCrane-v0`` in top view (base on its
  track, mast, jib, counter-jib and counterweight, the payload and its fading
  trace, the target) beside a side elevation and an end view of the swing.
  ``rgb_array`` returns the frame; ``human`` blits the same frame to a window.
* :class:`Canvas` is a small numpy raster (anti-aliased lines and discs,
  rectangles and a built-in 5 x 8 bitmap font) that the spring models draw
  with, without pygame.

Every frame has a header with the elapsed time, the swing (current angle
and amplitude, or the spring deflection) and the env's ``render_label``
(the active policy's name, when set).
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
from gymnasium.error import DependencyNotInstalled

__all__ = ["Canvas", "CraneRenderer", "nice_length", "signed"]

Colour = tuple[int, int, int]

BACKGROUND: Colour = (248, 248, 245)
HEADER: Colour = (232, 235, 240)
RULE: Colour = (200, 204, 212)
TEXT: Colour = (30, 32, 38)
MUTED: Colour = (105, 110, 120)
LABEL_BG: Colour = (52, 64, 84)
LABEL_FG: Colour = (255, 255, 255)
STRUCT: Colour = (236, 184, 38)
STRUCT_EDGE: Colour = (140, 100, 16)
TROLLEY: Colour = (40, 96, 168)
TROLLEY_EDGE: Colour = (20, 50, 100)
WHEEL: Colour = (45, 45, 50)
CABLE: Colour = (35, 35, 40)
HOOK: Colour = (92, 94, 102)
HOOK_EDGE: Colour = (40, 40, 46)
PAYLOAD: Colour = (196, 72, 48)
"""Fill of the payload (unique in a frame: tests locate the payload by it)."""
PAYLOAD_EDGE: Colour = (110, 35, 22)
TRACE: Colour = (214, 120, 96)
TARGET: Colour = (32, 150, 80)
"""Target markers (unique in a frame: tests locate the target by it)."""
TARGET_TEXT: Colour = (20, 110, 55)
GROUND: Colour = (225, 220, 207)
GROUND_EDGE: Colour = (165, 157, 140)
SCALE: Colour = (24, 24, 30)
"""The scale bar (unique in a frame: tests measure the bar by it)."""
PANEL: Colour = (238, 240, 236)
GRID: Colour = (226, 229, 222)
STEEL: Colour = (120, 124, 132)
COUNTERWEIGHT: Colour = (128, 130, 136)
SLEEPER: Colour = (196, 178, 150)


def _import_pygame() -> Any:
    try:
        import pygame
    except ImportError as exc:  # pragma: no cover - exercised without pygame only
        raise DependencyNotInstalled(
            'pygame is not installed; install the render extra: pip install "crane-shaping[render]"'
        ) from exc
    return pygame


def nice_length(limit: float) -> float:
    """Return the largest 1-2-5 length (1, 2, 5 times a power of ten) not above ``limit`` (> 0)."""
    if not (limit > 0.0 and math.isfinite(limit)):
        raise ValueError(f"limit must be a finite length > 0, got {limit!r}")
    power = 10.0 ** math.floor(math.log10(limit))
    for step in (5.0, 2.0, 1.0):
        if step * power <= limit * (1.0 + 1e-12):
            return step * power
    return power  # pragma: no cover - 1 * power <= limit always


def signed(value: float, digits: int = 2) -> str:
    """Format ``value`` with its sign (``+1.20``), zero as ``+0.00`` (never ``-0.00``)."""
    return f"{round(value, digits) + 0.0:+.{digits}f}"


def _blend(colour: Colour, background: Colour, alpha: float) -> Colour:
    a = min(max(alpha, 0.0), 1.0)
    return tuple(round(b + (c - b) * a) for c, b in zip(colour, background, strict=True))  # type: ignore[return-value]


# --------------------------------------------------------------------------- bitmap font
# A 5 x 8 bitmap font drawn for this project: 5 columns, rows 0-6 above the
# baseline (row 6 is the baseline row) and row 7 for descenders. One entry per
# character: eight rows of "#" (ink) and "." separated by spaces.
_GLYPH_ROWS: dict[str, str] = {
    " ": "..... ..... ..... ..... ..... ..... ..... .....",
    "0": ".###. #...# #..## #.#.# ##..# #...# .###. .....",
    "1": "..#.. .##.. ..#.. ..#.. ..#.. ..#.. .###. .....",
    "2": ".###. #...# ....# ...#. ..#.. .#... ##### .....",
    "3": "##### ...#. ..#.. ...#. ....# #...# .###. .....",
    "4": "...#. ..##. .#.#. #..#. ##### ...#. ...#. .....",
    "5": "##### #.... ####. ....# ....# #...# .###. .....",
    "6": "..##. .#... #.... ####. #...# #...# .###. .....",
    "7": "##### ....# ...#. ..#.. .#... .#... .#... .....",
    "8": ".###. #...# #...# .###. #...# #...# .###. .....",
    "9": ".###. #...# #...# .#### ....# ...#. .##.. .....",
    "A": ".###. #...# #...# ##### #...# #...# #...# .....",
    "B": "####. #...# #...# ####. #...# #...# ####. .....",
    "C": ".###. #...# #.... #.... #.... #...# .###. .....",
    "D": "###.. #..#. #...# #...# #...# #..#. ###.. .....",
    "E": "##### #.... #.... ####. #.... #.... ##### .....",
    "F": "##### #.... #.... ####. #.... #.... #.... .....",
    "G": ".###. #...# #.... #.### #...# #...# .#### .....",
    "H": "#...# #...# #...# ##### #...# #...# #...# .....",
    "I": ".###. ..#.. ..#.. ..#.. ..#.. ..#.. .###. .....",
    "J": "..### ...#. ...#. ...#. ...#. #..#. .##.. .....",
    "K": "#...# #..#. #.#.. ##... #.#.. #..#. #...# .....",
    "L": "#.... #.... #.... #.... #.... #.... ##### .....",
    "M": "#...# ##.## #.#.# #.#.# #...# #...# #...# .....",
    "N": "#...# #...# ##..# #.#.# #..## #...# #...# .....",
    "O": ".###. #...# #...# #...# #...# #...# .###. .....",
    "P": "####. #...# #...# ####. #.... #.... #.... .....",
    "Q": ".###. #...# #...# #...# #.#.# #..#. .##.# .....",
    "R": "####. #...# #...# ####. #.#.. #..#. #...# .....",
    "S": ".#### #.... #.... .###. ....# ....# ####. .....",
    "T": "##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#.. .....",
    "U": "#...# #...# #...# #...# #...# #...# .###. .....",
    "V": "#...# #...# #...# #...# #...# .#.#. ..#.. .....",
    "W": "#...# #...# #...# #.#.# #.#.# #.#.# .#.#. .....",
    "X": "#...# #...# .#.#. ..#.. .#.#. #...# #...# .....",
    "Y": "#...# #...# .#.#. ..#.. ..#.. ..#.. ..#.. .....",
    "Z": "##### ....# ...#. ..#.. .#... #.... ##### .....",
    "a": "..... ..... .###. ....# .#### #...# .#### .....",
    "b": "#.... #.... ####. #...# #...# #...# ####. .....",
    "c": "..... ..... .###. #.... #.... #...# .###. .....",
    "d": "....# ....# .#### #...# #...# #...# .#### .....",
    "e": "..... ..... .###. #...# ##### #.... .###. .....",
    "f": "..##. .#..# .#... ###.. .#... .#... .#... .....",
    "g": "..... ..... .#### #...# #...# .#### ....# .###.",
    "h": "#.... #.... #.##. ##..# #...# #...# #...# .....",
    "i": "..#.. ..... .##.. ..#.. ..#.. ..#.. .###. .....",
    "j": "...#. ..... ..##. ...#. ...#. ...#. #..#. .##..",
    "k": "#.... #.... #..#. #.#.. ##... #.#.. #..#. .....",
    "l": ".##.. ..#.. ..#.. ..#.. ..#.. ..#.. .###. .....",
    "m": "..... ..... ##.#. #.#.# #.#.# #.#.# #.#.# .....",
    "n": "..... ..... #.##. ##..# #...# #...# #...# .....",
    "o": "..... ..... .###. #...# #...# #...# .###. .....",
    "p": "..... ..... ####. #...# #...# ####. #.... #....",
    "q": "..... ..... .#### #...# #...# .#### ....# ....#",
    "r": "..... ..... #.##. ##..# #.... #.... #.... .....",
    "s": "..... ..... .#### #.... .###. ....# ####. .....",
    "t": ".#... .#... ###.. .#... .#... .#..# ..##. .....",
    "u": "..... ..... #...# #...# #...# #..## .##.# .....",
    "v": "..... ..... #...# #...# #...# .#.#. ..#.. .....",
    "w": "..... ..... #...# #...# #.#.# #.#.# .#.#. .....",
    "x": "..... ..... #...# .#.#. ..#.. .#.#. #...# .....",
    "y": "..... ..... #...# #...# #...# .#### ....# .###.",
    "z": "..... ..... ##### ...#. ..#.. .#... ##### .....",
    ".": "..... ..... ..... ..... ..... .##.. .##.. .....",
    ",": "..... ..... ..... ..... ..... .##.. ..#.. .#...",
    ":": "..... .##.. .##.. ..... .##.. .##.. ..... .....",
    ";": "..... .##.. .##.. ..... .##.. ..#.. .#... .....",
    "-": "..... ..... ..... ##### ..... ..... ..... .....",
    "+": "..... ..#.. ..#.. ##### ..#.. ..#.. ..... .....",
    "=": "..... ..... ##### ..... ##### ..... ..... .....",
    "(": "...#. ..#.. .#... .#... .#... ..#.. ...#. .....",
    ")": ".#... ..#.. ...#. ...#. ...#. ..#.. .#... .....",
    "[": ".###. .#... .#... .#... .#... .#... .###. .....",
    "]": ".###. ...#. ...#. ...#. ...#. ...#. .###. .....",
    "/": "..... ....# ...#. ..#.. .#... #.... ..... .....",
    "%": "##... ##..# ...#. ..#.. .#... #..## ...## .....",
    "_": "..... ..... ..... ..... ..... ..... ..... #####",
    "'": "..#.. ..#.. .#... ..... ..... ..... ..... .....",
    '"': ".#.#. .#.#. ..... ..... ..... ..... ..... .....",
    "!": "..#.. ..#.. ..#.. ..#.. ..#.. ..... ..#.. .....",
    "?": ".###. #...# ....# ...#. ..#.. ..... ..#.. .....",
    "*": "..... ..#.. #.#.# .###. #.#.# ..#.. ..... .....",
    "<": "...#. ..#.. .#... #.... .#... ..#.. ...#. .....",
    ">": ".#... ..#.. ...#. ....# ...#. ..#.. .#... .....",
    "#": ".#.#. .#.#. ##### .#.#. ##### .#.#. .#.#. .....",
    "&": ".##.. #..#. #.#.. .#... #.#.# #..#. .##.# .....",
    "|": "..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#..",
    "~": "..... ..... .#... #.#.# ...#. ..... ..... .....",
    "\u00b0": ".##.. #..#. #..#. .##.. ..... ..... ..... .....",
    "\u03b8": ".###. #...# #...# ##### #...# #...# .###. .....",
}
GLYPH_WIDTH = 5
GLYPH_HEIGHT = 8


@functools.lru_cache(maxsize=1)
def glyphs() -> dict[str, np.ndarray]:
    """Return the bitmap font: each character's (8, 5) boolean ink mask."""
    return {
        ch: np.array([[c == "#" for c in row] for row in rows.split()], dtype=bool)
        for ch, rows in _GLYPH_ROWS.items()
    }


class Canvas:
    """An RGB image drawn with numpy alone: anti-aliased lines and discs, rectangles, text.

    Coordinates are pixels (x right, y down; a pixel's centre at integer
    coordinates); everything is clipped to the image.

    Parameters
    ----------
    width, height : int
        Image size in pixels, >= 1.
    background : tuple of int
        RGB fill.
    """

    def __init__(self, width: int, height: int, background: Colour = BACKGROUND) -> None:
        if width < 1 or height < 1:
            raise ValueError(f"width and height must be >= 1 pixel, got {(width, height)!r}")
        self.image = np.empty((height, width, 3), dtype=np.uint8)
        self.image[:] = background
        self.width = width
        self.height = height

    def rect(self, x0: float, y0: float, x1: float, y1: float, colour: Colour) -> None:
        """Fill the pixels of columns ``[x0, x1)`` and rows ``[y0, y1)`` (rounded)."""
        c0, c1 = max(round(x0), 0), min(round(x1), self.width)
        r0, r1 = max(round(y0), 0), min(round(y1), self.height)
        if c0 < c1 and r0 < r1:
            self.image[r0:r1, c0:c1] = colour

    def frame(
        self, x0: float, y0: float, x1: float, y1: float, colour: Colour, width: int = 1
    ) -> None:
        """Outline the rectangle ``[x0, x1) x [y0, y1)`` with ``width`` pixels inside it."""
        self.rect(x0, y0, x1, y0 + width, colour)
        self.rect(x0, y1 - width, x1, y1, colour)
        self.rect(x0, y0, x0 + width, y1, colour)
        self.rect(x1 - width, y0, x1, y1, colour)

    def _blend(self, r0: int, c0: int, alpha: np.ndarray, colour: Colour) -> None:
        h, w = alpha.shape
        region = self.image[r0 : r0 + h, c0 : c0 + w].astype(np.float32)
        a = alpha[..., None]
        region += (np.asarray(colour, dtype=np.float32) - region) * a
        self.image[r0 : r0 + h, c0 : c0 + w] = np.rint(region).astype(np.uint8)

    def _box(self, xs: Iterable[float], ys: Iterable[float], pad: float) -> tuple[int, ...] | None:
        xs, ys = list(xs), list(ys)
        c0 = max(math.floor(min(xs) - pad), 0)
        c1 = min(math.ceil(max(xs) + pad) + 1, self.width)
        r0 = max(math.floor(min(ys) - pad), 0)
        r1 = min(math.ceil(max(ys) + pad) + 1, self.height)
        if c0 >= c1 or r0 >= r1:
            return None
        return c0, c1, r0, r1

    def line(
        self,
        p0: Sequence[float],
        p1: Sequence[float],
        colour: Colour,
        width: float = 1.0,
    ) -> None:
        """Draw an anti-aliased segment ``width`` pixels wide (round caps)."""
        (x0, y0), (x1, y1) = p0, p1
        if not all(math.isfinite(v) for v in (x0, y0, x1, y1)):
            return
        half = 0.5 * width
        box = self._box((x0, x1), (y0, y1), half + 1.0)
        if box is None:
            return
        c0, c1, r0, r1 = box
        yy, xx = np.mgrid[r0:r1, c0:c1].astype(np.float32)
        dx, dy = x1 - x0, y1 - y0
        n2 = dx * dx + dy * dy
        if n2 > 0.0:
            t = np.clip(((xx - x0) * dx + (yy - y0) * dy) / n2, 0.0, 1.0)
        else:
            t = np.zeros_like(xx)
        dist = np.hypot(xx - (x0 + t * dx), yy - (y0 + t * dy))
        self._blend(r0, c0, np.clip(half + 0.5 - dist, 0.0, 1.0), colour)

    def polyline(
        self, points: Sequence[Sequence[float]], colour: Colour, width: float = 1.0
    ) -> None:
        """Draw anti-aliased segments through ``points``."""
        for a, b in itertools.pairwise(points):
            self.line(a, b, colour, width)

    def disc(self, centre: Sequence[float], radius: float, colour: Colour) -> None:
        """Fill an anti-aliased disc."""
        x, y = centre
        box = self._box((x,), (y,), radius + 1.0)
        if box is None:
            return
        c0, c1, r0, r1 = box
        yy, xx = np.mgrid[r0:r1, c0:c1].astype(np.float32)
        dist = np.hypot(xx - x, yy - y)
        self._blend(r0, c0, np.clip(radius + 0.5 - dist, 0.0, 1.0), colour)

    @staticmethod
    def text_size(text: str, scale: int = 2) -> tuple[int, int]:
        """Width and height (pixels) of ``text`` at ``scale`` (pixels per font pixel)."""
        n = len(text)
        return (max(n * (GLYPH_WIDTH + 1) - 1, 0) * scale, GLYPH_HEIGHT * scale)

    def text(
        self,
        x: float,
        y: float,
        text: str,
        colour: Colour = TEXT,
        scale: int = 2,
        anchor: str = "left",
    ) -> int:
        """Draw ``text`` with its top at ``y``; return its width (pixels).

        ``anchor`` ("left", "centre", "right") says where ``x`` is. Characters
        the font lacks are drawn as ``?``.
        """
        font = glyphs()
        w, _ = self.text_size(text, scale)
        x0 = round(x - (w / 2 if anchor == "centre" else w if anchor == "right" else 0))
        y0 = round(y)
        for i, ch in enumerate(text):
            mask = font.get(ch, font["?"])
            big = np.repeat(np.repeat(mask, scale, axis=0), scale, axis=1)
            cx = x0 + i * (GLYPH_WIDTH + 1) * scale
            c0, r0 = max(cx, 0), max(y0, 0)
            c1 = min(cx + big.shape[1], self.width)
            r1 = min(y0 + big.shape[0], self.height)
            if c0 >= c1 or r0 >= r1:
                continue
            sub = big[r0 - y0 : r1 - y0, c0 - cx : c1 - cx]
            self.image[r0:r1, c0:c1][sub] = colour
        return w


# --------------------------------------------------------------------------- pygame renderer
class _View:
    """A uniform world (m, y up) to pixel (y down) transform."""

    __slots__ = ("ox", "oy", "scale")

    def __init__(self, scale: float, ox: float, oy: float) -> None:
        self.scale, self.ox, self.oy = scale, ox, oy

    def __call__(self, x: float, y: float) -> tuple[float, float]:
        return self.ox + x * self.scale, self.oy - y * self.scale


class CraneRenderer:
    """Draws a crane scene with pygame (``PlanarCrane-v0`` and ``TowerCrane-v0``).

    Every frame is drawn to one off-screen surface: ``rgb_array`` returns it
    as an array, ``human`` blits it to a window (only the display and font
    modules of pygame are initialised, no audio). The views fit the
    episode's move (its start and target, the cable's reach including the
    hoist's range) and only ever zoom out within an episode, when the crane
    leaves them.

    Parameters
    ----------
    render_mode : {"human", "rgb_array"}
        ``"human"`` opens a window; ``"rgb_array"`` draws off-screen.
    fps : float
        Frame rate of the ``"human"`` window (frames/s), > 0.
    size : tuple of int
        Width and height in pixels, each in [120, 4000].

    Notes
    -----
    A scene is a dict with ``kind`` (``"planar"`` or ``"tower"``), ``time``
    (s), ``swing_deg`` (amplitude, deg), ``angle_deg`` (current swing angle,
    deg) and ``label`` (str or None) and, for the planar crane, ``rail``
    (m, m), ``travel`` (start and target of the suspension point, m),
    ``suspension`` (x, y), ``links`` (hook and payload positions, m),
    ``target`` (m), ``trace`` (payload positions, m) and ``max_length``
    (the longest the pendulum gets, m); for the tower crane, ``workspace``,
    ``base``, ``base_start``, ``base_target``, ``slew`` (rad), ``radius``,
    ``jib_length``, ``suspension``, ``payload``, ``offset`` (the payload's 3-D
    offset from the suspension point, m), ``target``, ``trace``, ``radial``
    and ``tangential`` (rad), ``cable_length`` and ``max_length`` (m).
    """

    def __init__(
        self, render_mode: str, fps: float = 50, size: tuple[int, int] = (600, 400)
    ) -> None:
        if render_mode not in ("human", "rgb_array"):
            raise ValueError(f"render_mode must be 'human' or 'rgb_array', got {render_mode!r}")
        if not (isinstance(fps, (int, float)) and math.isfinite(fps) and fps > 0):
            raise ValueError(f"fps must be a finite number > 0, got {fps!r}")
        w, h = size
        if not all(isinstance(v, int) and 120 <= v <= 4000 for v in (w, h)):
            raise ValueError(f"size must be two ints in [120, 4000] pixels, got {size!r}")
        self.pygame = pg = _import_pygame()
        self.render_mode = render_mode
        self.fps = fps
        self.size = (w, h)
        self.window: Any = None
        self.clock: Any = None
        if not pg.font.get_init():
            pg.font.init()
        k = h / 400.0
        self._k = k
        self.font = pg.font.Font(None, max(10, round(20 * k)))
        self.small_font = pg.font.Font(None, max(9, round(17 * k)))
        self.label_font = pg.font.Font(None, max(10, round(20 * k)))
        self.label_font.set_bold(True)
        self._header_h = round(28 * k)
        self._view = _View(1.0, 0.0, 0.0)
        self._fit_key: Any = None
        self._extent: list[float] = []
        self._last_time = math.inf

    # ------------------------------------------------------------ transforms
    @property
    def scale(self) -> float:
        """Pixels per metre of the main view (the side view; the tower's top view)."""
        return self._view.scale

    def to_pixels(self, x: float, y: float) -> tuple[int, int]:
        """World point (m, y up) of the main view to pixel coordinates (y down)."""
        px, py = self._view(x, y)
        return round(px), round(py)

    def _new_fit(self, scene: dict[str, Any], key: Any) -> bool:
        """Whether the view must be fitted afresh (a new episode or a new move)."""
        t = float(scene.get("time", 0.0))
        fresh = key != self._fit_key or t < self._last_time or t == 0.0
        self._last_time = t
        self._fit_key = key
        return fresh

    # ------------------------------------------------------------------ draw
    def draw(self, scene: dict[str, Any]) -> np.ndarray | None:
        """Draw one frame; return an (H, W, 3) uint8 array in ``rgb_array`` mode, else None."""
        pg = self.pygame
        if self.render_mode == "human" and self.window is None:
            pg.display.init()  # not pygame.init(): no audio (ALSA) on a headless machine
            self.window = pg.display.set_mode(self.size)
            pg.display.set_caption("crane-shaping")
            self.clock = pg.time.Clock()
        surf = pg.Surface(self.size)
        surf.fill(BACKGROUND)
        if scene["kind"] == "tower":
            self._draw_tower(surf, scene)
        else:
            self._draw_planar(surf, scene)
        self._draw_header(surf, scene)
        if self.render_mode == "human":
            assert self.window is not None
            self.window.blit(surf, (0, 0))
            pg.event.pump()
            pg.display.flip()
            self.clock.tick(self.fps)
            return None
        return np.ascontiguousarray(pg.surfarray.array3d(surf).transpose(1, 0, 2))

    # ------------------------------------------------------------ primitives
    def _segment(
        self, surf: Any, colour: Colour, p0: Sequence[float], p1: Sequence[float], width: float
    ) -> None:
        """Draw an anti-aliased segment ``width`` pixels wide."""
        pg = self.pygame
        (x0, y0), (x1, y1) = p0, p1
        dx, dy = x1 - x0, y1 - y0
        n = math.hypot(dx, dy)
        if width <= 1.2 or n == 0.0:
            pg.draw.aaline(surf, colour, (x0, y0), (x1, y1))
            return
        nx, ny = -dy / n, dx / n
        if width < 2.6:  # two anti-aliased lines half a pixel either side of the axis
            off = 0.5 * (width - 1.0)
            for sgn in (-off, off):
                pg.draw.aaline(
                    surf, colour, (x0 + nx * sgn, y0 + ny * sgn), (x1 + nx * sgn, y1 + ny * sgn)
                )
            return
        ox, oy = nx * width / 2, ny * width / 2
        pts = [(x0 + ox, y0 + oy), (x1 + ox, y1 + oy), (x1 - ox, y1 - oy), (x0 - ox, y0 - oy)]
        pg.draw.polygon(surf, colour, pts)
        pg.draw.aalines(surf, colour, True, pts)

    def _polygon(
        self, surf: Any, fill: Colour, pts: Sequence[Sequence[float]], edge: Colour | None = None
    ) -> None:
        pg = self.pygame
        pg.draw.polygon(surf, fill, pts)
        pg.draw.aalines(surf, edge or fill, True, pts)

    def _disc(self, surf: Any, colour: Colour, centre: Sequence[float], radius: float) -> None:
        from pygame import gfxdraw

        x, y, r = round(centre[0]), round(centre[1]), max(1, round(radius))
        gfxdraw.filled_circle(surf, x, y, r, colour)
        gfxdraw.aacircle(surf, x, y, r, colour)

    def _box(
        self,
        surf: Any,
        centre: Sequence[float],
        down: Sequence[float],
        half_w: float,
        half_h: float,
        fill: Colour,
        edge: Colour,
    ) -> list[tuple[float, float]]:
        """Draw a rectangle centred at ``centre`` whose 'down' axis is the unit vector ``down``."""
        cx, cy = centre
        ux, uy = down
        vx, vy = -uy, ux
        pts = [
            (cx - vx * half_w - ux * half_h, cy - vy * half_w - uy * half_h),
            (cx + vx * half_w - ux * half_h, cy + vy * half_w - uy * half_h),
            (cx + vx * half_w + ux * half_h, cy + vy * half_w + uy * half_h),
            (cx - vx * half_w + ux * half_h, cy - vy * half_w + uy * half_h),
        ]
        self._polygon(surf, fill, pts, edge)
        return pts

    def _dashed(
        self,
        surf: Any,
        colour: Colour,
        p0: Sequence[float],
        p1: Sequence[float],
        width: int = 1,
        dash: float = 6.0,
    ) -> None:
        pg = self.pygame
        (x0, y0), (x1, y1) = p0, p1
        n = math.hypot(x1 - x0, y1 - y0)
        steps = max(1, int(n / dash))
        for i in range(0, steps, 2):
            a, b = i / steps, min((i + 1) / steps, 1.0)
            pg.draw.line(
                surf,
                colour,
                (round(x0 + (x1 - x0) * a), round(y0 + (y1 - y0) * a)),
                (round(x0 + (x1 - x0) * b), round(y0 + (y1 - y0) * b)),
                width,
            )

    def _text(
        self,
        surf: Any,
        text: str,
        pos: Sequence[float],
        colour: Colour = TEXT,
        font: Any = None,
        anchor: str = "left",
    ) -> int:
        """Blit ``text`` with its vertical centre at ``pos[1]``; return its width."""
        img = (font or self.font).render(text, True, colour)
        w, h = img.get_size()
        x = pos[0] - (w / 2 if anchor == "centre" else w if anchor == "right" else 0)
        surf.blit(img, (round(x), round(pos[1] - h / 2)))
        return int(w)

    def _trace(self, surf: Any, view: _View, trace: Sequence[Sequence[float]]) -> None:
        """Draw the payload's recent path, fading with age."""
        n = len(trace)
        if n < 2:
            return
        pts = [view(x, y) for x, y in trace]
        for i in range(1, n):
            colour = _blend(TRACE, BACKGROUND, 0.15 + 0.85 * i / (n - 1))
            self.pygame.draw.aaline(surf, colour, pts[i - 1], pts[i])

    def _scale_bar(self, surf: Any, x: float, y: float, scale: float, max_px: float) -> None:
        """Draw a scale bar (left end ``x``, centre row ``y``) of a 1-2-5 length <= ``max_px``."""
        pg = self.pygame
        k = self._k
        length = nice_length(max_px / scale)
        n = round(length * scale)
        hh = max(3, round(6 * k))
        top = round(y - hh / 2)
        pg.draw.rect(surf, SCALE, (round(x), top, n, hh))
        inner = max(1, round(k))
        half = n // 2
        pg.draw.rect(
            surf,
            (255, 255, 255),
            (round(x) + half, top + inner, n - half - inner, hh - 2 * inner),
        )
        text = f"{length:g} m"
        self._text(surf, text, (x + n + 6 * k, y), TEXT, self.small_font)

    # ---------------------------------------------------------------- header
    def _draw_header(self, surf: Any, scene: dict[str, Any]) -> None:
        pg = self.pygame
        k = self._k
        w = self.size[0]
        hh = self._header_h
        pg.draw.rect(surf, HEADER, (0, 0, w, hh))
        pg.draw.line(surf, RULE, (0, hh - 1), (w, hh - 1))
        cy = hh / 2
        items = [f"t = {float(scene.get('time', 0.0)):.2f} s"]
        angle = scene.get("angle_deg")
        if angle is not None and math.isfinite(angle):
            items.append(f"swing {signed(angle)}\u00b0")
        amp = scene.get("swing_deg")
        if amp is not None and math.isfinite(amp):
            items.append(f"amplitude {amp:.2f}\u00b0")
        x = 10 * k
        for item in items:
            x += self._text(surf, item, (x, cy)) + 18 * k
        label = scene.get("label")
        if label:
            self._label_pill(surf, str(label), w - 8 * k, cy, w - 8 * k - x)

    def _label_pill(self, surf: Any, label: str, right: float, cy: float, room: float) -> None:
        pg = self.pygame
        k = self._k
        font = self.label_font
        pad = 8 * k
        text = label
        while text and font.size(text)[0] + 2 * pad > room and len(text) > 1:
            text = text[:-2] + "\u2026"
        if not text or font.size(text)[0] + 2 * pad > room:
            return
        tw, th = font.size(text)
        rect = pg.Rect(0, 0, round(tw + 2 * pad), round(th + 6 * k))
        rect.midright = (round(right), round(cy))
        pg.draw.rect(surf, LABEL_BG, rect, border_radius=round(rect.height / 2))
        self._text(surf, text, rect.center, LABEL_FG, font, "centre")

    # ---------------------------------------------------------------- planar
    def _fit_planar(self, scene: dict[str, Any]) -> tuple[float, float]:
        """Fit the side view; return the rail's and the floor's pixel rows."""
        w, h = self.size
        k = self._k
        start, target = (float(v) for v in scene["travel"])
        depth = max(float(scene["max_length"]), 1e-6)
        key = (start, target, depth, tuple(scene["rail"]))
        if self._new_fit(scene, key) or not self._extent:
            self._extent = [min(start, target), max(start, target)]
        xs = [float(scene["suspension"][0]), *(float(p[0]) for p in scene["links"])]
        rail_y = self._header_h + 36 * k
        floor_y = h - 34 * k
        s_v = (floor_y - 25 * k - rail_y) / depth
        for _ in range(2):
            lo, hi = self._extent
            margin = 0.5 * depth + 0.1 * (hi - lo) + 0.05
            s_h = (w - 24 * k) / (hi - lo + 2 * margin)
            scale = max(min(s_v, s_h), 1e-9)
            self._view = _View(scale, w / 2 - 0.5 * (lo + hi) * scale, rail_y)
            # zoom out only when the crane leaves the view (30 px inside its edges)
            inset = 30 * k / scale
            left = -self._view.ox / scale + inset
            right = (w - self._view.ox) / scale - inset
            if left <= min(xs) and max(xs) <= right:
                break
            self._extent = [min(lo, *xs), max(hi, *xs)]
        return rail_y, floor_y

    def _draw_planar(self, surf: Any, scene: dict[str, Any]) -> None:
        pg = self.pygame
        k = self._k
        w, h = self.size
        rail_y, floor_y = self._fit_planar(scene)
        view = self._view
        girder_h = 20 * k
        chord = max(2, round(4 * k))
        rail_lo, rail_hi = (view(float(x), 0.0)[0] for x in scene["rail"])
        gl, gr = max(rail_lo, -20.0), min(rail_hi, w + 20.0)

        # floor and the gantry's legs at the rail ends
        pg.draw.rect(surf, GROUND, (0, round(floor_y), w, h - round(floor_y)))
        pg.draw.line(surf, GROUND_EDGE, (0, round(floor_y)), (w, round(floor_y)), 2)
        for x, side in ((rail_lo, 1.0), (rail_hi, -1.0)):
            if -40 < x < w + 40:
                top = rail_y + girder_h
                foot = 10 * k
                leg = [
                    (x - side * 2 * k, top),
                    (x + side * 8 * k, top),
                    (x + side * 3 * k + side * foot, floor_y),
                    (x - side * 5 * k - side * foot, floor_y),
                ]
                self._polygon(surf, STRUCT, leg, STRUCT_EDGE)

        # target: a dashed plumb line and a marker on the floor
        tx = view(float(scene["target"]), 0.0)[0]
        plumb = _blend(TARGET, BACKGROUND, 0.5)  # light: the cable may hang in front of it
        self._dashed(surf, plumb, (tx, rail_y + girder_h + 4 * k), (tx, floor_y - 2 * k), 1)
        tri = 7 * k
        self._polygon(
            surf,
            TARGET,
            [(tx, floor_y - 1), (tx - tri, floor_y + 1.6 * tri), (tx + tri, floor_y + 1.6 * tri)],
        )
        self._text(
            surf, "target", (tx + tri + 4 * k, floor_y + 0.9 * tri), TARGET_TEXT, self.small_font
        )

        self._trace(surf, view, scene.get("trace", ()))

        # the pendulum: cable (behind the girder), hook block, slings, payload
        sx = float(scene["suspension"][0])
        s = view(sx, 0.0)
        links = [view(float(x), float(y)) for x, y in scene["links"]]
        half = 15 * k
        hook_h, hook_w = 10 * k, 14 * k
        sling = 9 * k
        p = links[-1]
        anchor = links[-2] if len(links) > 1 else s
        ux, uy = p[0] - anchor[0], p[1] - anchor[1]
        n = math.hypot(ux, uy) or 1.0
        ux, uy = ux / n, uy / n
        if len(links) > 1:
            hook = links[0]
            hx, hy = hook[0] - s[0], hook[1] - s[1]
            hn = math.hypot(hx, hy) or 1.0
            hook_dir = (hx / hn, hy / hn)
        else:
            back = half + sling + hook_h / 2
            hook = (p[0] - ux * back, p[1] - uy * back)
            hook_dir = (ux, uy)
        cable_end = (hook[0] - hook_dir[0] * hook_h / 2, hook[1] - hook_dir[1] * hook_h / 2)
        self._segment(surf, CABLE, s, cable_end, 2.0 * k)

        # girder: chords, Warren lattice, end stops
        if gl < gr:
            pg.draw.rect(surf, STRUCT, (round(gl), round(rail_y), round(gr - gl), chord))
            bottom = rail_y + girder_h - chord
            pg.draw.rect(surf, STRUCT, (round(gl), round(bottom), round(gr - gl), chord))
            bay = girder_h
            x0 = rail_lo + math.floor((gl - rail_lo) / bay) * bay
            pts = []
            i = 0
            while x0 + i * bay / 2 <= gr + bay:
                x = x0 + i * bay / 2
                pts.append((x, rail_y + chord / 2 if i % 2 == 0 else bottom + chord / 2))
                i += 1
            surf.set_clip(pg.Rect(round(gl), round(rail_y), round(gr - gl), round(girder_h)))
            for a, b in itertools.pairwise(pts):
                self._segment(surf, STRUCT_EDGE, a, b, 1.6 * k)
            surf.set_clip(None)
            pg.draw.line(surf, STRUCT_EDGE, (gl, round(rail_y)), (gr, round(rail_y)))
            pg.draw.line(
                surf, STRUCT_EDGE, (gl, round(bottom + chord)), (gr, round(bottom + chord))
            )
            for x in (rail_lo, rail_hi):
                if -20 < x < w + 20:
                    stop = pg.Rect(0, 0, round(5 * k), round(9 * k))
                    stop.midbottom = (round(x), round(rail_y))
                    pg.draw.rect(surf, STRUCT_EDGE, stop)

        # trolley on its wheels
        wheel = 5 * k
        body_w, body_h = 46 * k, 15 * k
        body = pg.Rect(0, 0, round(body_w), round(body_h))
        body.midbottom = (round(s[0]), round(rail_y - 2 * wheel + 2 * k))
        pg.draw.rect(surf, TROLLEY, body, border_radius=round(3 * k))
        pg.draw.rect(surf, TROLLEY_EDGE, body, 1, border_radius=round(3 * k))
        drum = pg.Rect(0, 0, round(18 * k), round(7 * k))
        drum.midbottom = (body.centerx, body.top + 1)
        pg.draw.rect(surf, TROLLEY_EDGE, drum, border_radius=round(2 * k))
        for dx in (-14 * k, 14 * k):
            c = (s[0] + dx, rail_y - wheel)
            self._disc(surf, WHEEL, c, wheel)
            self._disc(surf, (170, 172, 178), c, 1.8 * k)

        # rigging (double pendulum) or slings, hook block, payload
        if len(links) > 1:
            hook_bottom = (hook[0] + hook_dir[0] * hook_h / 2, hook[1] + hook_dir[1] * hook_h / 2)
            rig_end = (p[0] - ux * (half + sling), p[1] - uy * (half + sling))
            self._segment(surf, CABLE, hook_bottom, rig_end, 1.6 * k)
            sling_top = rig_end
        else:
            sling_top = (hook[0] + hook_dir[0] * hook_h / 2, hook[1] + hook_dir[1] * hook_h / 2)
        vx, vy = -uy, ux
        for side in (-1.0, 1.0):
            corner = (
                p[0] - ux * half + side * vx * 0.8 * half,
                p[1] - uy * half + side * vy * 0.8 * half,
            )
            self._segment(surf, CABLE, sling_top, corner, 1.2 * k)
        self._box(surf, hook, hook_dir, hook_w / 2, hook_h / 2, HOOK, HOOK_EDGE)
        self._box(surf, p, (ux, uy), half, half, PAYLOAD, PAYLOAD_EDGE)
        band = [(p[0] + vx * t * half * 0.98, p[1] + vy * t * half * 0.98) for t in (-1.0, 1.0)]
        self._segment(surf, PAYLOAD_EDGE, band[0], band[1], 1.0)

        self._scale_bar(surf, 12 * k, (floor_y + h) / 2, view.scale, 0.25 * w)

    # ----------------------------------------------------------------- tower
    def _fit_tower(self, scene: dict[str, Any], rect: Any) -> _View:
        """Fit the top view to the move: the base's track and the jib at its start and target."""
        jib = float(scene["jib_length"])
        cj = 0.32 * jib
        bs = [float(v) for v in scene["base_start"]]
        bt = [float(v) for v in scene["base_target"]]
        slews = [float(v) for v in scene["slew_range"]]
        key = (tuple(bs), tuple(bt), tuple(slews), jib)

        def crane(base: Sequence[float], psi: float) -> list[tuple[float, float]]:
            c, s_ = math.cos(psi), math.sin(psi)
            bx, by = base
            return [(bx, by), (bx + jib * c, by + jib * s_), (bx - cj * c, by - cj * s_)]

        if self._new_fit(scene, key) or not self._extent:
            pts = [p for base in (bs, bt) for psi in slews for p in crane(base, psi)]
            xs, ys = [p[0] for p in pts], [p[1] for p in pts]
            self._extent = [min(xs), max(xs), min(ys), max(ys)]
        now = crane([float(v) for v in scene["base"]], float(scene["slew"]))
        now.append(tuple(float(v) for v in scene["payload"]))  # type: ignore[arg-type]
        margin = 0.15 * jib
        for _ in range(2):
            x0, x1, y0, y1 = self._extent
            half = 0.5 * max(x1 - x0, y1 - y0) + margin
            cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
            inside = all(
                abs(x - cx) <= half - 0.5 * margin and abs(y - cy) <= half - 0.5 * margin
                for x, y in now
            )
            if inside:
                break
            # zoom out only when the crane leaves the view
            self._extent = [
                min(x0, *(p[0] for p in now)),
                max(x1, *(p[0] for p in now)),
                min(y0, *(p[1] for p in now)),
                max(y1, *(p[1] for p in now)),
            ]
        scale = rect.width / (2 * half)
        return _View(scale, rect.centerx - cx * scale, rect.centery + cy * scale)

    def _draw_tower(self, surf: Any, scene: dict[str, Any]) -> None:
        pg = self.pygame
        k = self._k
        w, h = self.size
        pad = round(6 * k)
        top = self._header_h + pad
        side = min(h - top - pad, round(0.62 * w))
        view_rect = pg.Rect(pad, top, side, side)
        view = self._fit_tower(scene, view_rect)
        self._view = view
        surf.set_clip(view_rect)
        self._draw_top_view(surf, scene, view, view_rect)
        surf.set_clip(None)
        pg.draw.rect(surf, RULE, view_rect, 1)
        self._text(
            surf, "top view", (view_rect.x + 6 * k, view_rect.y + 10 * k), MUTED, self.small_font
        )
        self._scale_bar(
            surf, view_rect.x + 8 * k, view_rect.bottom - 12 * k, view.scale, 0.3 * side
        )

        x0 = view_rect.right + pad
        col_w = w - x0 - pad
        if col_w < 40:
            return
        elev_h = round(0.6 * side)
        elev = pg.Rect(x0, top, col_w, elev_h)
        end = pg.Rect(x0, top + elev_h + pad, col_w, side - elev_h - pad)
        offset = [float(v) for v in scene["offset"]]
        psi = float(scene["slew"])
        c, s_ = math.cos(psi), math.sin(psi)
        radial_off = offset[0] * c + offset[1] * s_
        tangential_off = -offset[0] * s_ + offset[1] * c
        drop = -offset[2]
        self._draw_elevation(surf, scene, elev, radial_off, drop)
        self._draw_end_view(surf, scene, end, tangential_off, drop)

    def _draw_top_view(self, surf: Any, scene: dict[str, Any], view: _View, rect: Any) -> None:
        pg = self.pygame
        k = self._k
        pg.draw.rect(surf, PANEL, rect)
        # a 1-2-5 metre grid
        step = nice_length(60 * k / view.scale) if view.scale > 0 else 1.0
        wx0 = (rect.left - view.ox) / view.scale
        wx1 = (rect.right - view.ox) / view.scale
        wy0 = (view.oy - rect.bottom) / view.scale
        wy1 = (view.oy - rect.top) / view.scale
        for i in range(math.floor(wx0 / step), math.ceil(wx1 / step) + 1):
            x = view(i * step, 0.0)[0]
            pg.draw.line(surf, GRID, (round(x), rect.top), (round(x), rect.bottom))
        for j in range(math.floor(wy0 / step), math.ceil(wy1 / step) + 1):
            y = view(0.0, j * step)[1]
            pg.draw.line(surf, GRID, (rect.left, round(y)), (rect.right, round(y)))
        # workspace boundary
        lo, hi = (float(v) for v in scene["workspace"])
        corners = [view(lo, lo), view(hi, lo), view(hi, hi), view(lo, hi)]
        for a, b in zip(corners, corners[1:] + corners[:1], strict=True):
            self._dashed(surf, STEEL, a, b, 1, 8 * k)

        jib = float(scene["jib_length"])
        bs = [float(v) for v in scene["base_start"]]
        bt = [float(v) for v in scene["base_target"]]
        bx, by = (float(v) for v in scene["base"])
        psi = float(scene["slew"])
        c, s_ = math.cos(psi), math.sin(psi)
        base_size = 0.26 * jib
        # the base's track, along its move
        dx, dy = bt[0] - bs[0], bt[1] - bs[1]
        dist = math.hypot(dx, dy)
        tx, ty = (dx / dist, dy / dist) if dist > 1e-9 else (-s_, c)
        nx, ny = -ty, tx
        ext = 0.9 * base_size
        a0 = (bs[0] - tx * ext, bs[1] - ty * ext)
        a1 = (bt[0] + tx * ext, bt[1] + ty * ext)
        gauge = 0.38 * base_size
        length = math.hypot(a1[0] - a0[0], a1[1] - a0[1])
        n_sleepers = max(2, int(length / (0.12 * base_size)))
        for i in range(n_sleepers + 1):
            f = i / n_sleepers
            mx, my = a0[0] + (a1[0] - a0[0]) * f, a0[1] + (a1[1] - a0[1]) * f
            self._segment(
                surf,
                SLEEPER,
                view(mx - nx * gauge * 1.35, my - ny * gauge * 1.35),
                view(mx + nx * gauge * 1.35, my + ny * gauge * 1.35),
                2.0 * k,
            )
        for sgn in (-1.0, 1.0):
            self._segment(
                surf,
                STEEL,
                view(a0[0] + sgn * nx * gauge, a0[1] + sgn * ny * gauge),
                view(a1[0] + sgn * nx * gauge, a1[1] + sgn * ny * gauge),
                1.6 * k,
            )
        self._trace(surf, view, scene.get("trace", ()))
        # target of the suspension point
        tgt = view(*(float(v) for v in scene["target"]))
        r_t = 7 * k
        pg.draw.circle(
            surf, TARGET, (round(tgt[0]), round(tgt[1])), round(r_t), max(1, round(2 * k))
        )
        for ddx, ddy in ((1, 0), (0, 1)):
            pg.draw.line(
                surf,
                TARGET,
                (round(tgt[0] - ddx * 1.7 * r_t), round(tgt[1] - ddy * 1.7 * r_t)),
                (round(tgt[0] + ddx * 1.7 * r_t), round(tgt[1] + ddy * 1.7 * r_t)),
                max(1, round(k)),
            )
        # the base (carriage with four bogies)
        hb = 0.5 * base_size

        def corner(u: float, v: float) -> tuple[float, float]:
            return view(bx + tx * u + nx * v, by + ty * u + ny * v)

        self._polygon(
            surf,
            (160, 164, 172),
            [corner(-hb, -hb), corner(hb, -hb), corner(hb, hb), corner(-hb, hb)],
            HOOK_EDGE,
        )
        for u in (-0.7 * hb, 0.7 * hb):
            for v in (-gauge, gauge):
                q = 0.18 * hb
                self._polygon(
                    surf,
                    WHEEL,
                    [
                        corner(u - 2 * q, v - q),
                        corner(u + 2 * q, v - q),
                        corner(u + 2 * q, v + q),
                        corner(u - 2 * q, v + q),
                    ],
                )
        # counter-jib with its counterweight, jib, mast
        width = max(0.055 * jib, 4 * k / view.scale)

        def along(r: float, off: float) -> tuple[float, float]:
            return view(bx + c * r - s_ * off, by + s_ * r + c * off)

        cj = 0.32 * jib
        self._polygon(
            surf,
            STRUCT,
            [
                along(0, -width / 2),
                along(-cj, -width / 2),
                along(-cj, width / 2),
                along(0, width / 2),
            ],
            STRUCT_EDGE,
        )
        cw = 0.07 * jib
        self._polygon(
            surf,
            COUNTERWEIGHT,
            [
                along(-cj, -2 * width),
                along(-cj + cw, -2 * width),
                along(-cj + cw, 2 * width),
                along(-cj, 2 * width),
            ],
            HOOK_EDGE,
        )
        self._polygon(
            surf,
            STRUCT,
            [
                along(0, -width / 2),
                along(jib, -width / 2),
                along(jib, width / 2),
                along(0, width / 2),
            ],
            STRUCT_EDGE,
        )
        bays = max(2, round(jib / (1.6 * width)))
        zig = [along(jib * i / bays, (width / 2) * (1 if i % 2 else -1)) for i in range(bays + 1)]
        pg.draw.aalines(surf, STRUCT_EDGE, False, zig)
        m = 0.6 * width * 1.6
        mast = [along(-m, -m), along(m, -m), along(m, m), along(-m, m)]
        self._polygon(surf, STRUCT, mast, STRUCT_EDGE)
        pg.draw.aaline(surf, STRUCT_EDGE, mast[0], mast[2])
        pg.draw.aaline(surf, STRUCT_EDGE, mast[1], mast[3])
        # trolley, cable, payload
        r = float(scene["radius"])
        tl = 0.06 * jib
        self._polygon(
            surf,
            TROLLEY,
            [
                along(r - tl, -width),
                along(r + tl, -width),
                along(r + tl, width),
                along(r - tl, width),
            ],
            TROLLEY_EDGE,
        )
        sp = view(*(float(v) for v in scene["suspension"]))
        pp = view(*(float(v) for v in scene["payload"]))
        self._segment(surf, CABLE, sp, pp, 1.4 * k)
        half = max(0.05 * jib * view.scale, 5 * k)
        self._box(surf, pp, (s_, c), half, half, PAYLOAD, PAYLOAD_EDGE)

    def _panel(self, surf: Any, rect: Any, title: str, value: str) -> Any:
        """Draw a side panel's frame and its label band; return the drawing area."""
        pg = self.pygame
        k = self._k
        pg.draw.rect(surf, PANEL, rect)
        pg.draw.rect(surf, RULE, rect, 1)
        band = round(20 * k)
        cy = rect.y + band / 2 + 1
        tw = self._text(surf, title, (rect.x + 6 * k, cy), MUTED, self.small_font)
        self._text(surf, value, (rect.x + 12 * k + tw, cy), TEXT, self.small_font)
        return pg.Rect(rect.x + 1, rect.y + band, rect.width - 2, rect.height - band - 1)

    def _draw_elevation(
        self, surf: Any, scene: dict[str, Any], rect: Any, radial_off: float, drop: float
    ) -> None:
        """Side elevation in the jib's vertical plane: the radial swing."""
        pg = self.pygame
        k = self._k
        radial = math.degrees(float(scene["radial"]))
        area = self._panel(surf, rect, "side", f"radial {signed(radial)}\u00b0")
        jib = float(scene["jib_length"])
        max_len = float(scene["max_length"])
        mast_h = 1.04 * max_len + 0.22 * jib
        apex = 0.24 * jib
        cj = 0.32 * jib
        base_h = 0.07 * jib
        left, right = -cj - 0.08 * jib, jib + 0.12 * jib
        top, bottom = mast_h + apex + 0.04 * jib, -base_h - 0.04 * jib
        scale = min(area.width / (right - left), area.height / (top - bottom))
        ox = area.centerx - 0.5 * (left + right) * scale
        oy = area.centery + 0.5 * (top + bottom) * scale
        v = _View(scale, ox, oy)
        surf.set_clip(area)
        ground = v(0.0, -base_h)[1]
        pg.draw.rect(surf, GROUND, (area.x, round(ground), area.width, area.bottom - round(ground)))
        pg.draw.line(surf, GROUND_EDGE, (area.x, round(ground)), (area.right, round(ground)))
        # base on the track
        bw = 0.26 * jib
        self._polygon(
            surf,
            (160, 164, 172),
            [v(-bw / 2, 0), v(bw / 2, 0), v(bw / 2, -0.6 * base_h), v(-bw / 2, -0.6 * base_h)],
            HOOK_EDGE,
        )
        for x in (-0.32 * bw, 0.32 * bw):
            self._disc(surf, WHEEL, v(x, -0.75 * base_h), max(1.5, 0.25 * base_h * scale))
        # mast (lattice), apex, pendants
        mw = 0.045 * jib
        lx, rx = v(-mw, 0)[0], v(mw, 0)[0]
        y0, y1 = v(0, 0)[1], v(0, mast_h)[1]
        pg.draw.aaline(surf, STRUCT_EDGE, (lx, y0), (lx, y1))
        pg.draw.aaline(surf, STRUCT_EDGE, (rx, y0), (rx, y1))
        bays = max(3, round(mast_h / (2.2 * mw)))
        zig = [((lx if i % 2 else rx), y0 + (y1 - y0) * i / bays) for i in range(bays + 1)]
        pg.draw.aalines(surf, STRUCT_EDGE, False, zig)
        tip = v(0.0, mast_h + apex)
        self._segment(surf, STRUCT_EDGE, v(-mw, mast_h), tip, 1.4 * k)
        self._segment(surf, STRUCT_EDGE, v(mw, mast_h), tip, 1.4 * k)
        pg.draw.aaline(surf, STEEL, tip, v(0.7 * jib, mast_h))
        pg.draw.aaline(surf, STEEL, tip, v(-cj, mast_h))
        # jib and counter-jib, counterweight, cab
        jh = 0.05 * jib
        self._polygon(
            surf,
            STRUCT,
            [v(-cj, mast_h), v(jib, mast_h), v(jib, mast_h - jh), v(-cj, mast_h - jh)],
            STRUCT_EDGE,
        )
        cw = 0.08 * jib
        self._polygon(
            surf,
            COUNTERWEIGHT,
            [
                v(-cj, mast_h - jh),
                v(-cj + cw, mast_h - jh),
                v(-cj + cw, mast_h - 3.2 * jh),
                v(-cj, mast_h - 3.2 * jh),
            ],
            HOOK_EDGE,
        )
        self._polygon(
            surf,
            (210, 215, 222),
            [
                v(mw, mast_h - jh),
                v(mw + 0.07 * jib, mast_h - jh),
                v(mw + 0.07 * jib, mast_h - 2.4 * jh),
                v(mw, mast_h - 2.4 * jh),
            ],
            HOOK_EDGE,
        )
        # trolley, cable, hook, payload
        r = float(scene["radius"])
        tl = 0.055 * jib
        self._polygon(
            surf,
            TROLLEY,
            [
                v(r - tl, mast_h - jh),
                v(r + tl, mast_h - jh),
                v(r + tl, mast_h - 1.8 * jh),
                v(r - tl, mast_h - 1.8 * jh),
            ],
            TROLLEY_EDGE,
        )
        susp = v(r, mast_h - 1.8 * jh)
        self._dashed(surf, RULE, susp, (susp[0], ground), 1, 5 * k)
        payload = v(r + radial_off, mast_h - 1.8 * jh - drop)
        self._hanging(surf, susp, payload, 0.05 * jib * scale)
        surf.set_clip(None)

    def _draw_end_view(
        self, surf: Any, scene: dict[str, Any], rect: Any, tangential_off: float, drop: float
    ) -> None:
        """View along the jib: the tangential swing."""
        k = self._k
        tangential = math.degrees(float(scene["tangential"]))
        area = self._panel(surf, rect, "end", f"tangential {signed(tangential)}\u00b0")
        max_len = float(scene["max_length"])
        pad = 8 * k
        scale = (area.height - 2 * pad - 14 * k) / max(max_len, 1e-6)
        v = _View(scale, area.centerx, area.y + pad + 8 * k)
        self.pygame.draw.rect(
            surf,
            STRUCT,
            (round(area.centerx - 9 * k), round(area.y + pad), round(18 * k), round(8 * k)),
        )
        self.pygame.draw.rect(
            surf,
            STRUCT_EDGE,
            (round(area.centerx - 9 * k), round(area.y + pad), round(18 * k), round(8 * k)),
            1,
        )
        susp = v(0.0, 0.0)
        surf.set_clip(area)
        self._dashed(surf, RULE, susp, (susp[0], area.bottom), 1, 5 * k)
        payload = v(tangential_off, -drop)
        self._hanging(surf, susp, payload, 6 * k)
        surf.set_clip(None)

    def _hanging(
        self, surf: Any, susp: Sequence[float], payload: Sequence[float], half: float
    ) -> None:
        """Cable from ``susp`` to a hook block just above the payload box centred at ``payload``."""
        k = self._k
        half = max(half, 4 * k)
        ux, uy = payload[0] - susp[0], payload[1] - susp[1]
        n = math.hypot(ux, uy) or 1.0
        ux, uy = ux / n, uy / n
        hook_h = 0.8 * half
        hook = (
            payload[0] - ux * (1.6 * half + hook_h / 2),
            payload[1] - uy * (1.6 * half + hook_h / 2),
        )
        self._segment(surf, CABLE, susp, hook, 1.4 * k)
        self._segment(surf, CABLE, hook, (payload[0] - ux * half, payload[1] - uy * half), 1.0 * k)
        self._box(surf, hook, (ux, uy), 0.55 * half, hook_h / 2, HOOK, HOOK_EDGE)
        self._box(surf, payload, (ux, uy), half, half, PAYLOAD, PAYLOAD_EDGE)

    def close(self) -> None:
        """Close the window (if one was opened)."""
        if self.window is not None:
            self.pygame.display.quit()
            self.window = None
