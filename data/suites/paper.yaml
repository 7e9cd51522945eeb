# The paper's protocol (Pore et al. 2021): PPO and GAIL (0.2 extrinsic + 0.8 GAIL, 35
# demonstrations), 3 seeds, 4M steps each, episodes of 2500 steps, the 7x7 start grid. Trained
# on xpbd, our position-based solver (the paper's simulator ran NVIDIA FleX, a position-based
# engine), and every policy evaluated on all three backends: the engines' grasped steps are 3-6x
# slower, so training on them too would not fit the 2-hour budget (docs/suite.md). Relative
# paths are under data/.
name: paper
scene: scenes/phantom-v1.yaml
demos: demos/expert-35.csv
backends: [xpbd]
seeds: [0, 1, 2]
steps: 4000000
algorithms:
  ppo:
    hyperparameters: hyperparameters/retraction-ppo.yaml
  gail:
    hyperparameters: hyperparameters/retraction-gail.yaml
evaluation:
  grid: [7, 7]
  backends: [xpbd, bullet, simbody]
  greedy: false
  repetitions: 1
