# The quick preset: the paper's protocol at toy scale, for a first look and for CI. Trained on
# xpbd as the paper preset is, PPO and GAIL (0.2 extrinsic + 0.8 GAIL), two seeds, short
# trainings, short episodes, the full 7x7 evaluation grid on all three backends. Relative paths
# are under data/.
name: quick
scene: scenes/phantom-v1.yaml
demos: demos/expert-35.csv
backends: [xpbd]
seeds: [0, 1]
steps: 30000                # environment steps per training
episode_steps: 600          # shorter episodes than the paper's 2500, so evaluation stays quick
algorithms:
  ppo:
    hyperparameters: hyperparameters/retraction-ppo.yaml
    overrides:              # ML-Agents names; smaller batches for the short training
      batch_size: 256
      buffer_size: 2048
  gail:
    hyperparameters: hyperparameters/retraction-gail.yaml
    overrides:
      batch_size: 256
      buffer_size: 2048
evaluation:
  grid: [7, 7]
  backends: [xpbd, bullet, simbody]  # the transfer matrix: every policy on every backend
  greedy: false             # sample actions as ML-Agents does at inference
  repetitions: 1
