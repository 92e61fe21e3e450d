"""What the envs of the paper's two spring models share: the base env and its renderer.

:class:`SpringEnv` is the base of ``TwoMassSpringDamper-v0``
(:mod:`crane_envs.envs.two_mass`) and ``BeamSpringMass-v0``
(:mod:`crane_envs.envs.beam`), on :class:`crane_envs.envs.base.CraneEnv`
(template step, raw reference, metrics) with the pymunk models of
:mod:`crane_envs.physics.two_mass` and :mod:`crane_envs.physics.beam`. Their
swing is a length: the amplitude of the vibration in metres. The renderer is
numpy only (:class:`crane_envs.rendering.Canvas`, no pygame): the bodies on
their track, a zigzag spring, the force inputs as arrows, ghosts of the
bodies at their targets and a scale bar, labelled in a built-in bitmap font.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any, ClassVar, Protocol

import gymnasium as gym
import numpy as np

from crane_envs.checks import reset_option
from crane_envs.envs.base import CraneEnv, DrivenEnvArgs
from crane_envs.physics.spring import SpringConfig
from crane_envs.rendering import (
    BACKGROUND,
    GROUND,
    GROUND_EDGE,
    HEADER,
    LABEL_BG,
    LABEL_FG,
    PAYLOAD,
    RULE,
    SCALE,
    TARGET,
    TARGET_TEXT,
    TEXT,
    TROLLEY_EDGE,
    WHEEL,
    Canvas,
    Colour,
    nice_length,
    signed,
)

__all__ = ["SPRING_LIMIT", "SpringEnv"]

SPRING_LIMIT = 0.9
"""Fraction of the rest length the spring may be compressed or stretched by."""


class _SpringModel(Protocol):
    """What :class:`SpringEnv` uses of a spring model."""

    @property
    def deflection(self) -> tuple[float, float]:
        """Spring deflection (m) and its rate (m/s)."""

    def vibration_amplitude(self) -> float:
        """Return the swing the env reports, m."""

    def set_commands(self, commands: Sequence[float]) -> None:
        """Hold the commands over the next substeps."""

    def step(self, n_substeps: int) -> None:
        """Advance ``n_substeps`` physics substeps."""


_HEADER_H = 24
_WIDTH = 600
_MARGIN = 60.0
"""Pixels left and right of the fitted range (m) of a spring scene."""
_M1: Colour = (52, 101, 164)
"""Fill of the first mass (and the beam's base): tests locate it by this colour."""
_M2: Colour = (74, 128, 190)
"""Fill of the second mass (the beam's mass): tests locate it by this colour."""
_SPRING: Colour = (60, 60, 66)
_BEAM: Colour = (236, 184, 38)
_BEAM_EDGE: Colour = (140, 100, 16)


def _dashed_frame(c: Canvas, x0: float, y0: float, x1: float, y1: float, colour: Colour) -> None:
    """Draw a dashed rectangle outline (the ghost of a body at its target)."""
    for a, b in (
        ((x0, y0), (x1, y0)),
        ((x1, y0), (x1, y1)),
        ((x1, y1), (x0, y1)),
        ((x0, y1), (x0, y0)),
    ):
        n = max(1, int(math.hypot(b[0] - a[0], b[1] - a[1]) / 4))
        for i in range(0, n, 2):
            f0, f1 = i / n, min((i + 1) / n, 1.0)
            c.line(
                (a[0] + (b[0] - a[0]) * f0, a[1] + (b[1] - a[1]) * f0),
                (a[0] + (b[0] - a[0]) * f1, a[1] + (b[1] - a[1]) * f1),
                colour,
                1.5,
            )


def _spring(c: Canvas, xa: float, xb: float, y: float, coils: int = 8, amp: float = 6.0) -> None:
    """Draw a zigzag spring between columns ``xa`` and ``xb`` on row ``y`` (straight ends)."""
    lead = 0.12 * (xb - xa)
    pts = [(xa, y), (xa + lead, y)]
    n = 2 * coils
    for i in range(1, n):
        pts.append((xa + lead + (xb - xa - 2 * lead) * i / n, y + (amp if i % 2 else -amp)))
    pts += [(xb - lead, y), (xb, y)]
    c.polyline(pts, _SPRING, 1.6)


def _damper(c: Canvas, xa: float, xb: float, y: float) -> None:
    """Draw a dashpot between columns ``xa`` and ``xb`` on row ``y``."""
    mid = 0.5 * (xa + xb)
    span = abs(xb - xa)
    cyl = min(0.3 * span, 26.0)
    c.line((xa, y), (mid - 0.1 * cyl, y), _SPRING, 1.6)
    c.line((mid - 0.1 * cyl, y - 5), (mid - 0.1 * cyl, y + 5), _SPRING, 2.0)
    c.line((mid - 0.5 * cyl, y - 7), (mid + 0.5 * cyl, y - 7), _SPRING, 1.4)
    c.line((mid - 0.5 * cyl, y + 7), (mid + 0.5 * cyl, y + 7), _SPRING, 1.4)
    c.line((mid + 0.5 * cyl, y - 7), (mid + 0.5 * cyl, y + 7), _SPRING, 1.4)
    c.line((mid + 0.5 * cyl, y), (xb, y), _SPRING, 1.6)


def _arrow(c: Canvas, x: float, y: float, length: float, colour: Colour) -> None:
    """Draw a horizontal arrow from ``x`` of signed ``length`` (pixels) on row ``y``."""
    if abs(length) < 2.0:
        return
    tip = x + length
    head = math.copysign(min(7.0, abs(length)), length)
    c.line((x, y), (tip, y), colour, 2.4)
    c.line((tip, y), (tip - head, y - 4.5), colour, 2.0)
    c.line((tip, y), (tip - head, y + 4.5), colour, 2.0)


def _header(c: Canvas, scene: Mapping[str, Any]) -> None:
    c.rect(0, 0, c.width, _HEADER_H, HEADER)
    c.rect(0, _HEADER_H - 1, c.width, _HEADER_H, RULE)
    text = (
        f"t = {float(scene['time']):.2f} s   deflection {1000 * float(scene['deflection']):+.1f} mm"
    )
    used = c.text(8, 4, text, TEXT)
    label = scene.get("label")
    if label:
        room = c.width - used - 30
        label = str(label)
        while label and Canvas.text_size(label)[0] + 16 > room:
            label = label[:-1]
        if label:
            w, _ = Canvas.text_size(label)
            x1 = c.width - 6
            x0 = x1 - w - 16
            c.rect(x0 + 3, 2, x1 - 3, _HEADER_H - 3, LABEL_BG)
            c.rect(x0, 5, x1, _HEADER_H - 6, LABEL_BG)
            c.disc((x0 + 5, 6.5), 3.5, LABEL_BG)
            c.disc((x1 - 6, 6.5), 3.5, LABEL_BG)
            c.disc((x0 + 5, _HEADER_H - 7.5), 3.5, LABEL_BG)
            c.disc((x1 - 6, _HEADER_H - 7.5), 3.5, LABEL_BG)
            c.text(x0 + 8, 4, label, LABEL_FG)


def _footer(c: Canvas, scene: Mapping[str, Any], ground: int, scale: float) -> None:
    """Draw the ground band: a scale bar (left) and the vibration amplitude (right)."""
    c.rect(0, ground, c.width, c.height, GROUND)
    c.rect(0, ground, c.width, ground + 2, GROUND_EDGE)
    y = (ground + c.height) / 2
    length = nice_length(0.22 * c.width / scale)
    n = round(length * scale)
    c.rect(10, y - 3, 10 + n, y + 3, SCALE)
    c.rect(10 + n // 2, y - 2, 10 + n - 1, y + 2, (255, 255, 255))
    c.text(16 + n, y - 8, f"{length:g} m", TEXT)
    amp = f"amplitude {1000 * float(scene['swing']):.1f} mm"
    c.text(c.width - 8, y - 8, amp, TEXT, anchor="right")


def _draw(scene: Mapping[str, Any], width: int = _WIDTH, height: int = 200) -> np.ndarray:
    """Draw a spring-model scene (numpy only) and return the (H, W, 3) uint8 image.

    The bodies' horizontal positions are to scale (the scale bar); heights
    are schematic. The view fits ``scene["extent"]`` (m) with a margin.
    """
    c = Canvas(width, height, BACKGROUND)
    lo, hi = (float(v) for v in scene["extent"])
    margin = _MARGIN
    scale = (width - 2 * margin) / max(hi - lo, 1e-6)

    def px(x: float) -> float:
        return width / 2 + (x - 0.5 * (lo + hi)) * scale

    ground = height - 30
    if scene["kind"] == "two_mass":
        _draw_two_mass(c, scene, px, ground)
    else:
        _draw_beam(c, scene, px, ground)
    _footer(c, scene, ground, scale)
    _header(c, scene)
    return c.image


def _draw_two_mass(c: Canvas, scene: Mapping[str, Any], px: Any, ground: int) -> None:
    bw, bh = 44, 40
    top = ground - 8 - bh
    mid = top + bh / 2
    (x1, _), (x2, _) = scene["masses"]
    p1, p2 = px(x1), px(x2)
    for t in scene["targets"]:
        _dashed_frame(c, px(t) - bw / 2, top, px(t) + bw / 2, top + bh, TARGET)
    c.text(px(scene["targets"][-1]), top - 18, "target", TARGET_TEXT, anchor="centre")
    if scene["damper"]:
        _spring(c, p1 + bw / 2, p2 - bw / 2, mid - 8, amp=5.0)
        _damper(c, p1 + bw / 2, p2 - bw / 2, mid + 9)
        c.text((p1 + p2) / 2, mid - 30, "k, c", TEXT, anchor="centre")
    else:
        _spring(c, p1 + bw / 2, p2 - bw / 2, mid)
        c.text((p1 + p2) / 2, mid - 28, "k", TEXT, anchor="centre")
    for p, name, fill in ((p1, "M1", _M1), (p2, "M2", _M2)):
        c.rect(p - bw / 2, top, p + bw / 2, top + bh, fill)
        c.frame(p - bw / 2, top, p + bw / 2, top + bh, TROLLEY_EDGE)
        c.text(p, mid - 8, name, LABEL_FG, anchor="centre")
        for dx in (-bw / 4, bw / 4):
            c.disc((p + dx, ground - 4.5), 4.0, WHEEL)
    rows = {0: top - 8, 1: top - 8}
    for mass, fraction, name in scene["forces"]:
        p = p1 if mass == 0 else p2
        y = rows[mass]
        if abs(fraction) > 1e-3:
            _arrow(c, p, y, 40 * fraction, PAYLOAD)
            tip = p + 40 * fraction + math.copysign(6, fraction)
            c.text(tip, y - 7, name, PAYLOAD, anchor="left" if fraction > 0 else "right")
        rows[mass] = y - 18


def _draw_beam(c: Canvas, scene: Mapping[str, Any], px: Any, ground: int) -> None:
    cart_w, cart_h = 50, 18
    pivot_y = ground - 8 - cart_h
    tip_y = _HEADER_H + 46
    mass_w, mass_h = 40, 30
    xb, xe, x3 = (float(scene[k]) for k in ("base", "end", "mass"))
    pb, pe, p3 = px(xb), px(xe), px(x3)
    # the mass's frictionless track, at the beam tip's height, under its range
    track = tip_y + mass_h / 2
    tb, tm = scene["targets"]
    reach = [px(tm), p3, px(float(scene["mass_start"]))]
    c.rect(min(reach) - mass_w, track, max(reach) + mass_w, track + 2, GROUND_EDGE)
    _dashed_frame(c, px(tm) - mass_w / 2, tip_y - mass_h / 2, px(tm) + mass_w / 2, track, TARGET)
    _dashed_frame(c, px(tb) - cart_w / 2, pivot_y, px(tb) + cart_w / 2, pivot_y + cart_h, TARGET)
    c.text(px(tm), tip_y - mass_h / 2 - 18, "target", TARGET_TEXT, anchor="centre")
    # spring from the beam tip to the mass
    side = 1.0 if p3 >= pe else -1.0
    _spring(c, pe, p3 - side * mass_w / 2, tip_y, amp=5.0)
    c.text((pe + p3) / 2, tip_y - 24, "k", TEXT, anchor="centre")
    # the beam, rotating about the pivot on the translating base
    c.line((pb, pivot_y), (pe, tip_y), _BEAM_EDGE, 7.0)
    c.line((pb, pivot_y), (pe, tip_y), _BEAM, 4.0)
    c.disc((pe, tip_y), 4.0, _BEAM_EDGE)
    c.rect(pb - cart_w / 2, pivot_y, pb + cart_w / 2, pivot_y + cart_h, _M1)
    c.frame(pb - cart_w / 2, pivot_y, pb + cart_w / 2, pivot_y + cart_h, TROLLEY_EDGE)
    c.text(pb, pivot_y + 1, "x1", LABEL_FG, anchor="centre")
    for dx in (-cart_w / 3, cart_w / 3):
        c.disc((pb + dx, ground - 4.5), 4.0, WHEEL)
    c.disc((pb, pivot_y), 5.0, _BEAM_EDGE)
    c.disc((pb, pivot_y), 2.0, (255, 255, 255))
    theta = math.degrees(float(scene["theta"]))
    c.text(pb + 14, pivot_y - 22, f"\u03b8 {signed(theta, 1)}\u00b0", TEXT)
    c.rect(p3 - mass_w / 2, tip_y - mass_h / 2, p3 + mass_w / 2, track, _M2)
    c.frame(p3 - mass_w / 2, tip_y - mass_h / 2, p3 + mass_w / 2, track, TROLLEY_EDGE)
    c.text(p3, tip_y - 8, "m", LABEL_FG, anchor="centre")


class SpringEnv(CraneEnv):
    """Base of the spring-model envs: swing in metres, spring-limit ending, a numpy renderer.

    A subclass builds ``self.config`` (a spring configuration) and calls
    :meth:`_set_inputs` in its ``__init__``, builds its model in ``_build``
    (``self.model``, ``None`` before the first reset) and says what differs:
    ``_state_values``, ``_limit_reason`` (the ending other than the spring
    limit), ``_position_error``, ``modal_model`` and ``_scene``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 100}  # noqa: RUF012
    SWING_REWARD_SCALE = 1000.0  # the swing reward squares millimetres
    DEFAULTS: ClassVar[DrivenEnvArgs] = {
        "physics_dt": 0.001,
        "control_dt": 0.01,
        "episode_duration": 10.0,
        "settle_tolerance": 0.001,
        "reward_weights": None,
        "render_mode": None,
    }
    """The shared arguments of both spring envs (:class:`~crane_envs.envs.base.EnvArgs`)."""

    RESET_OPTIONS = frozenset(("distance", "deflection"))
    _view_extent: tuple[float, float] | None = None  # the rendered range (m), grown per episode

    config: SpringConfig
    model: _SpringModel | None
    move_distance: tuple[float, float]

    # ----------------------------------------------------------- subclass parts
    def _limit_reason(self) -> str | None:  # pragma: no cover - abstract
        raise NotImplementedError

    # ----------------------------------------------------------------- reset
    def _move_distance(
        self, options: Mapping[str, Any], limits: tuple[float, float], margin: float, name: str
    ) -> float:
        """Return the signed move distance (m): ``options["distance"]`` or one drawn.

        A given distance must keep ``margin`` (m) plus half of it within
        ``limits`` (the argument ``name``) on either side of the origin; a
        drawn one comes from ``move_distance`` with a random sign.
        """
        if "distance" in options:
            d = reset_option("distance", options["distance"], "m")
            lo, hi = limits
            reach = 0.5 * abs(d) + margin
            if not (lo < -reach and reach < hi):
                raise ValueError(f"options['distance'] must fit within {name}, got {d!r}")
            return d
        rng = self.np_random
        return float(rng.uniform(*self.move_distance)) * (1.0 if rng.random() < 0.5 else -1.0)

    # --------------------------------------------------------------- physics
    def _swing(self) -> float:
        assert self.model is not None
        return self.model.vibration_amplitude()

    def _termination_reason(self) -> str | None:
        assert self.model is not None
        if abs(self.model.deflection[0]) >= SPRING_LIMIT * self.config.rest_length:
            return "spring_limit"
        return self._limit_reason()

    def _step_info(self, info: dict[str, Any]) -> None:
        assert self.model is not None
        info["deflection"] = self.model.deflection[0]

    # ------------------------------------------------------------- rendering
    def _record_trace(self) -> None:
        """Keep nothing: the spring scenes draw no trace."""

    def render(self) -> np.ndarray | None:
        """Return a (200, 600, 3) uint8 image of the scene (``rgb_array``; numpy, no pygame).

        The header holds the time, the spring deflection and :attr:`render_label`; the
        ground band a scale bar and the vibration amplitude.
        """
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode= to make()")
            return None
        scene = self._render_scene()
        view = scene["extent"]
        if self._view_extent is not None and self._time > 0.0:
            view = self._view_extent
        # zoom out only when a body leaves the view (its margin is _MARGIN pixels)
        bodies = scene["bodies"]
        for _ in range(2):
            lo, hi = view
            slack = 0.5 * _MARGIN * max(hi - lo, 1e-6) / (_WIDTH - 2 * _MARGIN)
            if lo - slack <= min(bodies) and max(bodies) <= hi + slack:
                break
            view = (min(lo, *bodies), max(hi, *bodies))
        self._view_extent = view
        scene["extent"] = view
        return _draw(scene)

    def close(self) -> None:
        """Nothing to close (the renderer holds no window)."""
