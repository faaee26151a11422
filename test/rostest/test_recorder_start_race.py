#!/usr/bin/python3
"""The recorder start race, tried for real: fresh launches of collect_mh.launch (bridge, recorder,
demonstrator, each on a new private master) one after another, half of them while two busy
processes load both cores. Every kept bag must hold steps 0..T-1 with metadata.steps == T and
nothing dropped: a recorder that misses the first steps of an episode, or a demonstrator that keeps
such an episode, fails here."""
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import unittest

import rosbag
import rostest

ROUNDS = int(os.environ.get("SYNIL_RACE_ROUNDS", "16"))
EPISODES = 2
OPERATOR = "better_operator_1"
ROUND_TIMEOUT_S = 120


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def check_bag(path):
    """Problems of one recorded bag (empty if whole)."""
    steps, metadata = [], None
    with rosbag.Bag(path) as bag:
        for topic, msg, _ in bag.read_messages():
            if topic == "/synil/episode_metadata":
                metadata = msg
            elif hasattr(msg, "step") and hasattr(msg, "action"):
                steps.append(msg.step)
    name = os.path.basename(path)
    if metadata is None:
        return ["%s: no episode metadata" % name]
    problems = []
    if steps != list(range(len(steps))):
        first = steps[0] if steps else None
        problems.append("%s: steps are not 0..%d (first %s, %d messages)"
                        % (name, len(steps) - 1, first, len(steps)))
    if metadata.steps != len(steps):
        problems.append("%s: metadata.steps %d but %d messages" % (name, metadata.steps, len(steps)))
    if metadata.dropped != 0:
        problems.append("%s: metadata.dropped %d in a kept demonstration" % (name, metadata.dropped))
    return problems


class RecorderStartRace(unittest.TestCase):
    def test_every_kept_bag_is_whole_from_step_zero(self):
        top = tempfile.mkdtemp(prefix="synil_start_race_")
        try:
            problems = []
            for round_index in range(ROUNDS):
                problems += self.one_round(top, round_index, loaded=round_index % 2 == 1)
            self.assertEqual(problems, [], "\n".join(problems))
        finally:
            shutil.rmtree(top, ignore_errors=True)

    def one_round(self, top, round_index, loaded):
        out_dir = os.path.join(top, "round%02d" % round_index)
        port = free_port()
        env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port,
                   ROS_HOSTNAME="127.0.0.1", ROS_LOG_DIR=os.path.join(top, "ros_log"))
        load = [subprocess.Popen([sys.executable, "-c", "while True: pass"])
                for _ in range(2 if loaded else 0)]
        log_path = os.path.join(top, "round%02d.log" % round_index)
        try:
            with open(log_path, "w") as log:
                launch = subprocess.Popen(
                    ["roslaunch", "-p", str(port), "synil", "collect_mh.launch", "record:=true",
                     "dir:=" + out_dir, "episodes:=%d" % EPISODES, "operator:=" + OPERATOR,
                     "use_recorder:=true"],
                    env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
                try:
                    launch.wait(timeout=ROUND_TIMEOUT_S)
                except subprocess.TimeoutExpired:
                    os.killpg(launch.pid, signal.SIGINT)
                    launch.wait(timeout=30)
                    return ["round %d: collect_mh.launch did not finish in %d s (log tail: %s)"
                            % (round_index, ROUND_TIMEOUT_S, tail(log_path))]
        finally:
            for p in load:
                p.kill()
                p.wait()
        bags = sorted(f for f in os.listdir(out_dir) if f.endswith(".bag")) \
            if os.path.isdir(out_dir) else []
        if len(bags) != EPISODES:
            return ["round %d%s: %d bags, expected %d (log tail: %s)"
                    % (round_index, " (loaded)" if loaded else "", len(bags), EPISODES,
                       tail(log_path))]
        problems = []
        for bag in bags:
            problems += ["round %d%s: %s" % (round_index, " (loaded)" if loaded else "", p)
                         for p in check_bag(os.path.join(out_dir, bag))]
        return problems


def tail(path, lines=6):
    with open(path, errors="replace") as f:
        return " | ".join(line.strip() for line in f.readlines()[-lines:])


if __name__ == "__main__":
    rostest.rosrun("synil", "recorder_start_race", RecorderStartRace)
