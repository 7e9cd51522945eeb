batch_size: 1024
buffer_size: 10240
learning_rate: 0.00029999999999999997
learning_rate_schedule: linear
beta: 0.0050000000000000001
epsilon: 0.20000000000000001
lambd: 0.94999999999999996
num_epoch: 3
time_horizon: 64
hidden_units: 128
num_layers: 2
normalize: false
max_steps: 4000000
reward_signals:
  extrinsic:
    strength: 1
    gamma: 0.98999999999999999
activation: swish
advantage_normalization: buffer
max_grad_norm: 0
init: mlagents
adam_epsilon: 1e-08
value_loss_coef: 0.5
checkpoint_interval: 50000
keep_checkpoints: 3
seed: 1
