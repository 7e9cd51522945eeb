# PPO on the retraction task, as the paper trained it with Unity ML-Agents' PPO trainer: the
# ML-Agents defaults (docs/algorithms.md §1.1) with the paper's 4M steps. The paper does not
# publish its trainer configuration; every value here is ML-Agents' default unless noted.
batch_size: 1024
buffer_size: 10240
learning_rate: 3.0e-4
learning_rate_schedule: linear
beta: 5.0e-3
epsilon: 0.2
lambd: 0.95
num_epoch: 3
time_horizon: 64
hidden_units: 128
num_layers: 2
normalize: false
max_steps: 4000000          # the paper's learning curves run to about 4M steps
reward_signals:
  extrinsic:
    strength: 1.0           # PPO alone: alpha = 1, beta = 0 (paper Sec. III-B)
    gamma: 0.99
