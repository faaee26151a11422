#!/usr/bin/python3
"""A 2-minute `make soak` as a functional check: the soak runs the whole live graph, writes its
CSV, PNG and verdict, and passes with generous bounds (RSS growth below 50 % after a 30-s
warm-up, no fd growth, every bag whole, every process alive, every reward request answered).
Latency is reported, not judged: no timing threshold here (the 30-minute run judges it)."""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import rostest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


class SoakShort(unittest.TestCase):
    def test_two_minute_soak_passes_with_generous_bounds(self):
        out = tempfile.mkdtemp(prefix="synil_soak_short_")
        try:
            bin_dir = subprocess.check_output(
                ["catkin_find", "--first-only", "--libexec", "synil"], text=True).strip()
            run = subprocess.run(
                [sys.executable, os.path.join(ROOT, "scripts", "soak", "soak.py"), "--minutes",
                 "2", "--warmup-minutes", "0.5", "--window-minutes", "0.5", "--episode-seconds",
                 "10", "--rss-growth", "0.5", "--latency-ratio", "0", "--out", out, "--bin",
                 bin_dir], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                timeout=360)
            with open(os.path.join(out, "verdict.json")) as f:
                verdict = json.load(f)
            failed = [c for c in verdict["checks"] if not c["pass"]]
            self.assertEqual(failed, [], run.stdout[-3000:])
            self.assertEqual(run.returncode, 0, run.stdout[-3000:])
            with open(os.path.join(out, "soak.csv")) as f:
                rows = list(csv.DictReader(f))
            self.assertGreaterEqual(len(rows), 11)  # every 10 s for 2 min
            self.assertGreater(int(rows[-1]["episodes"]), int(rows[0]["episodes"]))
            self.assertGreater(int(rows[-1]["bag_bytes"]), 0)
            self.assertTrue(all(int(r["scores_remote"]) > 0 and int(r["scores_nodelet"]) > 0
                                for r in rows[1:]))
            names = [c["name"] for c in verdict["checks"]]
            for process in ("arm_bridge", "recorder", "scoring", "nodelet_manager",
                            "reward_service"):
                self.assertIn("rss " + process, names)
                self.assertIn("fds " + process, names)
            self.assertGreater(os.path.getsize(os.path.join(out, "soak.png")), 10000)
            self.assertFalse(os.path.exists(os.path.join(out, "bags")))  # checked, then removed
        finally:
            shutil.rmtree(out, ignore_errors=True)


if __name__ == "__main__":
    rostest.rosrun("synil", "soak_short", SoakShort)
