#!/usr/bin/python3
"""make soak MINUTES=N: the whole live graph for N minutes with no person involved, on a private
graph (scripts/private_graph.sh): the arm bridge in realtime mode at 100 Hz driven by a scripted
operator, the recorder cutting an episode every ~20 s, the scoring node as a process and as a
nodelet, and the reward service answering a batch request every 5 s. Every 10 s it samples RSS,
CPU and open file descriptors of each process, the scoring latency (p50/p99 over the interval),
the drops the recorder and the scoring nodes count, and the bag bytes written. It writes
soak.csv, soak.png and verdict.{json,md} into --out and exits 0 when the verdict passes."""
import argparse
import collections
import glob
import math
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import graph  # noqa: E402
import report  # noqa: E402

# report name -> the node whose process it is
PROCESSES = collections.OrderedDict([
    ("arm_bridge", "/arm_bridge"), ("recorder", "/recorder"), ("scoring", "/remote/scoring"),
    ("nodelet_manager", "/nodelet/manager"), ("reward_service", "/reward_service")])
SCORERS = collections.OrderedDict([("remote", "/remote/synergy_score"),
                                   ("nodelet", "/nodelet/synergy_score")])
REWARD_BATCH = 1000  # transitions per reward request: the live stream's latest


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--minutes", type=float, default=30.0, help="how long the graph runs")
    p.add_argument("--out", default=os.path.join(ROOT, "results", "soak"),
                   help="report directory (soak.csv, soak.png, verdict.json, verdict.md)")
    p.add_argument("--bin", default=os.environ.get("SYNIL_BIN",
                                                   os.path.join(ROOT, "build/ws/devel/lib/synil")),
                   help="directory of synil_collect and synil_train_reward")
    p.add_argument("--rate", type=float, default=100.0, help="bridge steps per second")
    p.add_argument("--episode-seconds", type=float, default=20.0)
    p.add_argument("--sample-seconds", type=float, default=10.0)
    p.add_argument("--reward-seconds", type=float, default=5.0)
    p.add_argument("--warmup-minutes", type=float, default=5.0,
                   help="RSS and fd growth count from here on")
    p.add_argument("--window-minutes", type=float, default=5.0,
                   help="latency: the first and the last window compared")
    p.add_argument("--rss-growth", type=float, default=0.05,
                   help="bound on each process's relative RSS growth after the warm-up")
    p.add_argument("--latency-ratio", type=float, default=1.5,
                   help="bound on p99(last window) / p99(first window); 0: reported, not judged")
    p.add_argument("--keep-bags", action="store_true",
                   help="keep the recorded bags in OUT/bags (deleted after the check otherwise)")
    args = p.parse_args(argv)
    if not args.minutes > 0 or not args.rate > 0 or not args.episode_seconds > 1:
        p.error("--minutes and --rate must be > 0, --episode-seconds > 1")
    if args.warmup_minutes + args.window_minutes > args.minutes:
        p.error("--warmup-minutes + --window-minutes (%g) exceed --minutes (%g)"
                % (args.warmup_minutes + args.window_minutes, args.minutes))
    return args


def make_reward_model(bin_dir, work):
    """A small reward model (2 demonstrations, 3 epochs) for the reward service to answer with."""
    for tool in ("synil_collect", "synil_train_reward"):
        if not os.access(os.path.join(bin_dir, tool), os.X_OK):
            sys.exit("soak: %s not found in %s (build first, or pass --bin)" % (tool, bin_dir))
    config = os.path.join(work, "reward.yaml")
    with open(os.path.join(ROOT, "config", "quick.yaml")) as f, open(config, "w") as out:
        for line in f:
            out.write("  epochs: 3\n" if line.startswith("  epochs:") else line)
    log = open(os.path.join(work, "reward_model.log"), "w")
    subprocess.run([os.path.join(bin_dir, "synil_collect"), "--output", work + "/demos",
                    "--operators", "better_operator_1", "--episodes", "2"], check=True,
                   stdout=log, stderr=subprocess.STDOUT)
    model = os.path.join(work, "reward.pt")
    subprocess.run([os.path.join(bin_dir, "synil_train_reward"), "--input", work + "/demos",
                    "--config", config, "--seed", "0", "--quiet", "--out", model], check=True,
                   stdout=log, stderr=subprocess.STDOUT)
    return model


class Driver:
    """The scripted operator, the episode cutter, the reward client and the score listeners."""

    def __init__(self, args):
        import rospy
        from synil.msg import ArmCommand, StateAction, SynergyScore
        self.rospy, self.args = rospy, args
        self.t0 = time.monotonic()
        self.lock = threading.Lock()
        self.stop = threading.Event()
        self.latest = {}  # episode_id -> last step seen
        self.recent = collections.deque(maxlen=REWARD_BATCH)
        self.latencies = {s: [] for s in SCORERS}
        self.interval = {s: [] for s in SCORERS}
        self.episodes, self.reward_calls = [], []
        self.problems = []
        self.command_pub = rospy.Publisher("/arm/command", ArmCommand, queue_size=10)
        rospy.Subscriber("/arm/state_action", StateAction, self.on_sample, queue_size=1000,
                         tcp_nodelay=True)
        for name, topic in SCORERS.items():
            rospy.Subscriber(topic, SynergyScore, self.on_score, callback_args=name,
                             queue_size=1000, tcp_nodelay=True)
        self.diagnostics = graph.DiagnosticsWatch()

    def now(self):
        return time.monotonic() - self.t0

    def on_sample(self, msg):
        with self.lock:
            self.latest[msg.episode_id] = msg.step
            self.recent.append((msg.state, msg.action))

    def on_score(self, msg, name):
        latency = (self.rospy.Time.now() - msg.header.stamp).to_sec()
        with self.lock:
            self.latencies[name].append((self.now(), latency))
            self.interval[name].append(latency)

    def take_interval(self):
        with self.lock:
            out = {s: list(v) for s, v in self.interval.items()}
            for v in self.interval.values():
                v.clear()
        return out

    def operator(self):
        """A scripted operator: smooth, bounded end-effector motion and a gripper that opens and
        closes every 4 s, at the bridge's rate (the bridge holds the last command between)."""
        from synil.msg import ArmCommand
        rate = self.rospy.Rate(self.args.rate)
        while not self.stop.is_set():
            t = self.now()
            msg = ArmCommand()
            msg.header.stamp = self.rospy.Time.now()
            msg.action = [0.2 * math.sin(2 * math.pi * t / 2.0),
                          0.2 * math.sin(2 * math.pi * t / 3.0 + 1.0),
                          0.15 * math.sin(2 * math.pi * t / 2.5 + 2.0), 0.0, 0.0,
                          0.05 * math.sin(2 * math.pi * t / 5.0),
                          1.0 if int(t / 4.0) % 2 else -1.0]
            self.command_pub.publish(msg)
            rate.sleep()

    def cutter(self):
        """An episode every --episode-seconds: StartEpisode (from step 0), arm/reset, record,
        StopEpisode at the last step seen."""
        from synil.srv import ResetArm, StartEpisode, StopEpisode
        rospy = self.rospy
        start = rospy.ServiceProxy("/recorder/start_episode", StartEpisode)
        stop = rospy.ServiceProxy("/recorder/stop_episode", StopEpisode)
        reset = rospy.ServiceProxy("/arm/reset", ResetArm)
        seed = 0
        while not self.stop.is_set():
            seed += 1
            began = self.now()
            try:
                s = start(operator_id="soak_operator", task="arm_can", seed=seed, first_step=0)
                if not s.success:
                    self.problems.append("StartEpisode %d: %s" % (seed, s.message))
                    self.stop.wait(1.0)
                    continue
                r = reset(seed=seed)
                self.stop.wait(max(0.0, self.args.episode_seconds - (self.now() - began)))
                with self.lock:
                    end = self.latest.get(r.episode_id, -1) + 1
                e = stop(task_success=False, end_step=end)
                self.episodes.append({"t_s": self.now(), "seed": seed, "bag": e.bag_path,
                                      "steps": e.steps, "dropped": e.dropped, "kept": e.kept,
                                      "message": e.message})
            except rospy.ServiceException as ex:
                self.problems.append("episode %d: %s" % (seed, ex))
                self.stop.wait(1.0)

    def rewarder(self):
        from synil.srv import AnnotateTransitionsBatch
        call = self.rospy.ServiceProxy("/annotate_transitions_batch", AnnotateTransitionsBatch)
        while not self.stop.wait(self.args.reward_seconds):
            with self.lock:
                batch = list(self.recent)
            if not batch:
                continue
            states = [v for s, _ in batch for v in s]
            actions = [v for _, a in batch for v in a]
            began = time.monotonic()
            try:
                res = call(state_dim=len(batch[0][0]), action_dim=len(batch[0][1]),
                           states=states, actions=actions)
                ok = res.success and len(res.rewards) == len(batch)
            except self.rospy.ServiceException:
                ok = False
            self.reward_calls.append((self.now(), ok, time.monotonic() - began))


def sample_row(driver, processes, bag_dir):
    import psutil
    row = collections.OrderedDict(t_s=round(driver.now(), 1))
    for name in PROCESSES:
        proc = processes.get(name)
        try:
            row["rss_mib_" + name] = round(proc.memory_info().rss / 2.0**20, 2)
            row["cpu_pct_" + name] = round(proc.cpu_percent(None), 1)
            row["fds_" + name] = proc.num_fds()
        except (psutil.Error, AttributeError):
            row["rss_mib_" + name] = row["cpu_pct_" + name] = row["fds_" + name] = None
    for scorer, values in driver.take_interval().items():
        p50, p99 = report.percentile(values, 50), report.percentile(values, 99)
        row["scores_" + scorer] = len(values)
        row["latency_p50_ms_" + scorer] = round(1e3 * p50, 3) if p50 is not None else None
        row["latency_p99_ms_" + scorer] = round(1e3 * p99, 3) if p99 is not None else None
    rec = driver.diagnostics.values("recorder:")
    row["recorder_dropped"] = rec.get("dropped_total")
    row["recorder_stalls"] = rec.get("stalls")
    row["recorder_refused"] = (int(rec.get("rejected_wrong_size", 0)) +
                               int(rec.get("rejected_non_finite", 0))) if rec else None
    # diagnostic_updater names a status after the process's node: a nodelet's is its manager's.
    for scorer, node in (("remote", "/remote/scoring"), ("nodelet", "/nodelet/manager")):
        d = driver.diagnostics.values(node.strip("/") + ":")
        row["scoring_dropped_" + scorer] = (
            int(d.get("dropped_wrong_dimensions", 0)) + int(d.get("dropped_non_finite", 0)) +
            int(d.get("missing_steps", 0))) if d else None
    row["episodes"] = len(driver.episodes)
    row["bag_bytes"] = sum(os.path.getsize(p) for p in glob.glob(os.path.join(bag_dir, "*.bag*")))
    calls = list(driver.reward_calls)
    row["reward_calls"] = len(calls)
    row["reward_failed"] = sum(1 for _, ok, _ in calls if not ok)
    return row


def run(args):
    import psutil
    import rospy
    out = os.path.abspath(args.out)
    bag_dir = os.path.join(out, "bags")
    if os.path.exists(bag_dir):
        shutil.rmtree(bag_dir)
    os.makedirs(bag_dir)
    work = tempfile.mkdtemp(prefix="synil_soak_")
    launch = None
    try:
        print("soak: training a small reward model for the reward service ...", flush=True)
        model = make_reward_model(args.bin, work)
        port = int(os.environ["ROS_MASTER_URI"].rsplit(":", 1)[1])
        master = graph.Master(port, work)
        launch_log = open(os.path.join(out, "roslaunch.log"), "w")
        launch = subprocess.Popen(
            ["roslaunch", "-p", str(port), "synil", "soak.launch", "dir:=" + bag_dir,
             "reward_model:=" + model, "rate:=%g" % args.rate], stdout=launch_log,
            stderr=subprocess.STDOUT, env=master.env, start_new_session=True)
        for service in ("/recorder/start_episode", "/arm/reset", "/annotate_transitions_batch"):
            graph.wait_for(lambda: master.service_uri(service), 60, "service " + service, 0.2)
        pids = {name: graph.wait_for(lambda n=node: master.node_pid(n), 30, "node " + node, 0.2)
                for name, node in PROCESSES.items()}
        processes = {name: psutil.Process(pid) for name, pid in pids.items()}
        for p in processes.values():
            p.cpu_percent(None)  # the first call starts the measurement
        rospy.init_node("soak_driver", disable_signals=True)
        driver = Driver(args)
        threads = [threading.Thread(target=f, daemon=True)
                   for f in (driver.operator, driver.cutter, driver.rewarder)]
        for t in threads:
            t.start()
        samples = []
        end = args.minutes * 60.0
        print("soak: %g min, bridge at %g Hz, an episode every %g s; report in %s"
              % (args.minutes, args.rate, args.episode_seconds, out), flush=True)
        while driver.now() < end:
            time.sleep(min(args.sample_seconds, max(0.0, end - driver.now())))
            if launch.poll() is not None:
                driver.problems.append("roslaunch ended early (exit %s)" % launch.returncode)
                break
            row = sample_row(driver, processes, bag_dir)
            samples.append(row)
            report.write_csv(os.path.join(out, "soak.csv"), samples)
            print("[soak %5.1f/%g min] RSS MiB %s | p99 ms %s | %d episodes, recorder dropped %s"
                  % (row["t_s"] / 60.0, args.minutes,
                     " ".join("%s %.1f" % (n, row["rss_mib_" + n] or 0) for n in PROCESSES),
                     " ".join("%s %s" % (s, row["latency_p99_ms_" + s]) for s in SCORERS),
                     row["episodes"], row["recorder_dropped"]), flush=True)
        driver.stop.set()
        for t in threads:
            t.join(timeout=args.episode_seconds + 30)
        alive = {name: p.is_running() for name, p in processes.items()}
        launch.send_signal(2)
        launch.wait(timeout=60)
        bags = {p: graph.bag_problems(p) for p in sorted(glob.glob(os.path.join(bag_dir, "*.bag")))}
        for p in glob.glob(os.path.join(bag_dir, "*.bag.active")):
            bags[p] = ["%s: left unfinished" % os.path.basename(p)]
        limits = {"warmup_s": 60 * args.warmup_minutes, "window_s": 60 * args.window_minutes,
                  "rss_growth": args.rss_growth,
                  "latency_ratio": args.latency_ratio if args.latency_ratio > 0 else None,
                  "min_episodes": max(1, int(0.8 * args.minutes * 60 / args.episode_seconds))}
        result = report.verdict(samples, driver.latencies, bags, list(PROCESSES), list(SCORERS),
                                limits)
        result["checks"].append({"name": "processes", "pass": all(alive.values()),
                                 "detail": "alive to the end: " + ", ".join(
                                     "%s %s" % (n, "yes" if a else "NO") for n, a in alive.items())})
        failed_calls = sum(1 for _, ok, _ in driver.reward_calls if not ok)
        result["checks"].append({"name": "reward service", "pass": failed_calls == 0 and
                                 len(driver.reward_calls) > 0,
                                 "detail": "%d batch requests of %d transitions, %d failed"
                                 % (len(driver.reward_calls), REWARD_BATCH, failed_calls)})
        result["checks"].append({"name": "driver", "pass": not driver.problems,
                                 "detail": "; ".join(driver.problems) or "no service call failed"})
        result["pass"] = all(c["pass"] for c in result["checks"])
        result["settings"] = {k: v for k, v in vars(args).items() if k not in ("out", "bin")}
        title = "Soak: %g min, bridge %g Hz, an episode every %g s" % (
            args.minutes, args.rate, args.episode_seconds)
        report.write_verdict(result, os.path.join(out, "verdict.json"),
                             os.path.join(out, "verdict.md"), title)
        report.plot(samples, list(PROCESSES), list(SCORERS), os.path.join(out, "soak.png"))
        print(report.verdict_markdown(result, title), flush=True)
        if not args.keep_bags:
            shutil.rmtree(bag_dir, ignore_errors=True)
        return 0 if result["pass"] else 1
    finally:
        if launch and launch.poll() is None:
            launch.kill()
        shutil.rmtree(work, ignore_errors=True)


def main(argv):
    args = parse_args(argv)
    if os.environ.get("SYNIL_SOAK_GRAPH") != "1":
        # A graph of its own (loopback, a private network namespace where the kernel allows).
        env = dict(os.environ, SYNIL_SOAK_GRAPH="1")
        port = graph.free_port()
        os.execvpe(os.path.join(ROOT, "scripts", "private_graph.sh"),
                   [os.path.join(ROOT, "scripts", "private_graph.sh"), str(port), sys.executable,
                    os.path.abspath(__file__)] + argv, env)
    return run(args)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
