"""The docs' env pages: every env card has the sections its page needs, and the page the spaces.

``docs/_scripts/gen_env_pages.py`` writes one page per registered env from its
env card (the class docstring); these tests hold it to the cards and to the
real envs, so a card that loses a section or a page that misstates a space
fails here before the docs build does.
"""

from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path

import gymnasium as gym
import pytest

import crane_envs  # noqa: F401  (registers the ids)

_SCRIPT = Path(__file__).resolve().parents[1] / "docs" / "_scripts" / "gen_env_pages.py"


def _load_generator():
    spec = importlib.util.spec_from_file_location("gen_env_pages", _SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["gen_env_pages"] = module
    spec.loader.exec_module(module)
    return module


gen = _load_generator()

# The registered ids (DESIGN's public API) and the GIF names of the docs layout.
EXPECTED = {
    "crane_envs/PlanarCrane-v0": "planar_crane",
    "crane_envs/TowerCrane-v0": "tower_crane",
    "crane_envs/TwoMassSpringDamper-v0": "two_mass_spring_damper",
    "crane_envs/BeamSpringMass-v0": "beam_spring_mass",
    "crane_envs/ShaperDesign-v0": "shaper_design",
}
# The env card's headings (STYLE: the same headings in every env).
CARD_SECTIONS = [
    "Description",
    "Action Space",
    "Observation Space",
    "Rewards",
    "Starting State",
    "Episode End",
    "Arguments",
    "Version History",
]


def test_every_registered_env_gets_a_page_named_as_its_gif() -> None:
    assert set(gen.env_ids()) == set(EXPECTED)
    assert {env_id: gen.slug(env_id) for env_id in gen.env_ids()} == EXPECTED
    assert list(gen.SECTIONS) == CARD_SECTIONS


@pytest.mark.parametrize("env_id", sorted(EXPECTED))
def test_card_has_every_section_the_page_needs(env_id: str) -> None:
    env = gym.make(env_id)
    doc = type(env.unwrapped).__doc__ or ""
    env.close()
    headings = re.findall(r"^\s*##\s+(.+?)\s*$", doc, flags=re.MULTILINE)
    assert [h for h in headings if h in CARD_SECTIONS] == CARD_SECTIONS
    card = gen.parse_card(doc)
    assert card.missing() == []
    assert card.summary == doc.strip().splitlines()[0].strip()
    assert ">>> import gymnasium as gym" in card.example


@pytest.mark.parametrize("env_id", sorted(EXPECTED))
def test_page_states_the_real_env_spaces(env_id: str) -> None:
    page = gen.env_page(env_id)
    env = gym.make(env_id)
    try:
        action, observation = env.action_space, env.observation_space
        names = getattr(env.unwrapped, "observation_names", ())
    finally:
        env.close()
    assert isinstance(action, gym.spaces.Box)
    assert isinstance(observation, gym.spaces.Box)
    row = {m.group(1): m.group(2) for m in re.finditer(r"^\| ([^|]+?) \| (.+?) \|$", page, re.M)}
    assert str(action.shape) in row["Action Space"]
    assert str(action.dtype) in row["Action Space"]
    assert str(observation.shape) in row["Observation Space"]
    assert f'gym.make("{env_id}")' in page
    assert f"../_static/envs/{EXPECTED[env_id]}.gif" in page
    # one row per observation entry, in order
    entries = re.findall(r"^\| (\d+) \| `([^`]+)` \|", page, flags=re.MULTILINE)
    assert [name for _, name in entries] == list(names)
    assert len(entries) == observation.shape[0]
    for heading in ["Action Space", "Observation Space", "Rewards", "Arguments", "Version History"]:
        assert f"\n## {heading}\n" in page


def test_a_card_without_a_section_is_refused_by_name() -> None:
    doc = """Summary line.

    ## Description

    Something.

    ## Action Space

    ``Box(-1, 1)``.
    """
    card = gen.parse_card(doc)
    assert card.summary == "Summary line."
    assert card.missing() == CARD_SECTIONS[2:]


def test_rst_becomes_myst() -> None:
    text = (
        'See :mod:`crane_envs.metrics` and ``info["x"]``, :math:`\\omega` rad/s.\n'
        "\n"
        ".. math::\n"
        "\n"
        "    r = -w_s A^2\n"
    )
    assert gen.rst_to_myst(text).splitlines() == [
        'See {mod}`crane_envs.metrics` and `info["x"]`, {math}`\\omega` rad/s.',
        "",
        "```{math}",
        "r = -w_s A^2",
        "```",
    ]
