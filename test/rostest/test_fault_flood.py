#!/usr/bin/python3
"""Fault: a second publisher floods arm/state_action with malformed messages (a state of the
wrong size, an empty one, NaN and Inf values) in the middle of an episode. Expected outcome
'counted_dropped_and_still_scoring': the recorder and the scoring node count and drop every
malformed message they receive, none reaches the bag (whole, only the bridge's steps), the
scoring node goes on scoring, and a later episode records normally. The recorder's counts are
exact: every malformed message sent is in rejected_wrong_size or rejected_non_finite and in the
episode's "refused" count (the flood is paced to stay inside the recorder's subscriber queue, so
that none is lost in transport; the scoring node's smaller queue may drop some, so its counts are
only checked to be positive)."""
import math
import time
import unittest

import rostest

from fault_common import FaultGraph, assert_kept_whole, graph, recorded_episode

FLOOD_MESSAGES = 1500  # of each kind: wrong-size ones (two shapes) and NaN/Inf ones
PACE_EVERY = 10  # rounds of four messages between pauses: at most ~4000 messages/s
PACE_S = 0.01
COUNT_TIMEOUT_S = 15.0


class Flood(unittest.TestCase):
    def test_counted_dropped_and_still_scoring(self):
        from synil.msg import StateAction
        g = FaultGraph("flood")
        try:
            _, recorder, scoring = g.start_live(scoring=True)
            state_dim, action_dim = g.dims
            pub = g.rospy.Publisher("/arm/state_action", StateAction, queue_size=10000)
            graph.wait_for(lambda: pub.get_num_connections() >= 3, 10.0,
                           "the flood publisher reaching the recorder and the scoring node")
            source = g.begin_episode(seed=1)
            time.sleep(0.5)
            sent = {"wrong_size": 0, "non_finite": 0}
            for i in range(FLOOD_MESSAGES):
                for kind in ("short", "empty", "nan", "inf"):
                    m = StateAction(episode_id=source, step=10**6 + i)
                    m.state = {"short": [0.0] * (state_dim - 1), "empty": []}.get(
                        kind, [0.0] * state_dim)
                    m.action = [0.0] * action_dim
                    if kind == "nan":
                        m.state[0] = math.nan
                    elif kind == "inf":
                        m.action[-1] = math.inf
                    pub.publish(m)
                    sent["non_finite" if kind in ("nan", "inf") else "wrong_size"] += 1
                if i % PACE_EVERY == 0:
                    time.sleep(PACE_S)
            # Every one counted by the recorder (its diagnostics come once a second).
            for key, kind in (("rejected_wrong_size", "wrong_size"),
                              ("rejected_non_finite", "non_finite")):
                try:
                    graph.wait_for(lambda key=key, kind=kind: float(
                        g.diagnostics.values("recorder:").get(key, -1)) >= sent[kind],
                        COUNT_TIMEOUT_S, "the recorder's %s reaching %d" % (key, sent[kind]))
                except TimeoutError:
                    pass  # the assertion below names the count reached
                self.assertEqual(g.diagnostic("recorder:", key), sent[kind], key)
            res = g.end_episode(source)
            steps, _ = assert_kept_whole(self, res)
            self.assertLess(max(steps), 10**6)
            refused = int(res.message.split(" malformed message(s) refused")[0].rsplit(", ", 1)[1])
            self.assertEqual(refused, sum(sent.values()), res.message)
            self.assertGreater(g.diagnostic("scoring:", "dropped_wrong_dimensions"), 0)
            self.assertGreater(g.diagnostic("scoring:", "dropped_non_finite"), 0)
            g.wait_scoring_goes_on(after="the flood")
            later = recorded_episode(g, seed=2, seconds=1.0)
            assert_kept_whole(self, later)
            self.assertIn(" 0 malformed message(s) refused", later.message)
            self.assertTrue(scoring.running() and recorder.running())
        finally:
            g.close()


if __name__ == "__main__":
    rostest.rosrun("synil", "fault_flood", Flood)
