#!/usr/bin/env python3
"""One SAC update in synil (LibTorch, C++) and in PyTorch, side by side.

The PyTorch update is the standard SAC with automatic temperature (Haarnoja et al. 2018, "Soft
Actor-Critic Algorithms and Applications"; as SpinningUp and rlkit write it), at the sizes of
synil's D4RL behaviour runs (docs/d4rl.md "SAC behaviour data"): twin Q networks with Polyak
targets, a tanh-Gaussian actor whose MLP outputs mean and log std (clamped to [-20, 2]), a
learned log alpha aiming at entropy -dim(a); all 2 x 256 ReLU MLPs, Adam 3e-4, batch 256, gamma
0.99, Polyak 0.005; hopper's obs 11 and act 3. Both use Debian's torch 1.13 backend.

usage: scripts/bench_sac.py --synil-bin BUILD/synil_bench_sac [--threads 1,2] [--steps 300]
Prints steps/s of each per thread count and the synil/PyTorch ratio; last the headline: synil
at its best thread count against PyTorch at its best, and as a fraction of the 2-core floor
(2 x the 1-thread SGEMM rate at the hidden layers' shape / the update's FLOPs).
"""
import copy
import math
import time

import torch
from torch import nn

import bench_learner

STATE_DIM, ACTION_DIM, HIDDEN, BATCH = 11, 3, 256, 256
BATCHES = 64
LR, GAMMA, POLYAK = 3e-4, 0.99, 0.005
LOG_STD_MIN, LOG_STD_MAX = -20.0, 2.0


def mlp(inp, out):
    return nn.Sequential(nn.Linear(inp, HIDDEN), nn.ReLU(), nn.Linear(HIDDEN, HIDDEN), nn.ReLU(),
                         nn.Linear(HIDDEN, out))


class Sac:
    def __init__(self):
        self.actor = mlp(STATE_DIM, 2 * ACTION_DIM)
        self.q1, self.q2 = mlp(STATE_DIM + ACTION_DIM, 1), mlp(STATE_DIM + ACTION_DIM, 1)
        self.q1_t = copy.deepcopy(self.q1).requires_grad_(False)
        self.q2_t = copy.deepcopy(self.q2).requires_grad_(False)
        self.log_alpha = torch.zeros(1, requires_grad=True)
        self.target_entropy = -float(ACTION_DIM)
        self.pi_opt = torch.optim.Adam(self.actor.parameters(), LR)
        self.q_opt = torch.optim.Adam(list(self.q1.parameters()) + list(self.q2.parameters()), LR)
        self.alpha_opt = torch.optim.Adam([self.log_alpha], LR)

    def pi(self, s):
        """a = tanh(u), u ~ N(mean, std) reparameterised, and log pi(a|s) with the tanh Jacobian."""
        mean, log_std = self.actor(s).chunk(2, dim=-1)
        log_std = log_std.clamp(LOG_STD_MIN, LOG_STD_MAX)
        dist = torch.distributions.Normal(mean, log_std.exp())
        u = dist.rsample()
        log_pi = dist.log_prob(u).sum(-1)
        log_pi = log_pi - (2.0 * (math.log(2.0) - u - nn.functional.softplus(-2.0 * u))).sum(-1)
        return torch.tanh(u), log_pi

    def update(self, s, a, r, s2, d):
        alpha = self.log_alpha.exp().detach()
        # Critics towards the soft Bellman target.
        with torch.no_grad():
            a2, log_pi2 = self.pi(s2)
            s2a2 = torch.cat([s2, a2], 1)
            q_t = torch.min(self.q1_t(s2a2), self.q2_t(s2a2)).squeeze(-1)
            target = r + GAMMA * (1.0 - d) * (q_t - alpha * log_pi2)
        sa = torch.cat([s, a], 1)
        q_loss = (nn.functional.mse_loss(self.q1(sa).squeeze(-1), target) +
                  nn.functional.mse_loss(self.q2(sa).squeeze(-1), target))
        self.q_opt.zero_grad(set_to_none=True)
        q_loss.backward()
        self.q_opt.step()
        # Actor: alpha log pi - min Q at a fresh reparameterised action (critics frozen).
        for p in list(self.q1.parameters()) + list(self.q2.parameters()):
            p.requires_grad_(False)
        a_new, log_pi = self.pi(s)
        sa_new = torch.cat([s, a_new], 1)
        pi_loss = (alpha * log_pi - torch.min(self.q1(sa_new), self.q2(sa_new)).squeeze(-1)).mean()
        self.pi_opt.zero_grad(set_to_none=True)
        pi_loss.backward()
        self.pi_opt.step()
        for p in list(self.q1.parameters()) + list(self.q2.parameters()):
            p.requires_grad_(True)
        # Temperature towards the target entropy.
        alpha_loss = -(self.log_alpha * (log_pi.detach() + self.target_entropy)).mean()
        self.alpha_opt.zero_grad(set_to_none=True)
        alpha_loss.backward()
        self.alpha_opt.step()
        with torch.no_grad():
            for t, p in zip(list(self.q1_t.parameters()) + list(self.q2_t.parameters()),
                            list(self.q1.parameters()) + list(self.q2.parameters())):
                t.mul_(1.0 - POLYAK).add_(p, alpha=POLYAK)


def pytorch_steps_per_second(threads, steps, warmup):
    torch.set_num_threads(threads)
    torch.manual_seed(1)
    batches = [(torch.randn(BATCH, STATE_DIM), torch.tanh(torch.randn(BATCH, ACTION_DIM)),
                torch.randn(BATCH), torch.randn(BATCH, STATE_DIM), torch.zeros(BATCH))
               for _ in range(BATCHES)]
    sac = Sac()
    for i in range(steps + warmup):
        if i == warmup:
            start = time.perf_counter()
        sac.update(*batches[i % BATCHES])
    return steps / (time.perf_counter() - start)


def main():
    args = bench_learner.parse_args(__doc__, "synil_bench_sac")
    if args.pytorch_only:
        print(pytorch_steps_per_second(args.pytorch_only, args.steps, args.warmup))
        return
    results = bench_learner.synil_results(args)
    print(f"SAC update: batch {BATCH}, obs {STATE_DIM}, act {ACTION_DIM}, 2 x {HIDDEN} ReLU; "
          f"torch {torch.__version__}; {args.steps} timed steps")
    ours, pytorch = bench_learner.thread_table(args, results, __file__)
    floor = bench_learner.floor_line(results, "update")
    mine, best = max(ours, key=ours.get), max(pytorch, key=pytorch.get)
    print(f"SAC on 2 cores: synil {ours[mine]:.1f} steps/s ({mine} thread(s)) = "
          f"{ours[mine] / pytorch[best]:.2f}x PyTorch at its best ({best} thread(s), "
          f"{pytorch[best]:.1f} steps/s) = {ours[mine] / floor:.2f} of the 2-core floor")

if __name__ == "__main__":
    main()
