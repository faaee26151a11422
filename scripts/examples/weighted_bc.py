#!/usr/bin/env python3
"""Synergy-weighted behaviour cloning next to plain BC: an example of synil's Python binding in a
PyTorch training loop (docs/python.md). An example, not a benchmark: no claim rests on it.

Each step of a demonstration gets the mean synergy score xi of the windows that contain it
(synil.score with the dataset's normalisation statistics); xi is z-scored over all valid windows
and the step's sample weight is exp(beta * z), rescaled to mean 1. Plain BC is the same loop with
every weight 1, from the same initial network and the same batches. Both fit a small MLP
state -> action by (weighted) mean squared error and are compared on held-out episodes.

  scripts/make_example_dataset.py --output /tmp/demos.csv
  scripts/examples/weighted_bc.py --input /tmp/demos.csv
"""
import argparse
import sys
import time

import numpy as np
import torch

import synil


def step_weights(episodes, stats, horizon, stride, eta, beta):
    """Per-step weights exp(beta * z(xi)), z over every valid window of the dataset."""
    per_episode = []
    for e in episodes:
        rows = np.hstack([e["states"], e["actions"]])
        per_episode.append(synil.score(rows, horizon, stride, eta, stats))
    valid_xi = np.concatenate([s["score"][s["valid"]] for s in per_episode])
    if len(valid_xi) < 2:
        sys.exit("error: fewer than two valid windows: nothing to weigh by")
    mean, std = valid_xi.mean(), max(valid_xi.std(), 1e-12)
    weights = []
    for e, s in zip(episodes, per_episode):
        total = np.zeros(len(e["states"]))
        count = np.zeros(len(e["states"]))
        for start, valid, xi in zip(s["window_start"], s["valid"], s["score"]):
            if valid:
                total[start:start + horizon] += (xi - mean) / std
                count[start:start + horizon] += 1
        # A step in no valid window (the tail past the last window, a still stretch) stays at z = 0.
        z = np.divide(total, count, out=np.zeros_like(total), where=count > 0)
        weights.append(np.exp(beta * z))
    return weights


def train(states, actions, weights, args):
    torch.manual_seed(args.seed)  # the same initial network and batches for both runs
    net = torch.nn.Sequential(torch.nn.Linear(states.shape[1], args.hidden), torch.nn.ReLU(),
                              torch.nn.Linear(args.hidden, args.hidden), torch.nn.ReLU(),
                              torch.nn.Linear(args.hidden, actions.shape[1]))
    optimiser = torch.optim.Adam(net.parameters(), lr=args.lr)
    generator = torch.Generator().manual_seed(args.seed)
    for _ in range(args.epochs):
        order = torch.randperm(len(states), generator=generator)
        for begin in range(0, len(states), args.batch):
            batch = order[begin:begin + args.batch]
            error = ((net(states[batch]) - actions[batch]) ** 2).mean(dim=1)
            loss = (weights[batch] * error).sum() / weights[batch].sum()
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
    return net


def held_out_mse(net, states, actions):
    with torch.no_grad():
        return float(((net(states) - actions) ** 2).mean())


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--input", required=True, help="any dataset synil_score reads")
    parser.add_argument("--format", default="auto")
    parser.add_argument("--horizon", type=int, default=20)
    parser.add_argument("--stride", type=int, default=None, help="default: the horizon")
    parser.add_argument("--eta", type=float, default=0.05)
    parser.add_argument("--beta", type=float, default=1.0, help="weight = exp(beta * z(xi))")
    parser.add_argument("--epochs", type=int, default=30)
    parser.add_argument("--batch", type=int, default=256)
    parser.add_argument("--hidden", type=int, default=64)
    parser.add_argument("--lr", type=float, default=1e-3)
    parser.add_argument("--held-out", type=float, default=0.2, help="share of the episodes")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    start = time.perf_counter()

    data = synil.load_dataset(args.input, format=args.format)
    episodes = data["episodes"]
    rng = np.random.default_rng(args.seed)
    order = rng.permutation(len(episodes))
    held = max(1, int(round(args.held_out * len(episodes))))
    if len(episodes) < 2:
        sys.exit(f"error: {args.input}: needs at least 2 episodes (train and held out)")
    test_eps = [episodes[i] for i in order[:held]]
    train_eps = [episodes[i] for i in order[held:]]
    stats = synil.NormalizationStats.fit(train_eps)
    stride = args.stride or args.horizon
    weights = step_weights(train_eps, stats, args.horizon, stride, args.eta, args.beta)

    def tensors(eps):
        # The policy sees normalised states and predicts normalised actions.
        rows = stats.normalize(np.vstack([np.hstack([e["states"], e["actions"]]) for e in eps]))
        s, a = rows[:, :data["state_dim"]], rows[:, data["state_dim"]:]
        return torch.tensor(s, dtype=torch.float32), torch.tensor(a, dtype=torch.float32)

    s_train, a_train = tensors(train_eps)
    s_test, a_test = tensors(test_eps)
    w = np.concatenate(weights)
    w_synergy = torch.tensor(w / w.mean(), dtype=torch.float32)
    w_plain = torch.ones_like(w_synergy)

    print(f"weighted_bc: synil {synil.__version__}, {args.input}: {len(train_eps)} training "
          f"episodes ({len(s_train)} steps), {len(test_eps)} held out ({len(s_test)} steps)")
    print(f"synergy weights exp({args.beta:g} * z(xi)), H {args.horizon}, S {stride}, eta "
          f"{args.eta:g}: min {w_synergy.min():.3f}, max {w_synergy.max():.3f} (mean 1)")
    tiers = sorted({e["tier"] for e in train_eps if e["tier"]})
    by_tier = {}
    for e, ew in zip(train_eps, weights):
        by_tier.setdefault(e["tier"], []).append(ew / w.mean())
    for tier in tiers:
        print(f"  mean weight of tier '{tier}': {np.concatenate(by_tier[tier]).mean():.3f}")

    results = {}
    for name, sample_weights in (("plain BC", w_plain), ("synergy-weighted BC", w_synergy)):
        net = train(s_train, a_train, sample_weights, args)
        results[name] = held_out_mse(net, s_test, a_test)
    for name, mse in results.items():
        print(f"{name:>20}: held-out action MSE (normalised units) {mse:.5f}")
    print(f"{args.epochs} epochs each, seed {args.seed}, {time.perf_counter() - start:.1f} s "
          "(an example, not a benchmark)")


if __name__ == "__main__":
    try:
        main()
    except synil.InputError as error:  # names the file, episode, step or field
        sys.exit(f"error: {error}")
