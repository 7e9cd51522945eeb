# Why GAIL forgets a learned retraction (docs/experiments.md, "Mechanism screens"): GAIL with
# ML-Agents' input normaliser (the first screen's candidate, which learns and then loses the
# retraction in some seeds) as the baseline, and one variant per candidate mechanism, on the
# fast backend, 3 seeds, 2.5M steps (the losses seen so far came between 1.0M and 2.1M steps),
# validation starts. Checkpoints are all kept, for checkpoint selection on validation and the
# diagnostics. Relative paths are under data/.
name: screen-gail
scene: scenes/phantom-v1.yaml
demos: demos/expert-35.csv
backends: [xpbd]
seeds: [0, 1, 2]
steps: 2500000
algorithms:
  gail:
    hyperparameters: hyperparameters/retraction-gail.yaml
    overrides: {normalize: true, keep_checkpoints: 1000}
variants:
  # The critic's scale: both reward strengths divided by 10 (the same 1:4 ratio), so returns
  # are ten times smaller and PPO's value clip (epsilon, absolute) is loose relative to them.
  gail-strength-0_1x: {algorithm: gail, overrides: {reward_signals: {extrinsic: {strength: 0.02}, gail: {strength: 0.08}}}}
  # The reward's shape: the logit log D - log(1 - D), which is negative where the discriminator
  # sees the policy, instead of ML-Agents' -log(1 - D) >= 0.
  gail-logit: {algorithm: gail, overrides: {reward_signals: {gail: {reward: logit}}}}
  # The discriminator's constraint: a zero-centred gradient penalty instead of the one-centred.
  gail-gp-zero: {algorithm: gail, overrides: {reward_signals: {gail: {gradient_penalty_mode: zero-centred}}}}
evaluation:
  grid: [7, 7]
  backends: training
  greedy: false
  repetitions: 1
  validation: true
  # Beside the paper's final policy, the checkpoint that scores best on the validation starts
  # (a declared protocol, docs/suite.md "Checkpoint selection"), for every GAIL job.
  select: best-validation
  checkpoint_every: 250000
