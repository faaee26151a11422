#!/usr/bin/env python3
"""One IQL gradient step in synil (LibTorch, C++) and in PyTorch, side by side.

The PyTorch step is CORL's single-file IQL update with docs/method.md §6's settings: twin Q, V and a
Gaussian actor (mean through tanh, state-independent log-std clipped to [-5, 2]), all 2 x 256 ReLU
MLPs, Adam 3e-4, batch 256, expectile 0.7, beta 3, weight clip 100, gamma 0.99, Polyak 0.005,
cosine decay of the actor's learning rate; obs 23, act 7. Both use Debian's torch 1.13 backend.

usage: scripts/bench_iql.py --synil-bin BUILD/synil_bench_iql [--threads 1,2] [--steps 300]
Prints steps/s of each per thread count, the synil/PyTorch ratio, and synil's actor latency;
last the headline: synil on both cores (the Q update beside V + actor) against PyTorch at its
best thread count, and as a fraction of the 2-core floor (2 x the 1-thread SGEMM rate at the
step's shapes / the step's FLOPs).
"""
import copy
import time

import torch
from torch import nn

import bench_learner

STATE_DIM, ACTION_DIM, HIDDEN, BATCH = 23, 7, 256, 256
TRANSITIONS = 20000
LR, GAMMA, TAU, BETA, WEIGHT_CLIP, POLYAK = 3e-4, 0.99, 0.7, 3.0, 100.0, 0.005
LOG_STD_MIN, LOG_STD_MAX = -5.0, 2.0


def mlp(inp, out):
    return nn.Sequential(nn.Linear(inp, HIDDEN), nn.ReLU(), nn.Linear(HIDDEN, HIDDEN), nn.ReLU(),
                         nn.Linear(HIDDEN, out))


class Iql:
    def __init__(self, total_steps):
        self.q1, self.q2 = mlp(STATE_DIM + ACTION_DIM, 1), mlp(STATE_DIM + ACTION_DIM, 1)
        self.q1_t, self.q2_t = copy.deepcopy(self.q1).requires_grad_(False), copy.deepcopy(
            self.q2).requires_grad_(False)
        self.v = mlp(STATE_DIM, 1)
        self.actor = mlp(STATE_DIM, ACTION_DIM)
        self.log_std = nn.Parameter(torch.zeros(ACTION_DIM))
        self.q_opt = torch.optim.Adam(list(self.q1.parameters()) + list(self.q2.parameters()), LR)
        self.v_opt = torch.optim.Adam(self.v.parameters(), LR)
        self.a_opt = torch.optim.Adam(list(self.actor.parameters()) + [self.log_std], LR)
        self.a_sched = torch.optim.lr_scheduler.CosineAnnealingLR(self.a_opt, total_steps)

    def step(self, s, a, r, s2, d):
        sa = torch.cat([s, a], 1)
        with torch.no_grad():
            tq = torch.min(self.q1_t(sa), self.q2_t(sa)).squeeze(-1)
            next_v = self.v(s2).squeeze(-1)
        v = self.v(s).squeeze(-1)
        adv = tq - v
        v_loss = (torch.abs(TAU - (adv < 0).float()) * adv**2).mean()
        self.v_opt.zero_grad(set_to_none=True)
        v_loss.backward()
        self.v_opt.step()
        target = r + GAMMA * (1.0 - d) * next_v
        q_loss = 0.5 * (nn.functional.mse_loss(self.q1(sa).squeeze(-1), target) +
                        nn.functional.mse_loss(self.q2(sa).squeeze(-1), target))
        self.q_opt.zero_grad(set_to_none=True)
        q_loss.backward()
        self.q_opt.step()
        weights = torch.exp(BETA * adv.detach()).clamp(max=WEIGHT_CLIP)
        mean = torch.tanh(self.actor(s))
        std = torch.exp(self.log_std.clamp(LOG_STD_MIN, LOG_STD_MAX))
        log_prob = torch.distributions.Normal(mean, std).log_prob(a).sum(-1)
        a_loss = -(weights * log_prob).mean()
        self.a_opt.zero_grad(set_to_none=True)
        a_loss.backward()
        self.a_opt.step()
        self.a_sched.step()
        with torch.no_grad():
            for t, p in zip(list(self.q1_t.parameters()) + list(self.q2_t.parameters()),
                            list(self.q1.parameters()) + list(self.q2.parameters())):
                t.mul_(1.0 - POLYAK).add_(p, alpha=POLYAK)


def pytorch_steps_per_second(threads, steps, warmup):
    torch.set_num_threads(threads)
    torch.manual_seed(1)
    s, s2 = torch.randn(TRANSITIONS, STATE_DIM), torch.randn(TRANSITIONS, STATE_DIM)
    a = torch.tanh(torch.randn(TRANSITIONS, ACTION_DIM))
    r, d = torch.zeros(TRANSITIONS), torch.zeros(TRANSITIONS)
    iql = Iql(steps + warmup)
    for i in range(steps + warmup):
        if i == warmup:
            start = time.perf_counter()
        idx = torch.randint(0, TRANSITIONS, (BATCH,))
        iql.step(s[idx], a[idx], r[idx], s2[idx], d[idx])
    return steps / (time.perf_counter() - start)


def main():
    args = bench_learner.parse_args(__doc__, "synil_bench_iql")
    if args.pytorch_only:
        print(pytorch_steps_per_second(args.pytorch_only, args.steps, args.warmup))
        return
    results = bench_learner.synil_results(args)
    print(f"IQL gradient step: batch {BATCH}, obs {STATE_DIM}, act {ACTION_DIM}, "
          f"2 x {HIDDEN} ReLU; torch {torch.__version__}; {args.steps} timed steps")
    _, pytorch = bench_learner.thread_table(args, results, __file__)
    parallel = results["synil_steps_per_s_parallel"]
    print(f"synil with the Q update beside V + actor (2 threads, 1 intra-op each): "
          f"{parallel:.1f} steps/s")
    print(f"synil actor inference (Policy::act): p50 {results['inference_p50_us']:.1f} us, "
          f"p99 {results['inference_p99_us']:.1f} us per action")
    floor = bench_learner.floor_line(results, "step")
    best = max(pytorch, key=pytorch.get)
    print(f"IQL on 2 cores: synil {parallel:.1f} steps/s = {parallel / pytorch[best]:.2f}x PyTorch "
          f"at its best ({best} thread(s), {pytorch[best]:.1f} steps/s) = "
          f"{parallel / floor:.2f} of the 2-core floor")

if __name__ == "__main__":
    main()
