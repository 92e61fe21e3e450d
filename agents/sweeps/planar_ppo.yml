# A PPO sweep on the planar crane: python -m agents.sweep agents/sweeps/planar_ppo.yml
# Grid: 2 training seeds; 2 draws of the search space per seed (4 trials). Each trial
# trains on plants drawn within the sampled frequency band and is ranked by its mean
# residual swing over the nominal plant and -20, -10, +10, +20 % frequency error.
name: planar_ppo
algorithms: [ppo]
envs: [crane_envs/PlanarCrane-v0]
seeds: [0, 1]
num_samples: 2
timesteps: 100000
report_every: 25000
env_kwargs: {}
randomize:
  choice:
    - {frequency_error: [-0.1, 0.1]}
    - {frequency_error: [-0.2, 0.2]}
hyperparams:
  ppo:
    learning_rate: {loguniform: [1.0e-4, 1.0e-3]}
    gamma: {choice: [0.995, 0.999]}
    ent_coef: 0.0
evaluation:
  frequency_errors: [-0.2, -0.1, 0.1, 0.2]
  seeds: 3
resources: {cpu: 1}
max_failures: 2
search_seed: 0
