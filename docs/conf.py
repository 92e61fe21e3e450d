"""Sphinx configuration of the crane-shaping docs.

Build (zero warnings): ``sphinx-build -W --keep-going -b html docs docs/_build/html``;
internal links: ``sphinx-build -W --keep-going -b linkcheck docs docs/_build/linkcheck``
(external addresses are not checked: the build machines have no internet).

At every build this file writes the generated pages, all git-ignored:
``envs/`` (one page per env from its env card, ``_scripts/gen_env_pages.py``),
``api/<module>.md`` (one page per public module, ``_scripts/gen_api_pages.py``),
``results/paper/`` (the paper's claims and figures, by running the reproduction:
``_scripts/gen_paper_page.py``),
and sphinx-gallery turns ``gallery/plot_*.py`` into ``tutorials/``.
"""

from __future__ import annotations

import sys
from importlib.metadata import version as _version
from pathlib import Path

from sphinx.application import Sphinx
from sphinx.util import logging

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS / "_scripts"))

import gen_api_pages  # noqa: E402
import gen_env_pages  # noqa: E402
import gen_paper_page  # noqa: E402

_log = logging.getLogger("crane_shaping_docs")

# -- project -----------------------------------------------------------------

project = "crane-shaping"
author = "the crane-shaping authors"
copyright = "the crane-shaping authors (MIT licence)"
release = _version("crane-shaping")
version = release

# -- extensions --------------------------------------------------------------

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    # MathJax served from the build itself (no CDN: pages render offline)
    "sphinx-mathjax-offline",
    # the tutorials: docs/gallery/plot_*.py run at every build into docs/tutorials/
    "sphinx_gallery.gen_gallery",
]

_TUTORIALS = DOCS / "tutorials"
sphinx_gallery_conf = {
    "examples_dirs": "gallery",
    "gallery_dirs": "tutorials",
    "filename_pattern": r"/plot_",
    "image_scrapers": ("matplotlib",),
    "abort_on_example_error": True,
    "download_all_examples": False,
    "remove_config_comments": True,
    "show_memory": False,
    "within_subsection_order": "FileNameSortKey",
    # the execution-times pages load jQuery and DataTables from CDNs: none offline
    "write_computation_times": False,
}
for _stale in (DOCS / "sg_execution_times.rst", _TUTORIALS / "sg_execution_times.rst"):
    _stale.unlink(missing_ok=True)

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = [
    "_build",
    "_scripts",
    "gallery",
    "Thumbs.db",
    ".DS_Store",
    "**/__pycache__",
    "tutorials/*.ipynb",
    "tutorials/*.py",
    # the reproduction's own table, shown inside results/paper/index.md
    "results/paper/claims.md",
]
templates_path: list[str] = []
html_static_path = ["_static"] if (DOCS / "_static").is_dir() else []

# -- MyST --------------------------------------------------------------------

myst_enable_extensions = ["colon_fence", "deflist"]
# anchors for headings down to ####, so [x](page.md#a-heading) links are checked
myst_heading_anchors = 4

# -- autodoc / napoleon ------------------------------------------------------

# members are chosen per page by gen_api_pages (a package page links its re-exports)
autodoc_default_options: dict[str, bool] = {}
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_typehints_description_target = "documented"
autodoc_preserve_defaults = True
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
napoleon_use_ivar = False
nitpicky = False
# -- HTML --------------------------------------------------------------------

html_theme = "furo"
html_title = f"crane-shaping {release}"
html_show_sourcelink = True

# -- linkcheck ---------------------------------------------------------------

# No internet on the build machines: only the site's own links are checked
# (a local target that does not exist is "broken"); -W turns a missing
# document, image or heading anchor into an error in every builder.
linkcheck_ignore = [r"https?://.*", r"mailto:.*"]
linkcheck_anchors = True

# -- generated pages ---------------------------------------------------------

gen_env_pages.write_pages(DOCS / "envs")
gen_api_pages.write_pages(DOCS / "api")
gen_paper_page.write_page(DOCS / "results" / "paper")


def _check_documented(app: Sphinx) -> None:
    """Warn (an error under ``-W``) about every public name without a docstring."""
    for module in gen_api_pages.public_modules():
        for name in gen_api_pages.undocumented(module):
            _log.warning("undocumented public name: %s", name, type="crane_shaping", subtype="api")


def _env_classes() -> dict[type, str]:
    """Return each registered env's class and its env page's name."""
    import gymnasium as gym

    classes = {}
    for env_id in gen_env_pages.env_ids():
        env = gym.make(env_id)
        classes[type(env.unwrapped)] = gen_env_pages.slug(env_id)
        env.close()
    return classes


_ENV_CLASSES = _env_classes()


def _env_card_to_page(
    app: Sphinx, what: str, name: str, obj: object, options: object, lines: list[str]
) -> None:
    """Show an env class's card on its env page, not in the API reference.

    The cards are markdown inside the docstring (``## Heading`` sections and
    pipe tables, as Gymnasium's are); ``gen_env_pages`` turns them into the env
    pages. The class's API entry keeps the summary line and the example and
    links the page.
    """
    if what != "class" or obj not in _ENV_CLASSES:
        return
    summary = lines[0] if lines else ""
    try:
        start = lines.index("Examples")
    except ValueError:
        start = len(lines)
    lines[:] = [
        summary,
        "",
        f"The env card (spaces, rewards, starting state, episode end, arguments, "
        f"version history) is on its environment page, :doc:`/envs/{_ENV_CLASSES[obj]}`.",
        "",
        *lines[start:],
    ]


def _skip_tuple_fields(
    app: Sphinx, what: str, name: str, obj: object, skip: bool, options: object
) -> bool | None:
    """Leave a NamedTuple's fields to its ``Attributes`` section (autodoc would repeat them)."""
    if type(obj).__name__ == "_tuplegetter":
        return True
    return None


def setup(app: Sphinx) -> dict[str, bool]:
    """Connect the documentation check and the env-card hook to the build."""
    app.connect("builder-inited", _check_documented)
    # before napoleon (priority 500) turns the numpydoc sections into reST
    app.connect("autodoc-process-docstring", _env_card_to_page, priority=400)
    app.connect("autodoc-skip-member", _skip_tuple_fields)
    return {"parallel_read_safe": True}
