"""Write one API reference page per public module of crane_envs, baselines and agents.

A module is public when no part of its dotted name starts with ``_``; each page
is an ``automodule`` of the names in the module's ``__all__`` that it defines
itself, and links to those it re-exports (documented where they are defined).
:func:`undocumented` lists the public names that have no docstring, which
``docs/conf.py`` reports as build warnings (so ``-W`` fails on them).
``docs/conf.py`` runs :func:`write_pages` at every build.
"""

from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
import sys
from pathlib import Path

__all__ = ["PACKAGES", "members", "public_modules", "undocumented", "write_pages"]

DOCS = Path(__file__).resolve().parents[1]

#: The packages whose public modules the reference documents.
PACKAGES = ("crane_envs", "baselines", "agents")


def public_modules(packages: tuple[str, ...] = PACKAGES) -> list[str]:
    """Return the dotted names of every public module and package, sorted per package."""
    names: list[str] = []
    for package in packages:
        mod = importlib.import_module(package)
        found = [package]
        for info in pkgutil.walk_packages(mod.__path__, prefix=package + "."):
            if not any(part.startswith("_") for part in info.name.split(".")):
                found.append(info.name)
        names += sorted(found)
    return names


def _public_names(module: object) -> list[str]:
    """Return the names a module exports (its ``__all__``, else its public attributes)."""
    names = getattr(module, "__all__", None)
    if names is None:
        names = [n for n in vars(module) if not n.startswith("_")]
    return list(names)


def undocumented(module_name: str) -> list[str]:
    """Return the public names of a module without a docstring.

    The module itself, each function and class its ``__all__`` names, and each
    public method or property a class defines itself (an override counts as
    documented when the method it overrides is, as autodoc shows that
    docstring). Constants are not checked (their documentation is a ``#:``
    comment or a string after them, which Python does not keep).
    """
    module = importlib.import_module(module_name)
    missing = [] if inspect.getdoc(module) else [module_name]
    for name in _public_names(module):
        obj = getattr(module, name, None)
        if not (inspect.isclass(obj) or inspect.isfunction(obj)):
            continue
        if getattr(obj, "__module__", None) != module_name:
            continue  # re-exported: documented where it is defined
        if not inspect.getdoc(obj):
            missing.append(f"{module_name}.{name}")
        if inspect.isclass(obj):
            for attr, value in vars(obj).items():
                if attr.startswith("_"):
                    continue
                target = value.fget if isinstance(value, property) else value
                if isinstance(target, (staticmethod, classmethod)):
                    target = target.__func__
                if not (inspect.isfunction(target) or isinstance(value, property)):
                    continue
                if not inspect.getdoc(getattr(obj, attr)) and not inspect.getdoc(target):
                    missing.append(f"{module_name}.{name}.{attr}")
    return missing


def _top_level(module_name: str) -> tuple[set[str], dict[str, str]]:
    """Return the names a module's source defines at top level, and those it imports.

    Returns
    -------
    defined : set of str
        Functions, classes and assigned names.
    imported : dict of str to str
        Each name bound by ``from X import name`` (absolute imports), to ``X.name``.
    """
    module = importlib.import_module(module_name)
    tree = ast.parse(inspect.getsource(module))
    defined: set[str] = set()
    imported: dict[str, str] = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            defined.add(node.name)
        elif isinstance(node, ast.Assign):
            for target in node.targets:
                defined.update(n.id for n in ast.walk(target) if isinstance(n, ast.Name))
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            defined.add(node.target.id)
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            for alias in node.names:
                if alias.name == "*":
                    star = importlib.import_module(node.module)
                    for name in getattr(star, "__all__", ()):
                        imported.setdefault(name, f"{node.module}.{name}")
                else:
                    imported[alias.asname or alias.name] = f"{node.module}.{alias.name}"
    return defined, imported


def _origin(dotted: str) -> str:
    """Follow a re-exported name to the module that defines it (``a.b.NAME`` -> ``a.b.c.NAME``)."""
    module_name, _, name = dotted.rpartition(".")
    try:
        module = importlib.import_module(module_name)
    except ImportError:
        return dotted
    obj = getattr(module, name, None)
    if inspect.isclass(obj) or inspect.isfunction(obj):
        return f"{obj.__module__}.{obj.__qualname__}"
    defined, imported = _top_level(module_name)
    if name not in defined and name in imported:
        return _origin(imported[name])
    return dotted


def members(module_name: str) -> tuple[list[str] | None, list[tuple[str, str]]]:
    """Return the names a module's page documents, and the names it re-exports.

    Returns
    -------
    own : list of str or None
        The names of ``__all__`` the module defines itself (None without
        ``__all__``: autodoc then takes the public names defined there).
    reexported : list of (str, str)
        Each other name of ``__all__`` with the dotted name it comes from; the
        page links it instead of documenting it twice.
    """
    module = importlib.import_module(module_name)
    names = getattr(module, "__all__", None)
    if names is None:
        return None, []
    defined, imported = _top_level(module_name)
    own = [n for n in names if n in defined]
    reexported = [
        (n, _origin(imported.get(n, f"{module_name}.{n}"))) for n in names if n not in defined
    ]
    return own, reexported


def _page(module_name: str) -> str:
    """Return the reST page of one module.

    reST, not MyST: MyST would make the sections of the docstrings (``Model``,
    ``Numerical scheme``) site-wide labels, which clash between modules.
    """
    own, reexported = members(module_name)
    title = f"``{module_name}``"
    lines = [title, "=" * len(title), "", f".. automodule:: {module_name}"]
    if own is None:
        lines.append("   :members:")
    elif own:
        lines.append("   :members: " + ", ".join(own))
    lines += ["   :show-inheritance:", ""]
    if reexported:
        lines += [
            ".. rubric:: Re-exported here",
            "",
            "Documented where they are defined:",
            "",
            *(f"* :py:obj:`{name} <{target}>`" for name, target in reexported),
            "",
        ]
    return "\n".join(lines)


def write_pages(out: Path | str = DOCS / "api") -> list[Path]:
    """Write a page per public module into ``out`` (keeping ``index.md``); rewrite only changes.

    Returns
    -------
    list of Path
        The module pages written or kept.
    """
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for name in public_modules():
        path = folder / f"{name}.rst"
        text = _page(name)
        if not path.exists() or path.read_text(encoding="utf-8") != text:
            path.write_text(text, encoding="utf-8")
        written.append(path)
    for stale in {*folder.glob("*.md"), *folder.glob("*.rst")} - {*written, folder / "index.md"}:
        stale.unlink()
    return written


if __name__ == "__main__":
    for m in public_modules():
        print(m, *undocumented(m), sep="\n  ")
    if len(sys.argv) > 1:
        write_pages(sys.argv[1])
