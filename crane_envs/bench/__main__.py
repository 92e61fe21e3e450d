"""``python -m crane_envs.bench``: the env benchmark (:mod:`crane_envs.bench.envs`)."""

from crane_envs.bench.envs import main

raise SystemExit(main())
