# tiny-suite.yaml with variants and validation: PPO and a variant in metre units, GAIL and a
# normalising variant, one seed, a 2x2 evaluation grid and the scene's 6x6 validation grid.
name: tiny-variants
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
variants:
  ppo-units-m: {algorithm: ppo, task: {observation_units: m}}
  gail-normalize: {algorithm: gail, overrides: {normalize: true}}
evaluation:
  grid: [2, 2]
  backends: all
  validation: true
