"""Write one docs page per registered env from its env card (the class docstring).

Like Gymnasium's ``docs/_scripts/gen_mds.py``: every id registered under the
``crane_envs/`` namespace gets ``docs/envs/<slug>.md`` with its title, the GIF
of an unshaped and a shaped move (``docs/_static/envs/<slug>.gif``), a table of
the spaces read from the instantiated env, the ``gym.make`` line, then the
card's sections converted from the docstring's mix of markdown and reST to
MyST markdown. ``docs/conf.py`` runs :func:`write_pages` at every build; run
this file by hand to look at the pages (``python docs/_scripts/gen_env_pages.py``).
"""

from __future__ import annotations

import inspect
import re
import sys
from dataclasses import dataclass
from pathlib import Path

import gymnasium as gym
import numpy as np

import crane_envs  # noqa: F401  (registers the ids)

__all__ = [
    "SECTIONS",
    "EnvCard",
    "card_to_markdown",
    "env_ids",
    "env_page",
    "parse_card",
    "rst_to_myst",
    "slug",
    "write_pages",
]

DOCS = Path(__file__).resolve().parents[1]
NAMESPACE = "crane_envs"

#: The env card's sections, in the order of the page; every card must have each.
SECTIONS = (
    "Description",
    "Action Space",
    "Observation Space",
    "Rewards",
    "Starting State",
    "Episode End",
    "Arguments",
    "Version History",
)


@dataclass(frozen=True)
class EnvCard:
    """An env card split into its parts.

    Attributes
    ----------
    summary : str
        The docstring's first line.
    sections : dict of str to str
        Each ``## Heading`` section's body (dedented reST/markdown), by heading.
    example : str
        The numpydoc ``Examples`` section's doctest (empty if there is none).
    """

    summary: str
    sections: dict[str, str]
    example: str

    def missing(self) -> list[str]:
        """Return the sections of :data:`SECTIONS` the card lacks (or leaves empty)."""
        return [name for name in SECTIONS if not self.sections.get(name, "").strip()]


def env_ids() -> list[str]:
    """Return the ids registered under the ``crane_envs/`` namespace, in registration order."""
    return [env_id for env_id in gym.registry if env_id.startswith(NAMESPACE + "/")]


def slug(env_id: str) -> str:
    """Return the page and GIF name of an env id.

    ``crane_envs/PlanarCrane-v0`` -> ``planar_crane``.
    """
    name = env_id.split("/", 1)[1].rsplit("-v", 1)[0]
    return re.sub(r"(?<!^)(?=[A-Z])", "_", name).lower()


def parse_card(doc: str) -> EnvCard:
    """Split an env card into its summary, ``## Heading`` sections and example.

    Parameters
    ----------
    doc : str
        The class docstring (raw: indentation is removed here).

    Returns
    -------
    EnvCard
    """
    text = inspect.cleandoc(doc)
    summary, _, body = text.partition("\n")
    example = ""
    match = re.search(r"^Examples\n-+\n", body, flags=re.MULTILINE)
    if match:
        body, example = body[: match.start()], body[match.end() :]
    sections: dict[str, str] = {}
    current: str | None = None
    lines: list[str] = []
    for line in body.splitlines():
        heading = re.match(r"^##\s+(.+?)\s*$", line)
        if heading:
            if current is not None:
                sections[current] = "\n".join(lines).strip("\n")
            current, lines = heading.group(1), []
        elif current is not None:
            lines.append(line)
    if current is not None:
        sections[current] = "\n".join(lines).strip("\n")
    return EnvCard(summary.strip(), sections, example.strip("\n"))


_ROLE = re.compile(r":(?:py:)?([a-z]+):`([^`]+)`")
_LITERAL = re.compile(r"``(.+?)``")


def rst_to_myst(text: str) -> str:
    """Convert the reST of an env card's section to MyST markdown.

    Roles (``:mod:`x```) become MyST roles (``{mod}`x```), double-backquoted
    literals single-backquoted ones and ``.. math::`` blocks ``{math}`` fences;
    the markdown the cards use already (tables, lists, emphasis) is kept.

    Parameters
    ----------
    text : str
        Dedented section text.

    Returns
    -------
    str
    """
    out: list[str] = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        directive = re.match(r"^(\s*)\.\. math::\s*$", line)
        if directive:
            indent = len(directive.group(1))
            block: list[str] = []
            i += 1
            while i < len(lines) and (
                not lines[i].strip() or len(lines[i]) - len(lines[i].lstrip()) > indent
            ):
                block.append(lines[i])
                i += 1
            body = inspect.cleandoc("\n".join(block))
            out += [" " * indent + "```{math}", body, " " * indent + "```"]
            continue
        out.append(_inline(line))
        i += 1
    return "\n".join(out)


def _inline(line: str) -> str:
    """Convert one line's inline reST (roles, literals) to MyST."""
    pieces: list[str] = []
    pos = 0
    for m in _ROLE.finditer(line):
        pieces.append(_LITERAL.sub(r"`\1`", line[pos : m.start()]))
        pieces.append(f"{{{m.group(1)}}}`{m.group(2)}`")
        pos = m.end()
    pieces.append(_LITERAL.sub(r"`\1`", line[pos:]))
    return "".join(pieces)


def card_to_markdown(card: EnvCard) -> str:
    """Return the card's sections (in :data:`SECTIONS` order) and example as MyST markdown."""
    parts: list[str] = []
    for name in SECTIONS:
        parts += [f"## {name}", "", rst_to_myst(card.sections[name]), ""]
    if card.example:
        parts += ["## Example", "", "```pycon", card.example, "```", ""]
    return "\n".join(parts)


def _space(space: gym.Space) -> str:
    """Return a space as Gymnasium's docs show it (its repr, bounds abbreviated when equal)."""
    if isinstance(space, gym.spaces.Box):
        low, high = np.unique(space.low), np.unique(space.high)
        if low.size == 1 and high.size == 1:
            return f"Box({low[0]}, {high[0]}, {space.shape}, {space.dtype})"
    return repr(space)


def env_page(env_id: str) -> str:
    """Return the MyST page of one env (see the module notes).

    Parameters
    ----------
    env_id : str
        A registered id (``crane_envs/PlanarCrane-v0``).

    Returns
    -------
    str

    Raises
    ------
    ValueError
        If the env card lacks one of :data:`SECTIONS` (named in the message).
    """
    spec = gym.spec(env_id)
    env = gym.make(env_id)
    try:
        unwrapped = env.unwrapped
        cls = type(unwrapped)
        card = parse_card(cls.__doc__ or "")
        missing = card.missing()
        if missing:
            raise ValueError(
                f"the env card of {env_id} ({cls.__module__}.{cls.__qualname__}) lacks the "
                f"sections {missing}; every card has {list(SECTIONS)}"
            )
        name = slug(env_id)
        title = name.replace("_", " ").capitalize()
        short = env_id.split("/", 1)[1]
        rows = [
            ("Action Space", f"`{_space(env.action_space)}`"),
            ("Observation Space", f"`{_space(env.observation_space)}`"),
            ("import", f'`gym.make("{env_id}")`'),
            ("class", f"{{class}}`{cls.__module__}.{cls.__qualname__}`"),
        ]
        if spec.vector_entry_point:
            module, _, attr = str(spec.vector_entry_point).partition(":")
            rows.append(("vector env", f'{{class}}`{module}.{attr}` (`gym.make_vec("{env_id}")`)'))
        inputs = getattr(unwrapped, "input_names", None)
        if inputs:
            rows.append(("inputs", ", ".join(f"`{n}`" for n in inputs)))
            rows.append(("actuated (default)", ", ".join(f"`{n}`" for n in unwrapped.actuated)))
        modal = getattr(unwrapped, "modal_model", None)
        if modal is not None:
            hz = ", ".join(f"{f:.4g}" for f in np.asarray(modal().frequencies) / (2 * np.pi))
            rows.append(("modes (default)", f"{hz} Hz"))
        obs_names = getattr(unwrapped, "observation_names", ())
        lines = [
            f"# {title}",
            "",
            f"`{env_id}`: {_inline(card.summary)}",
            "",
            f"```{{image}} ../_static/envs/{name}.gif",
            f":alt: {short}: an unshaped and a shaped move, recorded together",
            ":class: env-gif",
            ":width: 100%",
            "```",
            "",
            f"An unshaped and a shaped move of the default `{short}`, each panel labelled "
            "with its policy (`docs/_static/envs/" + name + ".gif`, recorded by "
            "`docs/_scripts/gen_gifs.py`).",
            "",
            "| | |",
            "|---|---|",
            *(f"| {k} | {v} |" for k, v in rows),
            "",
            "```python",
            "import gymnasium as gym",
            "import crane_envs  # registers the ids",
            "",
            f'env = gym.make("{env_id}")',
            "```",
            "",
        ]
        if obs_names:
            low = np.broadcast_to(env.observation_space.low, env.observation_space.shape)
            high = np.broadcast_to(env.observation_space.high, env.observation_space.shape)
            lines += [
                "The observation of the default configuration, entry by entry "
                "(`env.unwrapped.observation_names`):",
                "",
                "| index | name | low | high |",
                "|---|---|---|---|",
                *(
                    f"| {i} | `{n}` | {lo:g} | {hi:g} |"
                    for i, (n, lo, hi) in enumerate(zip(obs_names, low, high, strict=True))
                ),
                "",
            ]
        lines.append(card_to_markdown(card))
        return "\n".join(lines)
    finally:
        env.close()


def _index(ids: list[str]) -> str:
    """Return the envs index page: a table of every env and a toctree of their pages."""
    lines = [
        "# Environments",
        "",
        "Every page is generated at each docs build from the env's card, the class "
        "docstring, by `docs/_scripts/gen_env_pages.py`; the spaces come from the "
        "instantiated env.",
        "",
        "| env | id | what it is |",
        "|---|---|---|",
    ]
    for env_id in ids:
        cls = type(gym.make(env_id).unwrapped)
        summary = parse_card(cls.__doc__ or "").summary
        lines.append(
            f"| [{slug(env_id).replace('_', ' ').capitalize()}]({slug(env_id)}.md) "
            f"| `{env_id}` | {_inline(summary)} |"
        )
    lines += ["", "```{toctree}", ":hidden:", "", *(slug(i) for i in ids), "```", ""]
    return "\n".join(lines)


def write_pages(out: Path | str = DOCS / "envs") -> list[Path]:
    """Write every env's page and the index into ``out``; rewrite only what changed.

    Returns
    -------
    list of Path
        The pages (index first).
    """
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    ids = env_ids()
    pages = {"index": _index(ids), **{slug(i): env_page(i) for i in ids}}
    written = []
    for name, text in pages.items():
        path = folder / f"{name}.md"
        # an unchanged page keeps its mtime, so Sphinx does not re-read it
        if not path.exists() or path.read_text(encoding="utf-8") != text:
            path.write_text(text, encoding="utf-8")
        written.append(path)
    for stale in set(folder.glob("*.md")) - set(written):
        stale.unlink()
    return written


if __name__ == "__main__":
    for p in write_pages(sys.argv[1] if len(sys.argv) > 1 else DOCS / "envs"):
        print(p)
