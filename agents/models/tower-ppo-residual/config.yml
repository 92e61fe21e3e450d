algo: ppo
batch_size: 256
clip_range: 0.2
ent_coef: 0.0
env_id: crane_envs/TowerCrane-v0
env_kwargs:
  actuated:
  - slew
gae_lambda: 0.95
gamma: 0.99
learning_rate: 0.0001
n_envs: 4
n_epochs: 10
n_steps: 1024
n_timesteps: 300000
normalize: true
policy: MlpPolicy
policy_kwargs:
  log_std_init: -1.5
  net_arch:
  - 64
  - 64
randomize:
  frequency_error:
  - -0.2
  - 0.2
residual:
  base: robust_slew
  deadband: 0.01
  reward:
    position: 2.0
  scale: 0.2
  window: 1.5
seed: 0
threads: 1
