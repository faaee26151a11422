#!/usr/bin/python3
"""Fault: the bag directory cannot be written. Expected outcome 'fatal_named_error_at_start', in
two cases: the recorder exits non-zero at start, before it offers any service, with an error naming the
directory and the reason; for a path under a plain file (cannot be created) and for a read-only
file system (a read-only tmpfs in a private mount namespace)."""
import os
import unittest

import rostest

from fault_common import FaultGraph, enter_mount_namespace, graph, mount_tmpfs
from skip_marker import skip

EXIT_TIMEOUT_S = 15.0


class UnwritableDirectory(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        # Before the graph starts: entering the namespace re-executes the test process. One graph
        # for both cases: rospy allows one node per process.
        cls.in_mount_namespace = enter_mount_namespace()
        cls.g = FaultGraph("unwritable_dir")

    @classmethod
    def tearDownClass(cls):
        cls.g.close()

    def expect_fatal(self, name, directory, reason):
        recorder = self.g.start("recorder", name, {"directory": directory, "min_free_bytes": 0.0})
        graph.wait_for(lambda: not recorder.running(), EXIT_TIMEOUT_S, name + " exiting")
        self.assertNotEqual(recorder.process.returncode, 0)
        out = recorder.output()
        self.assertIn(directory, out)
        self.assertIn(reason, out)
        self.assertIsNone(self.g.master.service_uri("/%s/start_episode" % name))
        self.assertIsNone(self.g.master.service_uri("/recorder/start_episode"))

    def test_fatal_named_error_under_a_file(self):
        plain = os.path.join(self.g.top, "plain_file")
        open(plain, "w").close()
        self.expect_fatal("recorder_enotdir", os.path.join(plain, "bags"), "cannot create it")

    def test_fatal_named_error_read_only(self):
        if not self.in_mount_namespace:
            skip(self, "no private mount namespace here: the read-only case not run")
        read_only = os.path.join(self.g.top, "read_only")
        mount_tmpfs(read_only, "1m", read_only=True)
        self.expect_fatal("recorder_read_only", read_only,
                          "cannot write in this directory: Read-only file system")


if __name__ == "__main__":
    rostest.rosrun("synil", "fault_unwritable_dir", UnwritableDirectory)
