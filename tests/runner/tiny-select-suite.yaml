# tiny-variants-suite.yaml's PPO with checkpoint selection: a checkpoint kept per 1000 steps,
# each evaluated on the 6x6 validation starts, the best on the 2x2 grid.
name: tiny-select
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
      checkpoint_interval: 500
evaluation:
  grid: [2, 2]
  backends: all
  validation: true
  select: best-validation
  checkpoint_every: 1000
