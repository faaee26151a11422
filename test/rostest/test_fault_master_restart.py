#!/usr/bin/python3
"""Fault: the master is killed mid-episode and started again. Expected outcome
'episode_goes_on_in_the_same_bag': the recorder keeps the open bag and goes on recording over
the connection already made, says so in its log, advertises its services to the new master, and
the episode closes whole (steps 0..T-1, nothing dropped) with the steps of the outage in it; a
later episode records normally. The topics are registered with the new master too: a subscriber
started after the restart receives the bridge's stream, and a publisher started after it reaches
the recorder's subscription (every one of its messages counted by the recorder)."""
import os
import subprocess
import sys
import time
import unittest

import rostest

from fault_common import FaultGraph, assert_kept_whole, graph, recorded_episode

OUTAGE_S = 3.0
PROBE_MESSAGES = 20
PROBE_TIMEOUT_S = 20.0

# Fresh processes, so that they know only the new master: one subscribes to arm/state_action and
# prints how many messages it got; the other publishes PROBE_MESSAGES well-formed samples of a
# foreign episode once a subscriber is connected (the recorder counts them outside its episode).
SUBSCRIBER = """
import sys, time, rospy
from synil.msg import StateAction
rospy.init_node("restart_probe_subscriber", anonymous=True, disable_signals=True)
got = []
rospy.Subscriber("/arm/state_action", StateAction, lambda m: got.append(m.step))
deadline = time.time() + float(sys.argv[1])
while time.time() < deadline and len(got) < 10:
    time.sleep(0.05)
print(len(got))
"""
PUBLISHER = """
import sys, time, rospy
from synil.msg import StateAction
rospy.init_node("restart_probe_publisher", anonymous=True, disable_signals=True)
pub = rospy.Publisher("/arm/state_action", StateAction, queue_size=100)
deadline = time.time() + float(sys.argv[1])
while time.time() < deadline and pub.get_num_connections() < 1:
    time.sleep(0.05)
if pub.get_num_connections() < 1:
    sys.exit("no subscriber of /arm/state_action reached through the new master")
time.sleep(0.5)
episode, state_dim, action_dim, count = (int(a) for a in sys.argv[2:6])
for i in range(count):
    pub.publish(StateAction(episode_id=episode, step=10**6 + i, state=[0.0] * state_dim,
                            action=[0.0] * action_dim))
    time.sleep(0.01)
time.sleep(0.5)
"""


def probe(program, *args):
    result = subprocess.run([sys.executable, "-c", program, str(PROBE_TIMEOUT_S)] +
                            [str(a) for a in args], capture_output=True, text=True,
                            env=dict(os.environ), timeout=PROBE_TIMEOUT_S + 30)
    if result.returncode != 0:
        raise AssertionError("probe failed: " + result.stdout + result.stderr)
    return result.stdout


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
            # Topics registered again: the bridge's publication and the recorder's subscription.
            self.assertGreaterEqual(int(probe(SUBSCRIBER).split()[-1]), 10,
                                    "a subscriber started after the restart got no stream")
            outside = g.diagnostic("recorder:", "messages_outside_episodes")
            state_dim, action_dim = g.dims
            probe(PUBLISHER, source + 1000, state_dim, action_dim, PROBE_MESSAGES)
            graph.wait_for(lambda: float(g.diagnostics.values("recorder:")[
                "messages_outside_episodes"]) >= outside + PROBE_MESSAGES, 10.0,
                "the recorder counting the new publisher's messages")
            self.assertEqual(g.diagnostic("recorder:", "messages_outside_episodes"),
                             outside + PROBE_MESSAGES)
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
