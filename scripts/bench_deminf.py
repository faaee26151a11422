#!/usr/bin/env python3
"""DemInf's mutual_information scorer in synil (LibTorch, C++) and in PyTorch, on the same work.

The work (docs/peer_scorers.md): a beta-VAE for the states and one for the actions (2 x 512 ReLU
encoder and decoder, latent = columns - 1, KL weight 0.05, Adam 1e-4, batch 256 drawn with
replacement, a held-out check every 500 steps keeping the best weights), each trained exactly
--vae-steps steps; the encoder means of every sample; then DemInf's KSG score: 4 shuffled passes
cut into batches of 1024, in each batch the max-norm joint distance's k-th neighbour (k = 5, 6,
7) and the strict counts in each space, -mean_k [psi(n_s + 1) + psi(n_a + 1)], clipped at P1/P99,
standardised, averaged per episode. The PyTorch side is written as the reference (jax, pairwise
distance matrices per batch) computes it, in float64 for the KSG as synil does. Both run Debian's
torch 1.13 at the same thread count; the rounds interleave synil and PyTorch so a loaded machine
slows both alike.

usage: scripts/bench_deminf.py --synil-bin BUILD/synil_bench_deminf --input ARM_DEMOS
                               [--vae-steps 20000] [--rounds 1] [--threads 1] [--seed 0]
Prints each phase's CPU and wall seconds for both, their ratio (synil / PyTorch), and the total
beside the issue's 60 s goal. With --vae-steps below the scorer's own (the arm's run stopped at
22 500 + 17 500 steps) it also prints the VAE phases scaled to 20 000 steps each, marked as a
projection.
"""
import argparse
import copy
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import torch
from torch import nn

HIDDEN, BETA, LR, BATCH, EVAL_EVERY = 512, 0.05, 1e-4, 256, 500
KS, KSG_BATCH, REPEATS = (5, 6, 7), 1024, 4
GOAL_SECONDS, FULL_STEPS = 60.0, 20000


class Clock:
    def __init__(self):
        self.wall, self.cpu = time.perf_counter(), time.process_time()

    def lap(self):
        wall, cpu = time.perf_counter(), time.process_time()
        out = {"wall": wall - self.wall, "cpu": cpu - self.cpu}
        self.wall, self.cpu = wall, cpu
        return out


def mlp(inp, out):
    return nn.Sequential(nn.Linear(inp, HIDDEN), nn.ReLU(), nn.Linear(HIDDEN, HIDDEN), nn.ReLU(),
                         nn.Linear(HIDDEN, out))


def train_vae(train, held, steps, seed):
    """beta_vae.py's loss and synil's held-out rule; returns the encoder's mean function."""
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    mean = train.mean(0, keepdims=True)
    scale = train.std(0, keepdims=True)
    scale[scale <= 0] = 1.0
    x = torch.from_numpy(((train - mean) / scale).astype(np.float32))
    xh = torch.from_numpy(((held - mean) / scale).astype(np.float32))
    d, latent = x.shape[1], max(1, x.shape[1] - 1)
    enc, dec = mlp(d, 2 * latent), mlp(latent, d)
    params = list(enc.parameters()) + list(dec.parameters())
    opt = torch.optim.Adam(params, LR)

    def loss_of(xb, sample):
        mu, logvar = enc(xb).split(latent, 1)
        z = mu + (0.5 * logvar).exp() * torch.randn_like(mu) if sample else mu
        recon = (xb - dec(z)).square().sum(1).mean()
        kl = 0.5 * (-logvar - 1.0 + logvar.exp() + mu.square()).sum(1).mean()
        return recon + BETA * kl

    best, best_state = float("inf"), None
    for step in range(1, steps + 1):
        xb = x[torch.from_numpy(rng.integers(0, x.shape[0], BATCH))]
        loss = loss_of(xb, True)
        opt.zero_grad()
        loss.backward()
        opt.step()
        if step % EVAL_EVERY == 0 or step == steps:
            with torch.no_grad():
                held_loss = loss_of(xh, False).item()
            if held_loss < best:
                best, best_state = held_loss, copy.deepcopy((enc.state_dict(), dec.state_dict()))
    enc.load_state_dict(best_state[0])

    def encode(rows):
        with torch.no_grad():
            xs = torch.from_numpy(((rows - mean) / scale).astype(np.float32))
            return enc(xs)[:, :latent].double()

    return encode


def ksg_episode_scores(zs, za, episode_of, episodes, seed):
    n = zs.shape[0]
    b = min(KSG_BATCH, n)
    rng = np.random.default_rng(seed)
    stream = np.concatenate([rng.permutation(n) for _ in range(REPEATS)])
    scores, owners = [], []
    for start in range(0, len(stream) - b + 1, b):
        idx = torch.from_numpy(stream[start:start + b])
        x, y = zs[idx], za[idx]
        dx = torch.cdist(x, x, compute_mode="donot_use_mm_for_euclid_dist")
        dy = torch.cdist(y, y, compute_mode="donot_use_mm_for_euclid_dist")
        joint = torch.maximum(dx, dy)
        joint.fill_diagonal_(float("inf"))
        eps = joint.topk(max(KS), dim=1, largest=False).values  # sorted ascending
        s = torch.zeros(b, dtype=torch.float64)
        for k in KS:
            e = eps[:, k - 1:k]
            nx = (dx < e).sum(1)  # counts include the sample itself: n_x + 1
            ny = (dy < e).sum(1)
            s -= torch.special.digamma(nx.double()) + torch.special.digamma(ny.double())
        scores.append(s / len(KS))
        owners.append(episode_of[stream[start:start + b]])
    s = torch.cat(scores).numpy()
    s = np.clip(s, np.percentile(s, 1), np.percentile(s, 99))
    s = (s - s.mean()) / s.std()
    owner = np.concatenate(owners)
    return np.bincount(owner, s, episodes) / np.bincount(owner, minlength=episodes)


def pytorch_run(samples, state_dim, steps, seed):
    episode_of = samples[:, 0].astype(np.int64)
    held = samples[:, 1] > 0.5
    states, actions = samples[:, 2:2 + state_dim], samples[:, 2 + state_dim:]
    clock, phases = Clock(), {}
    enc_s = train_vae(states[~held], states[held], steps, seed)
    phases["state_vae"] = clock.lap()
    enc_a = train_vae(actions[~held], actions[held], steps, seed + 1)
    phases["action_vae"] = clock.lap()
    zs, za = enc_s(states), enc_a(actions)
    phases["encode"] = clock.lap()
    ksg_episode_scores(zs, za, episode_of, int(episode_of.max()) + 1, seed)
    phases["ksg"] = clock.lap()
    return phases


PHASES = ["state_vae", "action_vae", "encode", "ksg"]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--synil-bin", required=True)
    p.add_argument("--input", required=True, help="the dataset (e.g. the 300 arm demos)")
    p.add_argument("--vae-steps", type=int, default=FULL_STEPS)
    p.add_argument("--rounds", type=int, default=1)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--seed", type=int, default=0)
    a = p.parse_args()
    if not os.path.exists(a.input):
        sys.exit(f"bench_deminf: --input {a.input} does not exist (make demo records the arm demos)")
    torch.set_num_threads(a.threads)
    env = dict(os.environ, OMP_NUM_THREADS=str(a.threads), OPENBLAS_NUM_THREADS=str(a.threads))
    runs = {"synil": [], "PyTorch": []}
    with tempfile.TemporaryDirectory() as tmp:
        samples_path, samples, meta = os.path.join(tmp, "samples.f64"), None, None
        for r in range(a.rounds):
            cmd = [a.synil_bin, "--input", a.input, "--vae-steps", str(a.vae_steps), "--threads",
                   str(a.threads), "--seed", str(a.seed)]
            if samples is None:
                cmd += ["--write-samples", samples_path]
            out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env)
            meta = json.loads(out.stdout)
            runs["synil"].append({k: meta[k] for k in PHASES})
            if samples is None:
                cols = 2 + meta["state_dim"] + meta["action_dim"]
                samples = np.fromfile(samples_path, dtype="<f8").reshape(-1, cols)
            runs["PyTorch"].append(pytorch_run(samples, meta["state_dim"], a.vae_steps, a.seed))
            print(f"round {r + 1}/{a.rounds} done", file=sys.stderr)

    def med(side, phase, kind):
        return statistics.median(run[phase][kind] for run in runs[side])

    print(f"DemInf mutual_information on {meta['episodes']} episodes ({meta['samples']} samples, "
          f"state {meta['state_dim']}, action {meta['action_dim']}); VAEs {a.vae_steps} steps "
          f"each, batch {BATCH}; KSG k = 5, 6, 7, {meta['ksg_batches']} batches of "
          f"{meta['batch_size']}; {a.threads} thread(s); median of {a.rounds} interleaved "
          f"round(s); load average {os.getloadavg()[0]:.1f}")
    print(f"{'phase':<12}{'synil cpu s':>13}{'PyTorch cpu s':>15}{'ratio':>8}"
          f"{'synil wall s':>14}{'PyTorch wall s':>16}")
    total = {s: {"cpu": 0.0, "wall": 0.0} for s in runs}
    for ph in PHASES:
        v = {s: {k: med(s, ph, k) for k in ("cpu", "wall")} for s in runs}
        for s in runs:
            for k in ("cpu", "wall"):
                total[s][k] += v[s][k]
        print(f"{ph:<12}{v['synil']['cpu']:>13.2f}{v['PyTorch']['cpu']:>15.2f}"
              f"{v['synil']['cpu'] / v['PyTorch']['cpu']:>8.2f}{v['synil']['wall']:>14.2f}"
              f"{v['PyTorch']['wall']:>16.2f}")
    print(f"{'total':<12}{total['synil']['cpu']:>13.2f}{total['PyTorch']['cpu']:>15.2f}"
          f"{total['synil']['cpu'] / total['PyTorch']['cpu']:>8.2f}{total['synil']['wall']:>14.2f}"
          f"{total['PyTorch']['wall']:>16.2f}   (goal: {GOAL_SECONDS:.0f} s on 2 cores)")
    if a.vae_steps != FULL_STEPS:
        f = FULL_STEPS / a.vae_steps
        proj = {s: (med(s, "state_vae", "cpu") + med(s, "action_vae", "cpu")) * f +
                med(s, "encode", "cpu") + med(s, "ksg", "cpu") for s in runs}
        print(f"projection (VAE phases x {f:g} for {FULL_STEPS} steps each, not measured): "
              f"synil {proj['synil']:.0f} s CPU, PyTorch {proj['PyTorch']:.0f} s CPU, "
              f"ratio {proj['synil'] / proj['PyTorch']:.2f}")


if __name__ == "__main__":
    main()
