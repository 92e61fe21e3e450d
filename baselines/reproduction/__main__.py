"""``python -m baselines.reproduction``: the ``crane-shaping-reproduce`` command."""

from baselines.reproduction.command import main

if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
