#!/usr/bin/python3
"""Fault: the master is killed mid-episode and started again. Expected outcome
'episode_goes_on_in_the_same_bag': the recorder keeps the open bag and goes on recording over
the connection already made, says so in its log, advertises its services to the new master, and
the episode closes whole (steps 0..T-1, nothing dropped) with the steps of the outage in it; a
later episode records normally."""
import time
import unittest

import rostest

from fault_common import FaultGraph, assert_kept_whole, recorded_episode

OUTAGE_S = 3.0


class MasterRestart(unittest.TestCase):
    def test_episode_goes_on_in_the_same_bag(self):
        g = FaultGraph("master_restart")
        try:
            _, recorder, _ = g.start_live()
            source = g.begin_episode(seed=1)
            time.sleep(1.0)
            g.master.kill()
            at_kill = g.last_step(source)
            time.sleep(OUTAGE_S)
            during = g.last_step(source) - at_kill
            self.assertGreater(during, 0.5 * OUTAGE_S * 100, "the stream stopped with the master")
            g.master.start()
            # The recorder's and the bridge's services, registered with the new master.
            g.wait_services("/recorder/start_episode", "/recorder/stop_episode", "/arm/reset",
                            timeout=15.0)
            time.sleep(0.5)
            res = g.end_episode(source)
            steps, metadata = assert_kept_whole(self, res)
            self.assertEqual(steps[0], 0)
            self.assertGreater(len(steps), at_kill + during)  # the outage is in the bag
            self.assertNotIn("interrupted", metadata.task)
            self.assertIn("1 master outage(s)", res.message)
            log = recorder.output()
            self.assertIn("does not answer", log)
            self.assertIn("services advertised again; episode 1 continues in the same bag", log)
            # A later episode, after the restart, records normally.
            later = recorded_episode(g, seed=2, seconds=1.0)
            assert_kept_whole(self, later)
            self.assertIn("0 master outage(s)", later.message)
            self.assertTrue(recorder.running())
        finally:
            g.close()


if __name__ == "__main__":
    rostest.rosrun("synil", "fault_master_restart", MasterRestart)
