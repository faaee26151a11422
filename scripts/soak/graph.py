"""A private ROS graph for the soak and the fault tests: a master on a port of its own, synil
nodes started as processes, their pids, the latest /diagnostics of each, and the check that a
recorded bag is whole or counts what it lost. Used by scripts/soak/soak.py and the fault
rostests (test/rostest/test_fault_*.py)."""
import os
import signal
import socket
import subprocess
import threading
import time
import xmlrpc.client

METADATA_TOPIC = "/synil/episode_metadata"


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def graph_env(port, log_dir):
    """The environment of a process on the graph at `port` (loopback only)."""
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_IP="127.0.0.1",
               ROS_LOG_DIR=log_dir, ROS_HOME=os.path.join(log_dir, "ros_home"))
    env.pop("ROS_HOSTNAME", None)
    return env


def wait_for(condition, timeout, what, interval=0.05):
    """Polls `condition` until it returns something true; raises TimeoutError naming `what`."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(interval)
    raise TimeoutError("%s: not within %.0f s" % (what, timeout))


class Master:
    """rosmaster --core on its own port; kill() and start() it again at will."""

    def __init__(self, port, log_dir):
        self.port = port
        self.log_dir = log_dir
        self.env = graph_env(port, log_dir)
        self.uri = self.env["ROS_MASTER_URI"]
        self.process = None
        self.starts = 0

    def start(self, timeout=20.0):
        self.starts += 1
        log = open(os.path.join(self.log_dir, "master_%d.log" % self.starts), "w")
        self.process = subprocess.Popen(
            ["rosmaster", "--core", "-p", str(self.port), "-w", "3"], env=self.env, stdout=log,
            stderr=subprocess.STDOUT, start_new_session=True)
        wait_for(self.pid, timeout, "the master on port %d answering" % self.port)

    def pid(self):
        try:
            code, _, pid = xmlrpc.client.ServerProxy(self.uri).getPid("/graph")
            return pid if code == 1 else None
        except OSError:
            return None

    def kill(self):
        if self.process and self.process.poll() is None:
            self.process.kill()
            self.process.wait(timeout=10)

    def node_uri(self, name):
        code, _, uri = xmlrpc.client.ServerProxy(self.uri).lookupNode("/graph", name)
        return uri if code == 1 else None

    def node_pid(self, name):
        uri = self.node_uri(name)
        if not uri:
            return None
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/graph")
        return pid if code == 1 else None

    def service_uri(self, service):
        try:
            code, _, uri = xmlrpc.client.ServerProxy(self.uri).lookupService("/graph", service)
            return uri if code == 1 else None
        except OSError:
            return None


class Node:
    """A synil node as a process: `rosrun synil TYPE __name:=NAME _param:=value ...`."""

    def __init__(self, master, node_type, name, params=None, remaps=None, package="synil",
                 args=()):
        self.name = name
        argv = ["rosrun", package, node_type] + list(args) + ["__name:=" + name]
        for key, value in (params or {}).items():
            argv.append("_%s:=%s" % (key, value))
        for key, value in (remaps or {}).items():
            argv.append("%s:=%s" % (key, value))
        self.log_path = os.path.join(master.log_dir, name.strip("/").replace("/", "_") + ".log")
        self.log = open(self.log_path, "w")
        self.process = subprocess.Popen(argv, env=master.env, stdout=self.log,
                                        stderr=subprocess.STDOUT, start_new_session=True)

    def running(self):
        return self.process.poll() is None

    def signal(self, sig):
        os.kill(self.process.pid, sig)

    def stop(self, timeout=15.0):
        """SIGINT, then SIGKILL after `timeout`; returns the exit status."""
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self.log.close()
        return self.process.returncode

    def output(self):
        self.log.flush()
        with open(self.log_path, errors="replace") as f:
            return f.read()


class DiagnosticsWatch:
    """The latest /diagnostics key-values of every status name, from a rospy subscriber."""

    def __init__(self):
        import rospy
        from diagnostic_msgs.msg import DiagnosticArray
        self._lock = threading.Lock()
        self._latest = {}
        self._sub = rospy.Subscriber("/diagnostics", DiagnosticArray, self._on, queue_size=50)

    def _on(self, msg):
        with self._lock:
            for status in msg.status:
                self._latest[status.name] = dict((kv.key, kv.value) for kv in status.values)

    def values(self, name_part):
        """The key-values of the first status whose name contains `name_part` (or {})."""
        with self._lock:
            for name, values in self._latest.items():
                if name_part in name:
                    return dict(values)
        return {}


def read_bag(path):
    """(steps, metadata) of a synil bag: the StateAction step numbers in order and the
    EpisodeMetadata message (None if missing)."""
    import rosbag
    steps, metadata = [], None
    with rosbag.Bag(path) as bag:
        for topic, msg, _ in bag.read_messages():
            if topic == METADATA_TOPIC:
                metadata = msg
            elif hasattr(msg, "step") and hasattr(msg, "action"):
                steps.append(msg.step)
    return steps, metadata


def bag_problems(path, first_step=0):
    """What is wrong with one recorded bag (empty: whole, or every loss counted): its steps must
    run from `first_step` (None: from wherever they start) without a gap the metadata does not
    count, metadata.steps must equal the messages, and the bag must be readable."""
    name = os.path.basename(path)
    try:
        steps, metadata = read_bag(path)
    except Exception as e:  # a damaged bag is the problem being reported
        return ["%s: unreadable: %s" % (name, e)]
    if metadata is None:
        return ["%s: no episode metadata" % name]
    problems = []
    if metadata.steps != len(steps):
        problems.append("%s: metadata.steps %d but %d messages" % (name, metadata.steps, len(steps)))
    if steps and steps != sorted(set(steps)):
        problems.append("%s: steps out of order or repeated" % name)
    if steps:
        missing = steps[-1] - steps[0] + 1 - len(steps)
        if first_step is not None:
            missing += steps[0] - first_step
        if missing > metadata.dropped:
            problems.append("%s: %d step(s) missing but metadata.dropped is %d"
                            % (name, missing, metadata.dropped))
    return problems
