"""Write the paper's claims table and figures page by running ``crane-shaping-reproduce``.

``docs/conf.py`` calls :func:`write_page` at every build: it runs
:func:`baselines.reproduction.reproduce` (the command's own function, about
10 s) into ``docs/results/paper/`` and writes ``index.md`` there from the
``claims.md`` the command writes and the figures it draws, so the page always
shows what the code measures now. The folder is git-ignored.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

from baselines.reproduction import reproduce

__all__ = ["write_page"]

DOCS = Path(__file__).resolve().parents[1]


def _caption(name: str) -> str:
    """Return a figure's caption from its file name.

    ``fig09_beam_scaling`` -> ``Fig. 9: beam scaling``.
    """
    match = re.match(r"fig(\d+)(?:_(\d+))?_(.+)", name)
    if not match:
        return name.replace("_", " ")
    first, second, rest = match.groups()
    figs = f"Figs. {int(first)}-{int(second)}" if second else f"Fig. {int(first)}"
    words = rest.replace("_", " ").replace("mi zvd", "MI-ZVD").replace("mi zv", "MI-ZV")
    return f"{figs}: {words.replace('um MI-ZV', 'UM MI-ZV')}"


def write_page(out: Path | str = DOCS / "results" / "paper") -> Path:
    """Run the reproduction into ``out`` and write its page, ``out/index.md``.

    Returns
    -------
    Path
        The page.
    """
    folder = Path(out)
    result = reproduce(folder, plots=True)
    claims = (folder / "claims.md").read_text(encoding="utf-8")
    title, _, body = claims.partition("\n")
    figures = [p for p in result.files if p.suffix == ".png"]
    lines = [
        title,
        "",
        "This page is written at every docs build by running the reproduction "
        "(`crane-shaping-reproduce`, the function `baselines.reproduction.reproduce`) "
        f"into `docs/results/paper/`: {len(result.claims)} claims, "
        f"{sum(c.holds for c in result.claims)} of them hold; it took "
        f"{result.timings['total']:.1f} s in the build that wrote this page. "
        "How the reproduction works: [Reproducing the paper](../../guide/reproduction.md); "
        "the paper: [References](../../references.md).",
        body,
        "",
        "## Figures",
        "",
    ]
    for fig in figures:
        lines += [f"### {_caption(fig.stem)}", "", f"![{_caption(fig.stem)}]({fig.name})", ""]
    page = folder / "index.md"
    page.write_text("\n".join(lines), encoding="utf-8")
    return page


if __name__ == "__main__":
    print(write_page(sys.argv[1] if len(sys.argv) > 1 else DOCS / "results" / "paper"))
