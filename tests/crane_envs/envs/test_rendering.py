"""Rendering: frame rate, where things are drawn, labels, human mode, recorded video.

The positions are checked against the physics, not against the renderer's
own transform: the pixel position of the payload (found by its colour) must be
an affine function of its position in metres, the same for every frame of an
episode, with the target marker on the same line and the scale bar as long as
the 1-2-5 length it stands for. The shape checks (an image, the physics
unchanged by rendering, the missing-pygame error) are in test_envs.py.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import crane_envs  # noqa: F401
from crane_envs import rendering
from crane_envs.envs.beam import BeamSpringMassEnv
from crane_envs.envs.planar import PlanarCraneEnv
from crane_envs.envs.shaper_design import ShaperDesignEnv
from crane_envs.envs.spring import _M1, _M2
from crane_envs.envs.tower import TowerCraneEnv
from crane_envs.envs.two_mass import TwoMassSpringDamperEnv
from crane_envs.rendering import (
    LABEL_BG,
    PAYLOAD,
    RULE,
    SCALE,
    STRUCT,
    TARGET,
    TEXT,
    TROLLEY,
    Canvas,
    glyphs,
    nice_length,
)

PLANAR = "crane_envs/PlanarCrane-v0"
TOWER = "crane_envs/TowerCrane-v0"
TWO = "crane_envs/TwoMassSpringDamper-v0"
BEAM = "crane_envs/BeamSpringMass-v0"
CARDS = [PlanarCraneEnv, TowerCraneEnv, TwoMassSpringDamperEnv, BeamSpringMassEnv, ShaperDesignEnv]


@pytest.fixture
def pygame(monkeypatch):
    """Pygame with a dummy video driver (no window system needed), or skip."""
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    return pytest.importorskip("pygame")


def mask(img: np.ndarray, colour: tuple[int, int, int]) -> np.ndarray:
    return np.all(img == np.asarray(colour, dtype=np.uint8), axis=-1)


def centre(m: np.ndarray) -> tuple[float, float]:
    """Centre (column, row) of the bounding box of a boolean mask."""
    rows, cols = np.nonzero(m)
    assert cols.size, "colour not found in the frame"
    return 0.5 * (cols.min() + cols.max()), 0.5 * (rows.min() + rows.max())


def centroid(m: np.ndarray) -> tuple[float, float]:
    """Mean (column, row) of a boolean mask (a symmetric shape's centre, drawn rotated)."""
    rows, cols = np.nonzero(m)
    assert cols.size, "colour not found in the frame"
    return float(cols.mean()), float(rows.mean())


def affine_fit(x: list[float], y: list[float]) -> tuple[float, float, float]:
    """Slope, intercept and largest residual of a least-squares line y = a x + b."""
    a, b = np.polyfit(x, y, 1)
    return float(a), float(b), float(np.max(np.abs(np.polyval([a, b], x) - y)))


def header_rows(img: np.ndarray) -> int:
    """Height of the header: the row of its rule (a full row of the rule colour)."""
    full = np.nonzero(mask(img, RULE).all(axis=1))[0]
    assert full.size, "no header rule"
    return int(full[0])


# ------------------------------------------------------------------ metadata
@pytest.mark.parametrize(
    "env_id, kwargs, fps",
    [
        (PLANAR, {}, 50),
        (PLANAR, {"control_dt": 0.04}, 25),
        (PLANAR, {"control_dt": 0.03}, 1 / 0.03),
        (TOWER, {}, 50),
        (TOWER, {"physics_dt": 0.01, "control_dt": 0.1}, 10),
        (TWO, {}, 100),
        (BEAM, {"control_dt": 0.02}, 50),
    ],
)
def test_render_fps_is_the_control_rate(env_id, kwargs, fps):
    env = gym.make(env_id, render_mode="rgb_array", **kwargs)
    assert env.metadata["render_fps"] == pytest.approx(1.0 / env.unwrapped.control_dt)
    assert env.metadata["render_fps"] == pytest.approx(fps)
    if float(fps).is_integer():
        assert isinstance(env.metadata["render_fps"], int)
    # the class keeps the default rate: the instance has its own metadata
    cls = type(env.unwrapped)
    assert cls.metadata["render_fps"] == round(1.0 / cls.DEFAULTS["control_dt"])
    assert env.metadata["render_modes"] == cls.metadata["render_modes"]


@pytest.mark.parametrize("cls", CARDS)
def test_cards_say_the_env_truncates_itself_and_how_to_label_frames(cls):
    doc = cls.__doc__
    end = doc[doc.index("## Episode End") : doc.index("## Arguments")]
    assert "max_episode_steps" in end and "None" in end
    limit = "``episode_duration``" if cls is not ShaperDesignEnv else "one step"
    assert limit in end
    if cls is not ShaperDesignEnv:
        assert "render_label" in doc and 'metadata["render_fps"]' in doc


# ----------------------------------------------------------------- bitmap font
def test_bitmap_font_glyphs_are_distinct_and_drawn_as_defined():
    font = glyphs()
    assert all(g.shape == (8, 5) for g in font.values())
    printable = [chr(c) for c in range(32, 127) if chr(c) not in "\\^`{}@$"]
    assert set(printable) <= set(font)
    shapes = {g.tobytes(): ch for ch, g in font.items()}
    assert len(shapes) == len(font)  # no two characters look alike
    c = Canvas(20, 10, (255, 255, 255))
    width = c.text(1, 1, "A", (0, 0, 0), scale=1)
    assert width == 5
    drawn = np.all(c.image == 0, axis=-1)
    assert np.array_equal(drawn[1:9, 1:6], font["A"])
    assert drawn.sum() == font["A"].sum()
    c2 = Canvas(30, 20, (255, 255, 255))
    c2.text(0, 0, "\u2603", (0, 0, 0), scale=2)  # not in the font: drawn as "?"
    assert np.array_equal(
        np.all(c2.image == 0, axis=-1)[:16, :10], np.kron(font["?"], np.ones((2, 2), bool))
    )


def test_canvas_line_covers_its_pixels_and_fades_at_the_edges():
    c = Canvas(40, 20, (255, 255, 255))
    c.line((5, 10), (35, 10), (0, 0, 0), 2.0)  # rows 9-11 covered 1/2, 1, 1/2
    col = c.image[:, 20, 0].astype(int)
    assert col[10] == 0 and col[8] == 255 and col[12] == 255
    assert col[9] == col[11] == 128  # anti-aliased edges, half covered
    d = Canvas(40, 20, (255, 255, 255))
    d.disc((20, 10), 3.0, (0, 0, 0))
    assert d.image[10, 20, 0] == 0 and d.image[10, 25, 0] == 255 and d.image[10, 23, 0] < 255


@pytest.mark.parametrize(
    "limit, expected", [(0.3, 0.2), (1.0, 1.0), (7.0, 5.0), (0.099, 0.05), (250.0, 200.0)]
)
def test_nice_length(limit, expected):
    assert nice_length(limit) == pytest.approx(expected)


@pytest.mark.parametrize("bad", [0.0, -1.0, math.inf, math.nan])
def test_nice_length_rejects_bad_limits(bad):
    with pytest.raises(ValueError, match="limit"):
        nice_length(bad)


# ------------------------------------------------------------------ planar
def planar_swing_frames(pygame, **kwargs):
    """Frames and physics of a payload swinging under a trolley held still."""
    env = gym.make(PLANAR, render_mode="rgb_array", **kwargs).unwrapped
    env.reset(seed=0, options={"distance": 1.0, "swing": [0.3, 0.0]})
    frames, payload, trolley = [], [], []
    for _ in range(40):
        frames.append(env.render())
        payload.append(env.model.payload_position())
        trolley.append(env.model.suspension_x)
        env.step(np.zeros(1, np.float32))
    return env, frames, payload, trolley


def test_planar_payload_is_drawn_where_the_physics_puts_it(pygame):
    _, frames, payload, trolley = planar_swing_frames(pygame)
    assert max(trolley) == min(trolley)  # held still
    cols, rows = zip(*(centroid(mask(f, PAYLOAD)) for f in frames), strict=True)
    px, py = (list(v) for v in zip(*payload, strict=True))
    assert max(px) - min(px) > 0.4  # it swings over +-0.3 rad of a 1 m cable
    scale, offset, resid = affine_fit(px, list(cols))
    assert scale > 50 and resid <= 1.0  # pixels per metre, and a straight line
    # the same scale vertically (y up, rows down)
    vscale, _, vresid = affine_fit(py, list(rows))
    assert vscale == pytest.approx(-scale, rel=0.08) and vresid <= 1.0
    # the trolley above the suspension point, the target on the same line
    trolley_col = centre(mask(frames[0], TROLLEY))[0]
    assert trolley_col == pytest.approx(scale * trolley[0] + offset, abs=1.5)
    img = frames[0]
    marker = mask(img, TARGET)[int(0.8 * img.shape[0]) :]  # the marker on the floor
    target_col = centroid(marker)[0]
    assert target_col == pytest.approx(scale * 0.5 + offset, abs=1.0)  # target +distance/2
    # the scale bar is a 1-2-5 length at that scale
    bar = np.nonzero(mask(img, SCALE).any(axis=0))[0]
    metres = (bar.max() - bar.min() + 1) / scale
    assert metres == pytest.approx(nice_length(metres * 1.02), rel=0.02)
    # frames differ as the payload swings
    assert not np.array_equal(frames[0], frames[10])


def test_planar_scene_fills_the_frame(pygame):
    """The girder near the top, the payload low: at its longest cable, near the floor."""
    cases = [
        ({}, {}),
        ({"double_pendulum": True}, {}),
        ({"hoist": True, "actuated": ("trolley", "hoist")}, {"hoist_distance": 2.0}),
    ]
    for kwargs, options in cases:
        env = gym.make(PLANAR, render_mode="rgb_array", **kwargs).unwrapped
        env.reset(seed=0, options={"distance": 1.5, **options})
        while env.time < env.reference_duration + 0.5:  # to the end of the hoisting
            env.step(env.raw_reference_action())
        img = env.render()
        h = img.shape[0]
        struct_rows = np.nonzero(mask(img, STRUCT).any(axis=1))[0]
        payload_rows = np.nonzero(mask(img, PAYLOAD).any(axis=1))[0]
        assert struct_rows.min() < 0.25 * h
        assert payload_rows.max() > 0.6 * h, kwargs  # not squeezed into the top third
        assert header_rows(img) < struct_rows.min()  # nothing under the caption


def test_planar_view_is_fixed_within_a_move_and_follows_a_runaway_trolley(pygame):
    env = gym.make(PLANAR, render_mode="rgb_array").unwrapped
    env.reset(seed=0, options={"distance": 1.0})
    first = env.render()
    scale0 = env._renderer.scale
    for _ in range(5):
        env.step(np.zeros(1, np.float32))
        env.render()
    assert env._renderer.scale == scale0
    for _ in range(200):  # full speed past the target, towards the rail end
        _, _, terminated, truncated, _ = env.step(np.ones(1, np.float32))
        img = env.render()
        if terminated or truncated:
            break
    assert env._renderer.scale < scale0  # zoomed out to keep the crane in view
    assert mask(img, TROLLEY).any() and mask(img, PAYLOAD).any()
    assert not np.array_equal(first, img)


# ------------------------------------------------------------------- tower
def test_tower_payload_top_view_follows_the_physics(pygame):
    env = gym.make(TOWER, render_mode="rgb_array").unwrapped
    env.reset(seed=0, options={"base_distance": 1.0, "base_direction": 0.5 * math.pi})
    rows, ys = [], []
    for i in range(150):
        if i % 10 == 0:
            img = env.render()
            top_view = mask(img, PAYLOAD)[:, : img.shape[1] // 2]
            rows.append(centre(top_view)[1])
            ys.append(env.model.payload_position()[1])
        env.step(env.raw_reference_action())
    assert max(ys) - min(ys) > 0.3
    slope, _, resid = affine_fit(ys, rows)
    assert slope < -30 and resid <= 1.0  # y up is rows up, one scale


def test_tower_labels_are_on_the_first_frame(pygame):
    env = gym.make(TOWER, render_mode="rgb_array").unwrapped
    env.reset(seed=0)
    first = env.render()  # a new renderer
    again = env.render()  # the same state, drawn again
    assert np.array_equal(first, again)
    # "side radial ..." and "end tangential ..." in the right column, under the header
    head = header_rows(first)
    w = first.shape[1]
    text = mask(first, TEXT)[head:, int(0.65 * w) :]
    bands = np.nonzero(text.any(axis=1))[0]
    assert text.sum() > 100 and bands.size
    # two label bands: one per panel
    assert bands.max() - bands.min() > first.shape[0] / 3


def test_caption_does_not_overlap_the_tower_drawing(pygame):
    env = gym.make(TOWER, render_mode="rgb_array").unwrapped
    env.reset(seed=0)
    env.render_label = "MI-ZV"
    img = env.render()
    head = header_rows(img)
    for colour in (STRUCT, PAYLOAD, TARGET, rendering.PANEL, rendering.GRID):
        assert not mask(img[: head + 1], colour).any(), colour
    assert mask(img[:head], LABEL_BG).any()


def test_render_label_names_the_policy_in_the_header(pygame):
    env = gym.make(PLANAR, render_mode="rgb_array").unwrapped
    env.reset(seed=0)
    plain = env.render()
    env.render_label = "ZVD"
    labelled = env.render()
    head = header_rows(plain)
    assert not mask(plain, LABEL_BG).any()
    assert mask(labelled[:head], LABEL_BG).any()
    assert np.array_equal(plain[head:], labelled[head:])  # only the header changes


# ------------------------------------------------------------------- human
def test_human_shows_the_rgb_array_frames_without_pygame_init(pygame, monkeypatch):
    def forbidden() -> None:
        raise AssertionError("pygame.init() starts the audio too (ALSA errors when headless)")

    monkeypatch.setattr(pygame, "init", forbidden)
    human = gym.make(PLANAR, render_mode="human").unwrapped
    array = gym.make(PLANAR, render_mode="rgb_array").unwrapped
    human.render_label = array.render_label = "unshaped"
    for env in (human, array):
        env.reset(seed=1, options={"distance": 1.0})
    frame = array.render()
    for _ in range(3):
        a = human.raw_reference_action()
        human.step(a)  # renders itself in human mode
        array.step(a)
        frame = array.render()
    window = pygame.surfarray.array3d(pygame.display.get_surface()).transpose(1, 0, 2)
    assert np.array_equal(window, frame)
    assert pygame.mixer.get_init() is None
    human.close()
    assert not pygame.display.get_init()


def test_render_before_reset_says_so(pygame):
    env = PlanarCraneEnv(render_mode="rgb_array")
    with pytest.raises(RuntimeError, match="reset"):
        env.render()


# ------------------------------------------------------------- recorded video
def test_record_video_writes_every_frame_of_an_episode(pygame, tmp_path):
    pytest.importorskip("moviepy")
    from gymnasium.wrappers import RecordVideo
    from moviepy import VideoFileClip

    env = gym.make(PLANAR, render_mode="rgb_array", episode_duration=0.5)
    folder = tmp_path / "videos"
    env = RecordVideo(env, str(folder), episode_trigger=lambda i: i == 0, disable_logger=True)
    env.reset(seed=0, options={"distance": 1.0})
    first = env.unwrapped.render()
    steps = 0
    while True:
        *_, terminated, truncated, _ = env.step(env.unwrapped.raw_reference_action())
        steps += 1
        if terminated or truncated:
            break
    env.close()
    assert steps == 25  # 0.5 s of 20 ms steps: the env truncates itself
    (video,) = folder.glob("*.mp4")
    clip = VideoFileClip(str(video))
    try:
        decoded = list(clip.iter_frames())
        assert clip.fps == 50  # render_fps: plays in simulated time
    finally:
        clip.close()
    assert len(decoded) == steps + 1  # the reset's frame and one per step
    assert decoded[0].shape == first.shape
    # lossy, but the frame recorded is the one rendered
    assert np.abs(decoded[0].astype(int) - first.astype(int)).mean() < 4.0


# ------------------------------------------------------------ spring models
@pytest.mark.parametrize("env_id", [TWO, BEAM])
def test_spring_frames_have_labels_and_the_policy_name(env_id):
    env = gym.make(env_id, render_mode="rgb_array").unwrapped
    env.reset(seed=0)
    plain = env.render()
    env.render_label = "MI-ZV"
    labelled = env.render()
    head = header_rows(plain)
    assert mask(plain[:head], TEXT).sum() > 150  # time and deflection
    assert not mask(plain, LABEL_BG).any() and mask(labelled[:head], LABEL_BG).any()
    assert np.array_equal(plain[head:], labelled[head:])
    rows, cols = np.nonzero(mask(plain, _M1))
    on_body = np.all(plain[rows.min() : rows.max(), cols.min() : cols.max()] == 255, axis=-1)
    assert on_body.sum() > 20  # "M1" / "x1" written in white on the body
    # the scale bar is there, below the drawing
    assert np.nonzero(mask(plain, SCALE).any(axis=1))[0].min() > plain.shape[0] / 2


def test_two_mass_bodies_are_drawn_where_the_physics_puts_them():
    env = gym.make(TWO, render_mode="rgb_array").unwrapped
    env.reset(seed=0, options={"distance": 1.0, "deflection": [0.2, 0.0]})
    c1, c2, x1s, x2s = [], [], [], []
    frames = []
    for _ in range(50):
        img = env.render()
        frames.append(img)
        c1.append(centre(mask(img, _M1))[0])
        c2.append(centre(mask(img, _M2))[0])
        x1, x2 = env.model.positions
        x1s.append(x1)
        x2s.append(x2)
        env.step(np.zeros(1, np.float32))
    assert max(x2s) - min(x2s) > 0.1
    a1, b1, r1 = affine_fit(x1s, c1)
    a2, b2, r2 = affine_fit(x2s, c2)
    assert a1 > 50 and r1 <= 1.0 and r2 <= 1.0
    assert a2 == pytest.approx(a1, rel=0.02) and b2 == pytest.approx(b1, abs=1.5)
    bar = np.nonzero(mask(frames[0], SCALE).any(axis=0))[0]
    metres = (bar.max() - bar.min()) / a1
    assert metres == pytest.approx(nice_length(metres * 1.02), rel=0.03)
    assert not np.array_equal(frames[0], frames[20])


def test_beam_mass_is_drawn_where_the_physics_puts_it():
    env = gym.make(BEAM, render_mode="rgb_array").unwrapped
    env.reset(seed=0, options={"distance": 0.5, "deflection": [0.1, 0.0]})
    cols, xs = [], []
    for _ in range(40):
        img = env.render()
        cols.append(centre(mask(img, _M2))[0])
        xs.append(env.model.mass_position)
        env.step(np.zeros(1, np.float32))
    assert max(xs) - min(xs) > 0.1
    scale, _, resid = affine_fit(xs, cols)
    assert scale > 50 and resid <= 1.0
