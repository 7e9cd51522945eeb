# GAIL on the retraction task: ML-Agents' PPO trainer with an extrinsic and a GAIL reward
# signal, the paper's mix 0.2 extrinsic + 0.8 GAIL (Sec. III-B), 35 demonstrations. Everything
# else is ML-Agents' default (docs/algorithms.md §1.1, §2.1).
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
max_steps: 4000000
reward_signals:
  extrinsic:
    strength: 0.2
    gamma: 0.99
  gail:
    strength: 0.8
    gamma: 0.99
    use_actions: false
    learning_rate: 3.0e-4
