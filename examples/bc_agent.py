#!/usr/bin/env python3
"""Behaviour cloning with DAgger (Ross et al., AISTATS 2011) on the retraction task, in torch,
scored on the suite's 49-start grid by retractbench.evaluate():

    PYTHONPATH=build/python python3 examples/bc_agent.py --out runs/quick/xpbd-bc-seed0
    ./build/suite/retractbench report runs/quick --out runs/quick/report

Round 0 records the scripted expert (env.expert_action()); every later round lets the network
act and labels the states it visits with the expert's action, so it learns to recover from its
own mistakes. The network: 12 -> 64 -> 64 -> 3 heads of 3 logits (one per axis, as the suite's
PPO policy has one categorical head per branch), cross-entropy per head, Adam. It acts greedily."""

import argparse
import time

import numpy as np
import torch
from torch import nn

import retractbench


class Policy(nn.Module):
    def __init__(self, hidden=64):
        super().__init__()
        self.net = nn.Sequential(nn.Linear(12, hidden), nn.Tanh(), nn.Linear(hidden, hidden), nn.Tanh(),
                                 nn.Linear(hidden, 9))

    def forward(self, obs):
        # Observations are in cm (lengths up to ~20); the tip relative to q and p_T is what
        # matters, so it is given explicitly beside the raw state.
        x = obs.clone()
        x[:, 3:6] = obs[:, 0:3] - obs[:, 3:6]
        x[:, 6:9] = obs[:, 0:3] - obs[:, 6:9]
        return self.net(x / 5.0).view(-1, 3, 3)

    def act(self, obs):
        with torch.no_grad():
            logits = self(torch.as_tensor(np.asarray(obs), dtype=torch.float32).view(1, 12))
        return logits.argmax(dim=2)[0].numpy()


def collect(env, policy, steps, rng, use_expert):
    """`steps` environment steps from sampled training starts; the expert labels every state."""
    obs_list, act_list, episodes, successes = [], [], 0, 0
    obs, _ = env.reset(seed=int(rng.integers(2**31)))
    for _ in range(steps):
        label = env.expert_action()
        obs_list.append(obs)
        act_list.append(label)
        action = label if use_expert else policy.act(obs)
        obs, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            episodes += 1
            successes += terminated
            obs, _ = env.reset()
    return np.array(obs_list), np.array(act_list), episodes, successes


def train(policy, obs, actions, epochs, rng):
    opt = torch.optim.Adam(policy.parameters(), lr=3e-3)
    x = torch.as_tensor(obs, dtype=torch.float32)
    y = torch.as_tensor(actions, dtype=torch.int64)
    loss_fn = nn.CrossEntropyLoss()
    for _ in range(epochs):
        order = torch.as_tensor(rng.permutation(len(x)))
        for i in range(0, len(x), 256):
            idx = order[i:i + 256]
            logits = policy(x[idx])
            loss = loss_fn(logits.reshape(-1, 3), y[idx].reshape(-1))
            opt.zero_grad()
            loss.backward()
            opt.step()
    with torch.no_grad():
        accuracy = (policy(x).argmax(dim=2) == y).all(dim=1).float().mean().item()
    return loss.item(), accuracy


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--backend", default="xpbd", help="training and evaluation backend")
    p.add_argument("--steps", type=int, default=4000, help="environment steps of training, all rounds")
    p.add_argument("--rounds", type=int, default=4, help="DAgger rounds (round 0: the expert acts)")
    p.add_argument("--epochs", type=int, default=40, help="passes over the data after each round")
    p.add_argument("--episode-steps", type=int, default=400, help="episode limit while training")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="runs/xpbd-bc-seed0", help="run folder evaluate() writes")
    p.add_argument("--name", default="bc", help="the policy's name in the report")
    p.add_argument("--grid", default=None, help="NXxNY evaluation grid (default: the scene's 7x7)")
    p.add_argument("--eval-episode-steps", type=int, default=None,
                   help="evaluation episode limit (default: the scene's 2500)")
    args = p.parse_args()

    torch.manual_seed(args.seed)
    torch.set_num_threads(1)
    rng = np.random.default_rng(args.seed)
    env = retractbench.make("Retraction-v0", backend=args.backend, max_episode_steps=args.episode_steps,
                            measure_exposure=False)
    policy = Policy()
    data_obs, data_act = np.zeros((0, 12)), np.zeros((0, 3), dtype=np.int64)
    per_round = args.steps // args.rounds
    t0 = time.time()
    for r in range(args.rounds):
        obs, act, episodes, successes = collect(env, policy, per_round, rng, use_expert=(r == 0))
        data_obs, data_act = np.concatenate([data_obs, obs]), np.concatenate([data_act, act])
        loss, accuracy = train(policy, data_obs, data_act, args.epochs, rng)
        print(f"round {r}: {'expert' if r == 0 else 'policy'} acted {per_round} steps, "
              f"{successes}/{episodes} episodes succeeded; {len(data_obs)} labels, loss {loss:.3f}, "
              f"label accuracy {accuracy:.3f} ({time.time() - t0:.0f} s)", flush=True)

    result = retractbench.evaluate(policy.act, args.out, backend=args.backend, name=args.name, grid=args.grid,
                                   episode_steps=args.eval_episode_steps, seed=args.seed,
                                   train_steps=per_round * args.rounds,
                                   details={"example": "examples/bc_agent.py", "rounds": args.rounds,
                                            "epochs": args.epochs})
    print(f"{args.out}: ATE {result['ate']:.3f}, success {result['success_rate']:.2f}, "
          f"tears {result['tear_rate']:.2f} over {result['starts']} starts ({time.time() - t0:.0f} s)")


if __name__ == "__main__":
    main()
