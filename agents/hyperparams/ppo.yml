# PPO hyperparameters, keyed by env id; each env block overrides `default`.
# Loaded with yaml.safe_load by agents.train. `n_timesteps`, `n_envs`,
# `env_kwargs`, `randomize`, `normalize` (VecNormalize of observations and
# rewards, saved as normalization.npz beside the model) and `residual` (a
# feedback correction of a baseline policy: base, scale, deadband, window,
# reward, start; see agents.residual; null for none) are the run's; every other key
# goes to stable_baselines3.PPO. `vec_env`: `native` (the env's native vector
# env of n_envs cranes in one pymunk space through agents.vec_env, with each
# crane's own randomized plant and the residual episodes; the default where
# the env has one) or `dummy` (SB3's DummyVecEnv of n_envs single envs; the
# default for ShaperDesign-v0).
default:
  n_timesteps: 200000
  n_envs: 4
  policy: MlpPolicy
  n_steps: 512
  batch_size: 256
  n_epochs: 10
  gamma: 0.999
  gae_lambda: 0.95
  learning_rate: 0.0003
  ent_coef: 0.0
  clip_range: 0.2
  policy_kwargs: {net_arch: [64, 64]}
  env_kwargs: {}
  randomize: {}
  normalize: true

# the residual agents train on 32 cranes of the native vector env (python -m
# agents.train_time: within 60 s and 90 s on 2 cores)
crane_envs/PlanarCrane-v0:
  n_timesteps: 300000
  n_envs: 32
  n_steps: 128
  batch_size: 512
  env_kwargs: {}
  randomize: {frequency_error: [-0.2, 0.2]}
  residual: {base: zvd, scale: 0.3, deadband: 0.01, window: 0.4}
  policy_kwargs: {net_arch: [64, 64], log_std_init: -1.0}

crane_envs/TowerCrane-v0:
  env_kwargs: {actuated: [slew]}
  randomize: {frequency_error: [-0.2, 0.2]}
  n_timesteps: 300000
  n_envs: 32
  n_steps: 1024
  gamma: 0.99
  learning_rate: 0.0001
  residual: {base: robust_slew, scale: 0.2, deadband: 0.01, window: 1.5, reward: {position: 2.0}}
  policy_kwargs: {net_arch: [64, 64], log_std_init: -1.5}

crane_envs/ShaperDesign-v0:
  n_timesteps: 1000000
  n_envs: 8
  n_steps: 256
  batch_size: 256
  gamma: 0.0
  gae_lambda: 0.0
  ent_coef: 0.0
  env_kwargs:
    n_impulses: 5
    band: 0.2
    frequencies: [2.0, 2.5, 3.5, 4.0, 5.0, 6.0, 7.0, 8.0]
