# Why PPO parks short of p_T (docs/experiments.md, "Mechanism screens"): PPO's baseline and one
# variant per candidate mechanism, on the fast backend, 3 seeds, 1.5M steps (the first screen's
# length, so its baseline reruns the committed one bit for bit), the paper's 2500-step episodes,
# validation starts. Checkpoints are all kept (keep_checkpoints does not change the numbers) so
# the value-along-the-line diagnostic can read them. Relative paths are under data/.
name: screen-ppo
scene: scenes/phantom-v1.yaml
demos: demos/expert-35.csv
backends: [xpbd]
seeds: [0, 1, 2]
steps: 1500000
algorithms:
  ppo:
    hyperparameters: hyperparameters/retraction-ppo.yaml
    overrides: {keep_checkpoints: 1000}
variants:
  # Exploration: no entropy bonus, and a fifth of ML-Agents' 5e-3 (the first screen tried 0.01).
  ppo-beta-0: {algorithm: ppo, overrides: {beta: 0}}
  ppo-beta-0_001: {algorithm: ppo, overrides: {beta: 0.001}}
  # Two phases in one network: the observation split by the gripper state, [s(1-g), s g].
  ppo-obs-split: {algorithm: ppo, task: {observation_split: true}}
  # Actions: one 27-way branch instead of three 3-way branches (the paper allows either).
  ppo-joint-actions: {algorithm: ppo, task: {action_branches: joint}}
  # Ever seeing success (diagnostics; they change the task and are never chosen): a 10 mm
  # success radius in training, and a quarter of training episodes started grasped on the
  # demonstrations' retraction paths.
  ppo-success-10mm: {algorithm: ppo, task: {success_mm: 10}}
  ppo-grasped-starts: {algorithm: ppo, task: {grasped_start_share: 0.25}}
evaluation:
  grid: [7, 7]
  backends: training
  greedy: false
  repetitions: 1
  validation: true
