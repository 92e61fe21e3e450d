algo: ppo
batch_size: 256
clip_range: 0.2
ent_coef: 0.0
env_id: crane_envs/ShaperDesign-v0
env_kwargs:
  band: 0.2
  frequencies:
  - 2.0
  - 2.5
  - 3.5
  - 4.0
  - 5.0
  - 6.0
  - 7.0
  - 8.0
  n_impulses: 5
gae_lambda: 0.0
gamma: 0.0
learning_rate: 0.0003
n_envs: 8
n_epochs: 10
n_steps: 256
n_timesteps: 1000000
normalize: true
policy: MlpPolicy
policy_kwargs:
  net_arch:
  - 64
  - 64
randomize: {}
seed: 0
threads: 1
