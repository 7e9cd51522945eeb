# A suite small enough for tests: one backend, PPO and GAIL, one seed, 2x2 evaluation grid.
name: tiny
scene: scenes/phantom-v1.yaml
demos: demos/expert-35.csv
backends: [xpbd]
seeds: [0]
steps: 3000
episode_steps: 300
algorithms:
  ppo:
    hyperparameters: hyperparameters/retraction-ppo.yaml
    overrides:
      batch_size: 128
      buffer_size: 1024
      checkpoint_interval: 500   # frequent checkpoints, so a kill lands between two of them
  gail:
    hyperparameters: hyperparameters/retraction-gail.yaml
    overrides:
      batch_size: 128
      buffer_size: 1024
      checkpoint_interval: 500
evaluation:
  grid: [2, 2]
  backends: all
