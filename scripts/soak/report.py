"""The soak's report: the samples as CSV, a PNG of RSS and latency against time, and the verdict.
Pure functions of the samples (no ROS), so that the verdict is checked on made-up numbers
(test/python/test_soak_report.py)."""
import csv
import json


def percentile(values, q):
    """The q-th percentile (0..100) by linear interpolation between order statistics (NumPy's
    default), or None without values."""
    if not values:
        return None
    v = sorted(values)
    pos = (len(v) - 1) * q / 100.0
    lo = int(pos)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (pos - lo)


def write_csv(path, rows):
    """rows: dicts with the same keys; written in the first row's key order."""
    if not rows:
        raise ValueError("%s: no samples to write" % path)
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)


def rss_growth(samples, process, warmup_s):
    """(base, last, relative growth) of a process's RSS: the first sample at or after the warm-up
    against the last one. None when no sample follows the warm-up."""
    after = [s for s in samples if s["t_s"] >= warmup_s and s.get("rss_mib_" + process)]
    if len(after) < 2:
        return None
    base, last = after[0]["rss_mib_" + process], after[-1]["rss_mib_" + process]
    return base, last, (last - base) / base


def fd_growth(samples, process, warmup_s, window_s):
    """(most open fds in the first window after the warm-up, most in the last window)."""
    key = "fds_" + process
    end = max(s["t_s"] for s in samples)
    first = [s[key] for s in samples if warmup_s <= s["t_s"] < warmup_s + window_s and key in s]
    last = [s[key] for s in samples if s["t_s"] > end - window_s and key in s]
    if not first or not last:
        return None
    return max(first), max(last)


def verdict(samples, latencies, bags, processes, scorers, limits):
    """The soak's judgement.

    samples: the 10-s rows (dicts with t_s, rss_mib_<p>, fds_<p>, ...); latencies: {scorer:
    [(t_s, seconds), ...]} every score's input-to-score latency; bags: {path: [problems]};
    limits: warmup_s, window_s, rss_growth (relative bound), latency_ratio (bound, or None: not
    judged), min_episodes. Returns {"pass": bool, "checks": [{name, pass, detail}]}."""
    checks = []

    def check(name, ok, detail):
        checks.append({"name": name, "pass": bool(ok), "detail": detail})

    warmup, window = limits["warmup_s"], limits["window_s"]
    for p in processes:
        g = rss_growth(samples, p, warmup)
        if g is None:
            check("rss " + p, False, "no RSS samples after the %.0f s warm-up" % warmup)
        else:
            check("rss " + p, g[2] < limits["rss_growth"],
                  "%.1f -> %.1f MiB after the warm-up: %+.1f %% (bound %.0f %%)"
                  % (g[0], g[1], 100 * g[2], 100 * limits["rss_growth"]))
        f = fd_growth(samples, p, warmup, window)
        if f is None:
            check("fds " + p, False, "no fd samples in the first or last window")
        else:
            check("fds " + p, f[1] <= f[0],
                  "at most %d open in the first window after the warm-up, %d in the last"
                  % f)
    end = max(s["t_s"] for s in samples)
    for scorer in scorers:
        values = latencies.get(scorer, [])
        first = [v for t, v in values if t < window]
        last = [v for t, v in values if t > end - window]
        p99_first, p99_last = percentile(first, 99), percentile(last, 99)
        if p99_first is None or p99_last is None:
            check("latency " + scorer, False, "no scores in the first or the last window")
            continue
        detail = "p99 %.2f ms in the first %.0f s, %.2f ms in the last: x%.2f" % (
            1e3 * p99_first, window, 1e3 * p99_last, p99_last / p99_first)
        if limits.get("latency_ratio") is None:
            check("latency " + scorer, True, detail + " (not judged)")
        else:
            check("latency " + scorer, p99_last <= limits["latency_ratio"] * p99_first,
                  detail + " (bound x%.2f)" % limits["latency_ratio"])
    bad = {path: problems for path, problems in bags.items() if problems}
    check("bags", not bad and len(bags) >= limits["min_episodes"],
          "%d bag(s), %d whole or with every loss counted%s"
          % (len(bags), len(bags) - len(bad),
             "".join("; " + "; ".join(p) for p in bad.values())))
    return {"pass": all(c["pass"] for c in checks), "checks": checks}


def verdict_markdown(result, title):
    lines = ["# " + title, "", "**%s**" % ("PASS" if result["pass"] else "FAIL"), "",
             "| check | verdict | detail |", "|---|---|---|"]
    for c in result["checks"]:
        lines.append("| %s | %s | %s |" % (c["name"], "pass" if c["pass"] else "FAIL",
                                           c["detail"]))
    return "\n".join(lines) + "\n"


def write_verdict(result, json_path, md_path, title):
    with open(json_path, "w") as f:
        json.dump(result, f, indent=2)
    with open(md_path, "w") as f:
        f.write(verdict_markdown(result, title))


def plot(samples, processes, scorers, png_path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t = [s["t_s"] / 60.0 for s in samples]
    fig, (ax_rss, ax_lat) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for p in processes:
        ax_rss.plot(t, [s.get("rss_mib_" + p) for s in samples], label=p)
    ax_rss.set_yscale("log")
    ax_rss.set_ylabel("RSS [MiB], log scale")
    ax_rss.legend(fontsize=8, ncol=3)
    ax_rss.grid(alpha=0.3)
    for scorer in scorers:
        ax_lat.plot(t, [s.get("latency_p99_ms_" + scorer) for s in samples],
                    label=scorer + " p99")
        ax_lat.plot(t, [s.get("latency_p50_ms_" + scorer) for s in samples], "--",
                    label=scorer + " p50")
    ax_lat.set_ylabel("scoring latency [ms]")
    ax_lat.set_xlabel("time [min]")
    ax_lat.legend(fontsize=8, ncol=2)
    ax_lat.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)
    plt.close(fig)
