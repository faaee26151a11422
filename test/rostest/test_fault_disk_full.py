#!/usr/bin/python3
"""Fault: the disk fills during recording (a 16 MiB tmpfs in a private mount namespace, filled by
another writer mid-episode). Expected outcome 'bag_closed_whole_and_marked_incomplete': a named
error in the log, the bag closed with the steps it has (whole, readable, metadata saying
'incomplete'), StopEpisode reporting the early close, the node still answering (StartEpisode
refused by name while the disk is full), and a later episode recording normally once there is
room again."""
import errno
import os
import time
import unittest

import rostest

from fault_common import (FaultGraph, assert_kept_whole, enter_mount_namespace, graph,
                          mount_tmpfs, recorded_episode)
from skip_marker import skip

MIB = 1024.0 * 1024.0


def fill(path):
    """Writes until the file system is full; returns the bytes written."""
    written = 0
    block = b"\0" * (256 * 1024)
    with open(path, "wb", buffering=0) as f:
        while True:
            try:
                written += f.write(block)
            except OSError as e:
                if e.errno != errno.ENOSPC:
                    raise
                return written


class DiskFull(unittest.TestCase):
    def test_bag_closed_whole_and_marked_incomplete(self):
        if not enter_mount_namespace():
            skip(self, "no private mount namespace here (unshare --mount refused)")
        g = FaultGraph("disk_full")
        try:
            bags = os.path.join(g.top, "bags")
            mount_tmpfs(bags, "16m")
            _, recorder, _ = g.start_live(min_free_bytes=8 * MIB, stop_free_bytes=2 * MIB,
                                          reserve_bytes=1 * MIB, chunk_kb=64)
            source = g.begin_episode(seed=1)
            time.sleep(1.0)
            filler = os.path.join(bags, "filler")
            fill(filler)
            graph.wait_for(lambda: "closed early" in recorder.output(), 10.0,
                           "the recorder closing the episode early")
            res = g.end_episode(source)
            self.assertFalse(res.success, res.message)
            self.assertTrue(res.kept, res.message)
            self.assertIn("closed early", res.message)
            self.assertEqual(graph.bag_problems(res.bag_path), [])
            steps, metadata = graph.read_bag(res.bag_path)
            self.assertGreater(len(steps), 50)
            self.assertIn("incomplete: ", metadata.task)
            self.assertIn("episode 1 closed early", recorder.output())
            # Still answering: a new episode is refused by name while the disk is full.
            start, _, _ = g.proxies()
            refused = start(operator_id="fault_test", task="arm_can", seed=2, first_step=0)
            self.assertFalse(refused.success)
            self.assertIn("refusing to start", refused.message)
            # Room again: a later episode records normally.
            os.remove(filler)
            later = recorded_episode(g, seed=3, seconds=1.0)
            self.assertEqual(assert_kept_whole(self, later)[1].task, "arm_can")
            # What was written before is still there.
            self.assertTrue(os.path.exists(res.bag_path))
            self.assertTrue(recorder.running())
        finally:
            g.close()


if __name__ == "__main__":
    rostest.rosrun("synil", "fault_disk_full", DiskFull)
