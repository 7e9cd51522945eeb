# The paper's protocol (paper.yaml: PPO and GAIL with ML-Agents' defaults, both backends, 3
# seeds, 4M steps, 2500-step episodes, every policy on every backend's 7x7 grid) with the
# variant the screen chose (docs/experiments.md, docs/RESULTS.md section 8) beside the baselines,
# so candidate and defaults are rerun on the same physics. The candidate becomes the paper
# preset's default only by the rule written before this run (docs/experiments.md, "The rule for
# the paper-protocol rerun"); RESULTS.md section 9 has the outcome: it did not.
name: paper-candidates
scene: scenes/phantom-v1.yaml
demos: demos/expert-35.csv
backends: [xpbd, simbody]
seeds: [0, 1, 2]
steps: 4000000
algorithms:
  ppo:
    hyperparameters: hyperparameters/retraction-ppo.yaml
  gail:
    hyperparameters: hyperparameters/retraction-gail.yaml
variants:
  # Chosen on training by the screen (rule 2): ML-Agents' running normaliser of the inputs,
  # which feeds the actor, the critic and GAIL's discriminator.
  gail-normalize: {algorithm: gail, overrides: {normalize: true}}
evaluation:
  grid: [7, 7]
  backends: all
  greedy: false
  repetitions: 1
  validation: true
