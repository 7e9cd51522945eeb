# The screening preset (docs/experiments.md): the baselines and one variant per hypothesis of
# docs/RESULTS.md section 7, on one backend, 3 seeds, 1.5M steps, the paper's 2500-step episodes.
# Variants are chosen on the validation grid and training numbers only, by the rule written in
# docs/experiments.md; the chosen ones then get the paper's full protocol. Relative paths are
# under data/.
name: screen
scene: scenes/phantom-v1.yaml
demos: demos/expert-35.csv
backends: [xpbd]
seeds: [0, 1, 2]
steps: 1500000
algorithms:
  ppo:
    hyperparameters: hyperparameters/retraction-ppo.yaml
  gail:
    hyperparameters: hyperparameters/retraction-gail.yaml
variants:
  # Jobs run in this order. GAIL's variants come before the PPO-only hypotheses 4-5, since the
  # choice among them needs all of them; a job's numbers do not depend on its place in the list,
  # so a reordered screen resumes unchanged.
  # 1. Input scale: ML-Agents' running normaliser (it also feeds GAIL's discriminator).
  ppo-normalize: {algorithm: ppo, overrides: {normalize: true}}
  gail-normalize: {algorithm: gail, overrides: {normalize: true}}
  # 1. Observation units (cm is the baseline): the scale the gradient penalty acts on.
  gail-units-m: {algorithm: gail, task: {observation_units: m}}
  gail-units-mm: {algorithm: gail, task: {observation_units: mm}}
  # 2. Discriminator strength: a decaying learning rate, a stronger gradient penalty (10 is
  #    ML-Agents' fixed value).
  gail-d-lr-linear: {algorithm: gail, overrides: {reward_signals: {gail: {learning_rate_schedule: linear}}}}
  gail-gp-100: {algorithm: gail, overrides: {reward_signals: {gail: {gradient_penalty: 100}}}}
  # 3. Demonstrations: the first 10 of the 35.
  gail-demos-10: {algorithm: gail, demos: demos/expert-35-first10.csv}
  # 3. Demonstrations again: the 35 recorded from starts over the tumour inside the expert's hover
  #    band (scenes/phantom-v1-near-starts.yaml): approach states 41% of the rows instead of 53%.
  gail-demos-near: {algorithm: gail, demos: demos/expert-35-near.csv}
  # 4. PPO's schedule and exploration.
  ppo-lr-constant: {algorithm: ppo, overrides: {learning_rate_schedule: constant}}
  ppo-beta-0_01: {algorithm: ppo, overrides: {beta: 0.01}}
  ppo-gamma-0_995: {algorithm: ppo, overrides: {gamma: 0.995}}
  # 5. The task's tip speed: 1 mm per step (0.24 m/s) instead of 0.5 (PPO: the demonstrations
  #    were recorded at 0.5 mm per step, which a GAIL variant would refuse).
  ppo-step-1mm: {algorithm: ppo, task: {step_mm: 1.0}}
evaluation:
  grid: [7, 7]
  backends: training
  greedy: false
  repetitions: 1
  validation: true
