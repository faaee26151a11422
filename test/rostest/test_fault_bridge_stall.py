#!/usr/bin/python3
"""Fault: the arm bridge stalls (SIGSTOP for 2 s, then SIGCONT) mid-episode. Expected outcome
'gap_counted_and_recording_goes_on': the recorder and the scoring node each count a stall of
about 2 s, the episode's bag is whole (no step is missing: the bridge froze, it did not skip),
the scoring node goes on scoring, and a later episode records normally."""
import signal
import time
import unittest

import rostest

from fault_common import FaultGraph, assert_kept_whole, graph, recorded_episode

STALL_S = 2.0


class BridgeStall(unittest.TestCase):
    def test_gap_counted_and_recording_goes_on(self):
        g = FaultGraph("bridge_stall")
        try:
            _, recorder, scoring = g.start_live(scoring=True)
            source = g.begin_episode(seed=1)
            time.sleep(1.0)
            g.bridge.signal(signal.SIGSTOP)
            time.sleep(STALL_S)
            g.bridge.signal(signal.SIGCONT)
            time.sleep(1.5)
            res = g.end_episode(source)
            assert_kept_whole(self, res)
            self.assertIn("1 stall(s)", res.message)
            graph.wait_for(lambda: g.diagnostics.values("recorder:").get("stalls") == "1", 5.0,
                           "the recorder's diagnostics counting the stall")
            self.assertGreater(g.diagnostic("recorder:", "stalled_seconds"), 0.8 * STALL_S)
            graph.wait_for(lambda: g.diagnostics.values("scoring:").get("stalls") == "1", 5.0,
                           "the scoring node's diagnostics counting the stall")
            self.assertGreater(g.diagnostic("scoring:", "stalled_seconds"), 0.8 * STALL_S)
            g.wait_scoring_goes_on(after="the stall")
            later = recorded_episode(g, seed=2, seconds=1.0)
            assert_kept_whole(self, later)
            self.assertIn("0 stall(s)", later.message)
            self.assertIn("a stall: counted", recorder.output())
            self.assertTrue(scoring.running() and recorder.running())
        finally:
            g.close()


if __name__ == "__main__":
    rostest.rosrun("synil", "fault_bridge_stall", BridgeStall)
