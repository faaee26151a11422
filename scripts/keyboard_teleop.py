#!/usr/bin/python3
"""Keyboard teleoperation of the simulated arm (rospy): publishes synil/ArmCommand on
arm/command at 20 Hz for the arm bridge in realtime mode.

  w/s  +x/-x     a/d  +y/-y     r/f  +z/-z     q/e  yaw left/right
  space  toggle gripper (open/close)     0  stop     n  reset (new seed)     Ctrl-C  quit
  b  begin recording an episode     k  stop and keep it     x  stop and discard it
     (needs the recorder: demo.launch or record.launch; the operator id is ~operator_id)

Each key sets a velocity that decays unless the key repeats (hold it down), so motion stops
when you let go; the bridge holds position when commands stop altogether.
"""
import select
import sys
import termios
import tty

import rospy
from synil.msg import ArmCommand
from synil.srv import ResetArm, StartEpisode, StopEpisode

RATE_HZ = 20.0
SPEED = 0.6          # action units while a key is held
DECAY = 0.6          # per control step once the key is released
KEYS = {"w": (0, 1), "s": (0, -1), "a": (1, 1), "d": (1, -1), "r": (2, 1), "f": (2, -1),
        "q": (5, 1), "e": (5, -1)}


def read_key(timeout):
    ready, _, _ = select.select([sys.stdin], [], [], timeout)
    return sys.stdin.read(1) if ready else None


def call_recorder(name, service_type, *args):
    """Calls a recorder service; a missing recorder is a message, not a crash."""
    try:
        rospy.wait_for_service(name, timeout=0.5)
        reply = rospy.ServiceProxy(name, service_type)(*args)
    except (rospy.ROSException, rospy.ServiceException) as error:
        rospy.logerr("%s failed: %s (is the recorder running?)", name, error)
        return
    if reply.success:
        rospy.loginfo("%s: %s", name, reply.bag_path or reply.message)
    else:
        rospy.logerr("%s refused: %s", name, reply.message)


def main():
    rospy.init_node("keyboard_teleop")
    pub = rospy.Publisher("arm/command", ArmCommand, queue_size=10)
    reset = rospy.ServiceProxy("arm/reset", ResetArm)
    action = [0.0] * 7
    action[6] = -1.0
    seed = 0
    operator_id = rospy.get_param("~operator_id", "keyboard")
    print(__doc__)
    settings = termios.tcgetattr(sys.stdin)
    try:
        tty.setcbreak(sys.stdin.fileno())
        while not rospy.is_shutdown():
            key = read_key(1.0 / RATE_HZ)
            for i in range(6):
                action[i] *= DECAY
            if key in KEYS:
                index, sign = KEYS[key]
                action[index] = sign * SPEED
            elif key == " ":
                action[6] = -action[6]
            elif key == "0":
                action[:6] = [0.0] * 6
            elif key == "n":
                seed += 1
                try:
                    reset(seed)
                    rospy.loginfo("reset with seed %d", seed)
                except rospy.ServiceException as error:
                    rospy.logerr("arm/reset failed: %s", error)
            elif key == "b":
                # first_step -1: recording joins the running episode where it is
                call_recorder("recorder/start_episode", StartEpisode, operator_id, "can", seed, -1)
            elif key in ("k", "x"):
                # end_step 0: the recorder takes what arrived (nothing counts the bridge's steps)
                call_recorder("recorder/stop_episode", StopEpisode, key == "k", key == "x", 0, False)
            elif key == "\x03":
                break
            msg = ArmCommand()
            msg.header.stamp = rospy.Time.now()
            msg.action = list(action)
            pub.publish(msg)
    finally:
        termios.tcsetattr(sys.stdin, termios.TCSADRAIN, settings)


if __name__ == "__main__":
    main()
