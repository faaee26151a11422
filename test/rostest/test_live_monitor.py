#!/usr/bin/python3
"""scripts/live_monitor on a played stream: test/data/scoring_demo_ep1.bag through `rosbag play`
into the scoring node (with test/data/scoring_reference.csv as reference). Piped (not a terminal),
the monitor prints one plain line per window; `--count` makes it exit. Every line must carry the
window's score, its percentile among the reference's valid windows (counted here by hand), the
grade that percentile gives (bottom / top 10 %), no drops and a latency figure; `--once` prints a
single summary line; `--help` documents the options."""
import csv
import os
import re
import subprocess
import sys
import tempfile
import time
import unittest
import xmlrpc.client

import rosgraph
import rostest

ROOT = os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..")
MONITOR = os.path.join(ROOT, "scripts", "live_monitor")
BAG = os.path.join(ROOT, "test", "data", "scoring_demo_ep1.bag")
REFERENCE = os.path.join(ROOT, "test", "data", "scoring_reference.csv")
WINDOWS = 61  # 70 samples, H = 10, S = 1
LINE = re.compile(r"^episode=(\d+) window=(\d+) valid=([01]) xi=(\S+) p=(\S+) grade=(\S+) "
                  r"latency_ms=(\S+) dropped=(\d+) invalid_windows=(\S+) windows=(\d+) "
                  r"spark=\[(.*)\]$")


def reference_scores():
    with open(REFERENCE) as f:
        return [float(r["score"]) for r in csv.DictReader(f) if r["valid"] == "1"]


def hand_percentile(ref, score):
    below = sum(1 for r in ref if r < score)
    equal = sum(1 for r in ref if r == score)
    return 100.0 * (below + 0.5 * equal) / len(ref)


def subscribers(topic):
    master = rosgraph.Master("/test_live_monitor")
    for name, nodes in master.getSystemState()[1]:
        if name == topic:
            return [n for n in nodes if n.startswith("/live_monitor")]
    return []


def connected_subscribers(node, topic):
    """Outbound connections of `node` on `topic`, from its own bus info: a subscriber the master
    lists may not be connected yet, and what it misses before then is lost."""
    uri = rosgraph.Master("/test_live_monitor").lookupNode(node)
    code, _, info = xmlrpc.client.ServerProxy(uri).getBusInfo("/test_live_monitor")
    if code != 1:
        return 0
    return sum(1 for c in info if c[2] == "o" and c[4] == topic)


def wait_for(condition, seconds):
    deadline = time.monotonic() + seconds
    while not condition() and time.monotonic() < deadline:
        time.sleep(0.2)
    return condition()


class LiveMonitorTest(unittest.TestCase):
    def test_help(self):
        out = subprocess.run([sys.executable, MONITOR, "--help"], capture_output=True, text=True)
        self.assertEqual(out.returncode, 0, out.stderr)
        for option in ("--once", "--count", "--plain", "Ctrl-C"):
            self.assertIn(option, out.stdout)

    def test_played_stream(self):
        ref = reference_scores()
        self.assertEqual(len(ref), 9)
        with tempfile.TemporaryDirectory(prefix="synil_monitor") as tmp:
            outs = [open(os.path.join(tmp, n), "w+") for n in ("lines.txt", "once.txt")]
            errs = [open(os.path.join(tmp, n), "w+") for n in ("lines.err", "once.err")]
            monitors = [
                subprocess.Popen([sys.executable, MONITOR, "--count", str(WINDOWS), "--timeout",
                                  "90"], stdout=outs[0], stderr=errs[0]),
                subprocess.Popen([sys.executable, MONITOR, "--once", "--timeout", "90"],
                                 stdout=outs[1], stderr=errs[1]),
            ]
            self.assertTrue(wait_for(lambda: len(subscribers("/synergy_score")) == 2, 60),
                            "monitors not subscribed")
            self.assertTrue(wait_for(
                lambda: connected_subscribers("/scoring", "/synergy_score") >= 2, 60),
                "monitors not connected to the scoring node")
            # The player waits until the scoring node is connected: samples played before then
            # are lost and the monitor would wait for windows that never come.
            subprocess.run(["rosbag", "play", "--quiet", "--wait-for-subscribers", BAG,
                            "--topics", "/arm/state_action"], check=True, timeout=120)
            for m in monitors:
                self.assertEqual(m.wait(timeout=120), 0)
            for f in outs + errs:
                f.seek(0)
            lines = outs[0].read().splitlines()
            once = outs[1].read().splitlines()
            stderr = errs[0].read()
        self.assertEqual(len(lines), WINDOWS, stderr)
        seen_grades = set()
        for number, line in enumerate(lines, 1):
            m = LINE.match(line)
            self.assertIsNotNone(m, line)
            (episode, window, valid, xi, p, grade, latency, dropped, _, windows,
             spark) = m.groups()
            self.assertEqual(int(windows), number)
            self.assertEqual(int(window), number - 1)
            self.assertEqual(int(dropped), 0)
            float(latency)  # a number (a played bag's age: not checked)
            self.assertLessEqual(len(spark), 60)
            if valid == "0":
                self.assertEqual(p, "nan")
                self.assertEqual(grade, "-")
                continue
            expected = hand_percentile(ref, float(xi))
            self.assertAlmostEqual(float(p), expected, delta=0.051, msg=line)
            self.assertEqual(grade, "low" if expected < 10 else "high" if expected > 90
                             else "middle", line)
            seen_grades.add(grade)
        self.assertGreaterEqual(len(seen_grades), 2)
        self.assertEqual(len(once), 1, once)
        self.assertIsNotNone(LINE.match(once[0]), once[0])


if __name__ == "__main__":
    rostest.rosrun("synil", "test_live_monitor", LiveMonitorTest)
