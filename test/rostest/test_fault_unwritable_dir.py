#!/usr/bin/python3
"""Fault: the bag directory cannot be written. Expected outcome 'fatal_named_error_at_start': the
recorder exits non-zero at start, before it offers any service, with an error naming the
directory and the reason; for a path under a plain file (cannot be created) and for a read-only
file system (a read-only tmpfs in a private mount namespace)."""
import os
import unittest

import rostest

from fault_common import FaultGraph, enter_mount_namespace, graph, mount_tmpfs

EXIT_TIMEOUT_S = 15.0


class UnwritableDirectory(unittest.TestCase):
    def expect_fatal(self, g, name, directory, reason):
        recorder = g.start("recorder", name, {"directory": directory, "min_free_bytes": 0.0})
        graph.wait_for(lambda: not recorder.running(), EXIT_TIMEOUT_S, name + " exiting")
        self.assertNotEqual(recorder.process.returncode, 0)
        out = recorder.output()
        self.assertIn(directory, out)
        self.assertIn(reason, out)
        self.assertIsNone(g.master.service_uri("/%s/start_episode" % name))
        self.assertIsNone(g.master.service_uri("/recorder/start_episode"))

    def test_fatal_named_error_at_start(self):
        in_namespace = enter_mount_namespace()
        g = FaultGraph("unwritable_dir")
        try:
            plain = os.path.join(g.top, "plain_file")
            open(plain, "w").close()
            self.expect_fatal(g, "recorder_enotdir", os.path.join(plain, "bags"),
                              "cannot create it")
            if not in_namespace:
                self.skipTest("no private mount namespace here: the read-only case not run")
            read_only = os.path.join(g.top, "read_only")
            mount_tmpfs(read_only, "1m", read_only=True)
            self.expect_fatal(g, "recorder_read_only", read_only,
                              "cannot write in this directory: Read-only file system")
        finally:
            g.close()


if __name__ == "__main__":
    rostest.rosrun("synil", "fault_unwritable_dir", UnwritableDirectory)
