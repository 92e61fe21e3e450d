"""Optional extras: which modules each needs, the error that names it, and clean entry points.

The heavy parts of the suite are optional (``pip install
"crane-shaping[EXTRA]"``): ``render`` (pygame), ``plot`` (matplotlib),
``train`` (stable-baselines3, torch, pyyaml, tensorboard, tqdm, rich), ``ray``
(Ray Tune). Code that needs one calls :func:`require`,
which raises :class:`MissingExtraError` (an ``ImportError``) naming the extra
and its install command. Every command-line entry point is wrapped with
:func:`entry_point`, so that a missing extra ends it the same way
everywhere: one line on stderr naming the extra, exit status 2, no
traceback.
"""

from __future__ import annotations

import functools
import importlib.util
import sys
from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import Any, TypeVar

__all__ = ["EXTRAS", "MissingExtraError", "entry_point", "install_command", "require"]

EXTRAS: Mapping[str, tuple[str, ...]] = MappingProxyType(
    {
        "render": ("pygame",),
        "plot": ("matplotlib",),
        "train": ("stable_baselines3", "torch", "yaml", "tensorboard", "tqdm", "rich"),
        "ray": ("ray",),
    }
)
"""The importable modules each extra provides (``pyproject.toml``'s optional dependencies)."""


def install_command(extra: str) -> str:
    """Return the command that installs ``extra``, e.g. ``pip install "crane-shaping[train]"``."""
    return f'pip install "crane-shaping[{extra}]"'


class MissingExtraError(ImportError):
    """An optional extra is not installed; the message names it and its install command.

    Parameters
    ----------
    extra : str
        The extra's name (a key of :data:`EXTRAS`).
    what : str
        What needs it, for the message (e.g. ``"training"``).
    module : str, optional
        The module found missing.
    """

    def __init__(self, extra: str, what: str, module: str | None = None) -> None:
        missing = f" (no module named {module!r})" if module else ""
        super().__init__(
            f"{what} needs the {extra} extra: {install_command(extra)}{missing}", name=module
        )
        self.extra = extra


def require(extra: str, what: str) -> None:
    """Raise :class:`MissingExtraError` if a module of ``extra`` is not installed.

    The modules are looked up (:func:`importlib.util.find_spec`), not imported.

    Parameters
    ----------
    extra : str
        A key of :data:`EXTRAS`.
    what : str
        What needs the extra, for the message.

    Raises
    ------
    MissingExtraError
        If a module of the extra is not installed.
    ValueError
        For an unknown extra.
    """
    if extra not in EXTRAS:
        raise ValueError(f"unknown extra {extra!r}; extras: {sorted(EXTRAS)}")
    for module in EXTRAS[extra]:
        if module in sys.modules:
            if sys.modules[module] is None:  # blocked (import raises ModuleNotFoundError)
                raise MissingExtraError(extra, what, module)
            continue
        try:
            found = importlib.util.find_spec(module) is not None
        except (ImportError, ValueError):
            found = False
        if not found:
            raise MissingExtraError(extra, what, module)


def _extra_of(module: str | None) -> str | None:
    """Return the extra that provides ``module`` (a top-level name), or None."""
    if module is None:
        return None
    top = module.split(".")[0]
    for extra, modules in EXTRAS.items():
        if top in modules:
            return extra
    return None


_Main = TypeVar("_Main", bound=Callable[..., Any])


def entry_point(prog: str) -> Callable[[_Main], _Main]:
    """Wrap a command's ``main`` so that a missing extra ends it cleanly.

    A :class:`MissingExtraError`, or a ``ModuleNotFoundError`` for a module of
    one of :data:`EXTRAS`, raised anywhere inside ``main`` is printed as one
    line on stderr (``prog: <what> needs the train extra: pip install
    "crane-shaping[train]" ...``) and ``main`` returns 2. Other errors pass
    through unchanged.

    Parameters
    ----------
    prog : str
        The command's name, for the message (e.g. ``"python -m agents.train"``).
    """

    def wrap(main: _Main) -> _Main:
        @functools.wraps(main)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            try:
                return main(*args, **kwargs)
            except MissingExtraError as exc:
                print(f"{prog}: {exc}", file=sys.stderr)
                return 2
            except ModuleNotFoundError as exc:
                extra = _extra_of(exc.name)
                if extra is None:
                    raise
                error = MissingExtraError(extra, "this command", exc.name)
                print(f"{prog}: {error}", file=sys.stderr)
                return 2

        return wrapper  # type: ignore[return-value]

    return wrap
