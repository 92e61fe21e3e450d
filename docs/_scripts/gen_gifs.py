"""Record the env GIFs of the docs: an unshaped and a shaped move side by side, looping.

Run ``python docs/_scripts/gen_gifs.py [--out docs/_static/envs] [--only SLUG ...]``
from the repository root. For every registered env it runs one move twice
from the same reset, once per policy, renders both with ``render_mode="rgb_array"``
(the policy's name on each frame through ``env.unwrapped.render_label``) and
writes ``<out>/<slug>.gif`` (the slug of ``gen_env_pages.py``):

* ``planar_crane``: PlanarCrane-v0, unshaped vs ZVD, a 1.5 m move.
* ``tower_crane``: TowerCrane-v0, the base move alone vs MI-ZV (the jib
  slews to cancel the swing the base excites), the paper's 1 m move across
  the jib.
* ``two_mass_spring_damper``: TwoMassSpringDamper-v0, ``u1``'s
  bang-coast-bang force alone vs MI-ZV on ``u2`` (the paper's Fig. 7).
* ``beam_spring_mass``: BeamSpringMass-v0, the base's velocity pulse alone vs
  the scaled MI-ZV rotation of the beam (the paper's Fig. 9).
* ``shaper_design``: ShaperDesign-v0 has no render modes; its episode, for the
  planar crane's mode, designs an impulse sequence (the shipped
  ``agents/models/shaper-design-ppo`` agent, or a ZV shaper where the agent
  cannot be loaded), shown applied on the planar crane beside the unshaped
  move, with the sequence drawn in a corner.

The moves are those of the paper reproduction (:mod:`baselines.reproduction`)
and the policies those of :mod:`baselines.policies`; this script lives in
``docs/_scripts`` because ``crane_envs`` must not import ``baselines``.
Frames are subsampled to 25 frames/s of simulated time and share one
palette; each file is printed with its size and frame count.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from PIL import Image, ImageDraw, ImageFont

import crane_envs  # noqa: F401  (registers the ids)
from baselines import policies as P
from baselines.reproduction.episodes import (
    BEAM_DISTANCE,
    BEAM_ID,
    TOWER_DISTANCE,
    TWO_MASS_DISTANCE,
    TWO_MASS_ID,
)
from baselines.shapers import Shaper, zv

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_OUT = ROOT / "docs" / "_static" / "envs"
PLANAR_ID = "crane_envs/PlanarCrane-v0"
TOWER_ID = "crane_envs/TowerCrane-v0"
GIF_FPS = 25.0
"""Frames per second of simulated time kept in a GIF."""
HOLD_S = 1.2
"""How long the last frame stays before the GIF loops (s)."""


@dataclass
class Run:
    """One half of a GIF: an env, the policy that drives it and its label."""

    env: Any
    policy: Any
    label: str


@dataclass
class Clip:
    """What one GIF shows: two runs of one move."""

    slug: str
    runs: tuple[Run, Run]
    options: dict[str, Any]
    stack: bool = False  # one above the other (wide frames) instead of side by side
    scale: float = 0.75  # of each half's frame
    inset: Callable[[Image.Image], None] | None = None  # drawn on the second half
    colours: int = 255  # of the GIF's palette (fewer: a smaller file)


def _make(env_id: str, duration: float, **kwargs: Any) -> Any:
    return gym.make(env_id, render_mode="rgb_array", episode_duration=duration, **kwargs)


def planar_clip() -> Clip:
    """PlanarCrane-v0: unshaped vs ZVD, a 1.5 m move."""
    a, b = (_make(PLANAR_ID, 8.0) for _ in range(2))
    runs = (Run(a, P.unshaped_policy(a), "unshaped"), Run(b, P.make_policy("zvd", b), "ZVD"))
    return Clip("planar_crane", runs, {"distance": 1.5})


def tower_clip() -> Clip:
    """TowerCrane-v0: the base's move across the jib alone vs MI-ZV (the jib compensates)."""
    kwargs = {"cable_length": 1.245, "trolley_radius": 0.8, "actuated": ("slew",)}
    a, b = (_make(TOWER_ID, 9.0, **kwargs) for _ in range(2))
    runs = (
        Run(a, P.unshaped_policy(a), "base alone"),
        Run(b, P.mi_zv_policy(b, ("base_x", "base_y"), "slew"), "MI-ZV"),
    )
    options = {"base_distance": TOWER_DISTANCE, "base_direction": 0.5 * math.pi}
    return Clip("tower_crane", runs, options, colours=160)


def two_mass_clip() -> Clip:
    """TwoMassSpringDamper-v0: u1's bang-coast-bang force alone vs MI-ZV on u2 (Fig. 7)."""
    a, b = (_make(TWO_MASS_ID, 5.0) for _ in range(2))  # actuated=("u2",)
    runs = (
        Run(a, P.unshaped_policy(a), "unshaped"),
        Run(b, P.mi_zv_policy(b, "u1", "u2"), "MI-ZV"),
    )
    return Clip(
        "two_mass_spring_damper", runs, {"distance": TWO_MASS_DISTANCE}, stack=True, scale=1.0
    )


def beam_clip() -> Clip:
    """BeamSpringMass-v0: the base's pulse alone vs the scaled MI-ZV beam rotation (Fig. 9)."""
    a, b = (_make(BEAM_ID, 4.0, ideal_drive=True) for _ in range(2))  # actuated=("theta",)
    runs = (
        Run(a, P.unshaped_policy(a), "unshaped"),
        Run(b, P.mi_zv_policy(b, "x1", "theta"), "MI-ZV"),
    )
    return Clip("beam_spring_mass", runs, {"distance": BEAM_DISTANCE}, stack=True, scale=1.0)


def designed_shaper(omega: float) -> tuple[Shaper, str]:
    """Return the shaper a ShaperDesign-v0 episode designs for ``omega`` (rad/s), and its name.

    The shipped agent's design (``agents.shaper_design.design_shaper``); a ZV
    shaper where the agent cannot be loaded (the train extra missing, say).
    """
    try:
        from agents.shaper_design import DEFAULT_MODEL, design_shaper
        from agents.train import load_agent

        return design_shaper(load_agent(DEFAULT_MODEL), omega), "learned shaper (PPO)"
    except (ImportError, OSError, ValueError, RuntimeError) as exc:  # no train extra, no files
        print(f"shaper_design: the shipped agent is not available ({exc}); using ZV")
        return zv(omega), "ZV shaper"


def shaper_design_clip() -> Clip:
    """ShaperDesign-v0's design for the planar crane's mode, on the crane, vs unshaped."""
    a, b = (_make(PLANAR_ID, 8.0) for _ in range(2))
    model = b.unwrapped.modal_model()
    omega = float(model.frequencies[0])
    shaper, name = designed_shaper(omega)
    shaped = P.ShapedCommandPolicy(b, {"trolley": {"trolley": shaper}}, name, shapers=shaper)
    runs = (Run(a, P.unshaped_policy(a), "unshaped"), Run(b, shaped, name))

    def inset(img: Image.Image) -> None:
        """Draw the impulse sequence top right (beyond the target): amplitude against time."""
        w = img.size[0]
        box = (w - 100, 74, w - 8, 156)
        draw = ImageDraw.Draw(img)
        font = ImageFont.load_default(size=11)
        draw.rectangle(box, fill=(255, 255, 255), outline=(200, 204, 212))
        t_end = max(float(shaper.times[-1]), 1e-9)
        x0, x1 = box[0] + 12, box[2] - 12
        base = box[3] - 9
        top = box[1] + 38
        draw.line((x0 - 4, base, x1 + 4, base), fill=(120, 124, 132))
        peak = float(max(shaper.amplitudes))
        for amp, t in zip(shaper.amplitudes, shaper.times, strict=True):
            x = x0 + (x1 - x0) * float(t) / t_end
            y = base - (base - top) * float(amp) / peak
            draw.line((x, base, x, y), fill=(40, 96, 168), width=2)
            draw.ellipse((x - 2.5, y - 2.5, x + 2.5, y + 2.5), fill=(40, 96, 168))
        label = f"{len(shaper.amplitudes)} impulses\nover {t_end:.2f} s"
        draw.multiline_text((box[0] + 6, box[1] + 3), label, fill=(30, 32, 38), font=font)

    return Clip("shaper_design", runs, {"distance": 1.5}, inset=inset)


CLIPS: dict[str, Callable[[], Clip]] = {
    "planar_crane": planar_clip,
    "tower_crane": tower_clip,
    "two_mass_spring_damper": two_mass_clip,
    "beam_spring_mass": beam_clip,
    "shaper_design": shaper_design_clip,
}


def record(run: Run, options: dict[str, Any], seed: int = 0) -> list[np.ndarray]:
    """Run one episode of ``run.policy`` and return every rendered frame (reset's first)."""
    env, policy = run.env, run.policy
    env.unwrapped.render_label = run.label
    policy.reset()
    obs, _ = env.reset(seed=seed, options=options)
    frames = [env.render()]
    start = np.ones(1, dtype=bool)
    while True:
        action, _ = policy.predict(obs, None, start, deterministic=True)
        start = np.zeros(1, dtype=bool)
        obs, _, terminated, truncated, info = env.step(action)
        frames.append(env.render())
        if terminated or truncated:
            break
    if info.get("termination_reason") is not None:
        raise RuntimeError(f"{run.label}: the episode ended early ({info['termination_reason']})")
    env.close()
    return frames


def compose(clip: Clip, left: np.ndarray, right: np.ndarray) -> Image.Image:
    """Put two frames side by side (or one above the other), 4 px apart."""
    a, b = Image.fromarray(left), Image.fromarray(right)
    if clip.scale != 1.0:
        size = (round(a.width * clip.scale), round(a.height * clip.scale))
        a, b = a.resize(size, Image.Resampling.LANCZOS), b.resize(size, Image.Resampling.LANCZOS)
    if clip.inset is not None:
        clip.inset(b)
    gap = 4
    if clip.stack:
        out = Image.new("RGB", (a.width, 2 * a.height + gap), (200, 204, 212))
        out.paste(a, (0, 0))
        out.paste(b, (0, a.height + gap))
    else:
        out = Image.new("RGB", (2 * a.width + gap, a.height), (200, 204, 212))
        out.paste(a, (0, 0))
        out.paste(b, (a.width + gap, 0))
    return out


def write_gif(clip: Clip, out: Path) -> Path:
    """Record ``clip`` and write ``out/<slug>.gif``; return the path."""
    halves = [record(run, clip.options) for run in clip.runs]
    n = min(len(h) for h in halves)
    dt = float(clip.runs[0].env.unwrapped.control_dt)
    stride = max(1, round(1.0 / (GIF_FPS * dt)))
    frames = [compose(clip, halves[0][i], halves[1][i]) for i in range(0, n, stride)]
    step_ms = round(1000 * stride * dt)
    durations = [step_ms] * (len(frames) - 1) + [round(1000 * HOLD_S)]
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{clip.slug}.gif"
    save_gif(frames, durations, path, clip.colours)
    size = path.stat().st_size
    w, h = frames[0].size
    shown = path.relative_to(Path.cwd()) if path.is_relative_to(Path.cwd()) else path
    print(f"wrote {shown}: {size / 1e6:.2f} MB, {len(frames)} frames, {w}x{h}, {step_ms} ms/frame")
    return path


def save_gif(
    frames: Sequence[Image.Image], durations: Sequence[int], path: Path, colours: int = 255
) -> None:
    """Write ``frames`` as a looping GIF that stores only the pixels each frame changes.

    Every frame is mapped, without dithering, onto one palette of ``colours``
    (at most 255) taken from the first, middle and last frames; in each frame
    after the first the pixels equal to the previous frame's get the next,
    transparent index, so the frame is drawn over the previous one (disposal 1) and long
    transparent runs compress to almost nothing.
    """
    if not 2 <= colours <= 255:
        raise ValueError(f"colours must be in [2, 255], got {colours!r}")
    sample = Image.new("RGB", (frames[0].width, frames[0].height * 3))
    for j, i in enumerate((0, len(frames) // 2, len(frames) - 1)):
        sample.paste(frames[i], (0, j * frames[0].height))
    palette = sample.quantize(colors=colours, method=Image.Quantize.MEDIANCUT)
    indices = [np.asarray(f.quantize(palette=palette, dither=Image.Dither.NONE)) for f in frames]
    rgb = palette.getpalette() or []
    rgb = rgb[: 3 * colours] + [0] * (3 * colours - len(rgb[: 3 * colours])) + [255, 0, 255]
    images = []
    for i, idx in enumerate(indices):
        delta = idx.copy()
        if i:
            delta[idx == indices[i - 1]] = colours  # unchanged: transparent
        im = Image.fromarray(delta.astype(np.uint8))
        im.putpalette(rgb)
        images.append(im)
    images[0].save(
        path,
        save_all=True,
        append_images=images[1:],
        duration=list(durations),
        loop=0,
        disposal=1,
        transparency=colours,
        optimize=False,
    )


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output folder")
    parser.add_argument("--only", nargs="+", choices=sorted(CLIPS), help="write only these GIFs")
    args = parser.parse_args(argv)
    for slug in args.only or list(CLIPS):
        write_gif(CLIPS[slug](), args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
