algo: ppo
batch_size: 256
clip_range: 0.2
ent_coef: 0.0
env_id: crane_envs/PlanarCrane-v0
env_kwargs: {}
gae_lambda: 0.95
gamma: 0.999
learning_rate: 0.0003
n_envs: 4
n_epochs: 10
n_steps: 512
n_timesteps: 300000
normalize: true
policy: MlpPolicy
policy_kwargs:
  log_std_init: -1.0
  net_arch:
  - 64
  - 64
randomize:
  frequency_error:
  - -0.2
  - 0.2
residual:
  base: zvd
  deadband: 0.01
  scale: 0.3
  window: 0.4
seed: 0
threads: 1
