"""What the fault rostests (test_fault_*.py) share: a private master of their own (the one
rostest starts only hosts the test), the arm bridge, the recorder and the scoring node as
processes on it, this test process as a rospy node there, and a mount namespace for the tests
that need a file system of their own (a small tmpfs, a read-only one)."""
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "scripts", "soak"))
import graph  # noqa: E402

BRIDGE_HZ = 100


def unshare_command():
    return ["unshare", "--mount", "--propagation", "private"] + (
        [] if os.geteuid() == 0 else ["--map-root-user"])


def enter_mount_namespace():
    """Re-executes this test in a private mount namespace (same pid: unshare execs), so that the
    file systems it mounts vanish with it. False when the kernel does not allow one here."""
    if os.environ.get("SYNIL_FAULT_MOUNT_NS") == "1":
        return True
    if subprocess.run(unshare_command() + ["true"], stderr=subprocess.DEVNULL).returncode != 0:
        return False
    os.environ["SYNIL_FAULT_MOUNT_NS"] = "1"
    os.execvp("unshare", unshare_command() + [sys.executable] + sys.argv)
    return True  # not reached


def mount_tmpfs(path, size, read_only=False):
    os.makedirs(path, exist_ok=True)
    options = "size=%s" % size + (",ro" if read_only else "")
    subprocess.run(["mount", "-t", "tmpfs", "-o", options, "synil_fault", path], check=True)


class FaultGraph:
    """A master, this process as a rospy node on it, and helpers to run episodes."""

    def __init__(self, name):
        self.top = tempfile.mkdtemp(prefix="synil_fault_%s_" % name)
        self.logs = os.path.join(self.top, "logs")
        os.makedirs(self.logs)
        self.master = graph.Master(graph.free_port(), self.logs)
        self.master.start()
        self.nodes = []
        os.environ.update(self.master.env)
        import rospy
        from synil.msg import StateAction
        self.rospy = rospy
        rospy.init_node("fault_" + name, disable_signals=True)
        self.lock = threading.Lock()
        self.latest = {}  # episode_id -> last step seen
        self.dims = None  # (state, action) sizes of the bridge's stream
        rospy.Subscriber("/arm/state_action", StateAction, self._on_sample, queue_size=1000)
        self.diagnostics = graph.DiagnosticsWatch()

    def _on_sample(self, msg):
        with self.lock:
            if msg.step < 10**6:  # not one of the flood test's own
                self.latest[msg.episode_id] = max(self.latest.get(msg.episode_id, -1), msg.step)
                if self.dims is None and msg.state:
                    self.dims = (len(msg.state), len(msg.action))

    def start(self, node_type, name, params=None, remaps=None):
        node = graph.Node(self.master, node_type, name, params, remaps)
        self.nodes.append(node)
        return node

    def start_bridge(self):
        return self.start("arm_bridge", "arm_bridge", {"mode": "realtime", "rate": BRIDGE_HZ})

    def start_recorder(self, directory, **params):
        p = {"directory": directory, "min_free_bytes": 0.0}
        p.update(params)
        return self.start("recorder", "recorder", p)

    def start_scoring(self):
        return self.start("scoring", "scoring", {"stats": "online", "horizon": 20, "stride": 1})

    def start_live(self, scoring=False, **recorder_params):
        """The bridge, the recorder (bags in TOP/bags) and, with `scoring`, the scoring node, up
        and connected. Returns (bags directory, recorder, scoring node or None)."""
        bags = os.path.join(self.top, "bags")
        self.bridge = self.start_bridge()
        recorder = self.start_recorder(bags, **recorder_params)
        scorer = self.start_scoring() if scoring else None
        self.wait_services("/recorder/start_episode", "/arm/reset")
        self.wait_stream()
        return bags, recorder, scorer

    def wait_scoring_goes_on(self, after):
        """Until the scoring node has published 50 more windows (after `after`)."""
        windows = self.diagnostic("scoring:", "windows_published")
        graph.wait_for(lambda: float(self.diagnostics.values("scoring:")["windows_published"])
                       > windows + 50, 5.0, "the scoring node scoring after " + after)

    def wait_services(self, *services, timeout=30.0):
        for s in services:
            graph.wait_for(lambda s=s: self.master.service_uri(s), timeout, "service " + s)

    def wait_stream(self, timeout=20.0):
        """Until the bridge's stream reaches this test and the recorder (an episode begun before
        the recorder is connected would miss its first steps)."""
        graph.wait_for(lambda: self.dims, timeout, "the bridge's arm/state_action reaching the test")
        graph.wait_for(
            lambda: float(self.diagnostics.values("recorder:").get("messages_outside_episodes", 0))
            > 0, timeout, "the bridge's arm/state_action reaching the recorder")

    def proxies(self):
        from synil.srv import ResetArm, StartEpisode, StopEpisode
        sp = self.rospy.ServiceProxy
        return (sp("/recorder/start_episode", StartEpisode),
                sp("/recorder/stop_episode", StopEpisode), sp("/arm/reset", ResetArm))

    def begin_episode(self, seed):
        """StartEpisode (from step 0) and arm/reset; returns the source's episode_id."""
        start, _, reset = self.proxies()
        s = start(operator_id="fault_test", task="arm_can", seed=seed, first_step=0)
        if not s.success:
            raise AssertionError("StartEpisode: " + s.message)
        return reset(seed=seed).episode_id

    def end_episode(self, source_episode):
        _, stop, _ = self.proxies()
        with self.lock:
            end = self.latest.get(source_episode, -1) + 1
        return stop(task_success=False, end_step=end)

    def last_step(self, source_episode):
        with self.lock:
            return self.latest.get(source_episode, -1)

    def diagnostic(self, name_part, key, timeout=5.0):
        """A /diagnostics value (as float) of the status whose name contains name_part."""
        return float(graph.wait_for(lambda: self.diagnostics.values(name_part).get(key),
                                    timeout, "diagnostics %s %s" % (name_part, key)))

    def close(self):
        for node in reversed(self.nodes):
            node.stop()
        self.master.kill()
        self.rospy.signal_shutdown("test over")
        if os.environ.get("SYNIL_FAULT_KEEP") == "1":  # to read the nodes' logs
            print("fault test: logs kept in " + self.logs)
        else:
            shutil.rmtree(self.top, ignore_errors=True)


def assert_kept_whole(test, res):
    """The StopEpisode response `res` kept a bag that is whole, nothing dropped; returns the bag's
    (steps, metadata)."""
    test.assertTrue(res.success and res.kept, res.message)
    test.assertEqual(graph.bag_problems(res.bag_path), [])
    steps, metadata = graph.read_bag(res.bag_path)
    test.assertEqual(metadata.dropped, 0, res.bag_path)
    return steps, metadata


def recorded_episode(g, seed, seconds):
    """A normal episode of `seconds`: the StopEpisode response."""
    source = g.begin_episode(seed)
    time.sleep(seconds)
    return g.end_episode(source)
