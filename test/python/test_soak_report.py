"""The soak's verdict (scripts/soak/report.py) on made-up samples: each check passes on a healthy
run and fails on the fault it is there for; percentiles as NumPy's."""
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "scripts", "soak"))
import report  # noqa: E402

LIMITS = {"warmup_s": 60.0, "window_s": 60.0, "rss_growth": 0.05, "latency_ratio": 1.5,
          "min_episodes": 2}


def samples(minutes=5, rss=lambda t: 30.0, fds=lambda t: 12):
    return [{"t_s": t, "rss_mib_rec": rss(t), "fds_rec": fds(t)}
            for t in np.arange(10.0, 60.0 * minutes + 1, 10.0)]


def latencies(first=0.002, last=0.002, minutes=5):
    rng = np.random.default_rng(0)
    out = []
    for t in np.arange(0.0, 60.0 * minutes, 0.01):
        scale = first if t < 150 else last
        out.append((t, scale * (1 + rng.random())))
    return {"remote": out}


def judge(s, lat, bags=None, limits=LIMITS):
    bags = {"a.bag": [], "b.bag": []} if bags is None else bags
    result = report.verdict(s, lat, bags, ["rec"], ["remote"], limits)
    return result, {c["name"]: c["pass"] for c in result["checks"]}


def test_percentile_matches_numpy():
    rng = np.random.default_rng(3)
    for n in (1, 2, 7, 100, 1001):
        v = rng.normal(size=n).tolist()
        for q in (0, 1, 50, 99, 100):
            assert report.percentile(v, q) == pytest.approx(np.percentile(v, q), abs=1e-12)
    assert report.percentile([], 50) is None


def test_a_healthy_run_passes():
    result, checks = judge(samples(), latencies())
    assert result["pass"], result
    assert set(checks) == {"rss rec", "fds rec", "latency remote", "bags"}


def test_rss_growth_after_the_warm_up_fails():
    # 30 MiB until the warm-up, then +10 % over the run: fails; a big start-up growth before
    # the warm-up does not count.
    _, checks = judge(samples(rss=lambda t: 30.0 + (3.0 * (t - 60) / 240 if t >= 60 else 0)),
                      latencies())
    assert not checks["rss rec"]
    _, checks = judge(samples(rss=lambda t: 10.0 if t < 60 else 30.0), latencies())
    assert checks["rss rec"]


def test_a_leaked_file_descriptor_fails():
    _, checks = judge(samples(fds=lambda t: 12 + int(t // 100)), latencies())
    assert not checks["fds rec"]


def test_latency_p99_ratio_is_judged_against_the_bound_or_only_reported():
    _, checks = judge(samples(), latencies(last=0.004))  # p99 doubles
    assert not checks["latency remote"]
    result, checks = judge(samples(), latencies(last=0.004), limits=dict(LIMITS, latency_ratio=None))
    assert checks["latency remote"]
    assert "not judged" in [c for c in result["checks"] if c["name"] == "latency remote"][0][
        "detail"]


def test_a_damaged_bag_or_too_few_episodes_fail():
    _, checks = judge(samples(), latencies(), bags={"a.bag": [], "b.bag": ["b.bag: unreadable"]})
    assert not checks["bags"]
    _, checks = judge(samples(), latencies(), bags={"a.bag": []})
    assert not checks["bags"]  # min_episodes 2


def test_markdown_names_every_check():
    result, _ = judge(samples(), latencies())
    md = report.verdict_markdown(result, "t")
    assert "**PASS**" in md
    for c in result["checks"]:
        assert "| %s |" % c["name"] in md
