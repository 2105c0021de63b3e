#!/usr/bin/env python3
"""An outside peer of `gauntlet robot`: the PyPI `eclipse-zenoh` client (same Zenoh version).

    tools/check_zenoh.py ENDPOINT USER:PASSWORD|CREDENTIALS_FILE SECONDS [--command]
    tools/check_zenoh.py ENDPOINT USER:PASSWORD|CREDENTIALS_FILE SECONDS --preshape NAME

Connects as a Zenoh client with user/password authentication, subscribes to the robot's joint
states (sensor_msgs/JointState, CDR) and status, and with --command publishes joint-velocity
commands (gauntlet_msgs/JointVelocityCommand, CDR) carrying the robot's current epoch for
SECONDS. Prints JSON: whether it connected (and zenoh's error if not), how many states it
read, the first joint positions, and how many commands it sent.

With --preshape it is a client of the hand's preshape action instead (`gauntlet robot --hand`),
laid out as ROS 2 actions are on rmw_zenoh: it sends the goal (a UUID and the preshape's name)
to `…/_action/send_goal`, counts the messages on `…/_action/feedback` for its goal, and asks
`…/_action/get_result` (answered when the goal ends, within SECONDS); all payloads are encoded
and decoded here, not by Gauntlet. Prints JSON: accepted, status, success, message, feedback
count, the number of joint angles in the result.
"""
import json
import os
import struct
import sys
import time

import zenoh

DOMAIN = 0
NO_HASH = "TypeHashNotSupported"
STATES = f"{DOMAIN}/gauntlet/joint_states/sensor_msgs::msg::dds_::JointState_/{NO_HASH}"
STATUS = f"{DOMAIN}/gauntlet/status/gauntlet_msgs::msg::dds_::RobotStatus_/{NO_HASH}"
COMMAND = f"{DOMAIN}/gauntlet/command/gauntlet_msgs::msg::dds_::JointVelocityCommand_/{NO_HASH}"


def action_key(part, dds):
    return (f"{DOMAIN}/gauntlet/hand/preshape/_action/{part}/"
            f"gauntlet_msgs::action::dds_::Preshape_{dds}_/{NO_HASH}")


class Cdr:
    """Little-endian plain CDR; alignment counts from after the 4-byte encapsulation."""

    def __init__(self, b):
        self.b, self.at = b, 4

    def align(self, n):
        self.at += (-(self.at - 4)) % n

    def u32(self):
        self.align(4)
        (v,) = struct.unpack_from("<I", self.b, self.at)
        self.at += 4
        return v

    def f64(self):
        self.align(8)
        (v,) = struct.unpack_from("<d", self.b, self.at)
        self.at += 8
        return v

    def string(self):
        n = self.u32()
        s = self.b[self.at:self.at + n - 1].decode()
        self.at += n
        return s

    def u8(self):
        v = self.b[self.at]
        self.at += 1
        return v

    def f64s(self):
        return [self.f64() for _ in range(self.u32())]


def cdr_string(s):
    b = s.encode() + b"\x00"
    return struct.pack("<I", len(b)) + b


def preshape_goal(session, name, seconds):
    goal_id = os.urandom(16)
    header = b"\x00\x01\x00\x00"
    feedback = {"n": 0}

    def on_feedback(sample):
        if sample.payload.to_bytes()[4:20] == goal_id:
            feedback["n"] += 1

    sub = session.declare_subscriber(action_key("feedback", "FeedbackMessage"), on_feedback)
    out = {"connected": True, "accepted": False}
    deadline = time.monotonic() + 5.0
    while not out["accepted"] and time.monotonic() < deadline:
        for reply in session.get(action_key("send_goal", "SendGoal"),
                                 payload=header + goal_id + cdr_string(name), timeout=2.0):
            if reply.ok is not None:
                r = Cdr(reply.ok.payload.to_bytes())
                out["accepted"] = r.u8() == 1
        if not out["accepted"]:
            time.sleep(0.5)
    if out["accepted"]:
        for reply in session.get(action_key("get_result", "GetResult"),
                                 payload=header + goal_id, timeout=seconds):
            if reply.ok is not None:
                r = Cdr(reply.ok.payload.to_bytes())
                out["status"] = struct.unpack("<b", bytes([r.u8()]))[0]
                out["success"] = r.u8() == 1
                out["message"] = r.string()
                out["positions"] = len(r.f64s())
    time.sleep(0.1)
    out["feedback"] = feedback["n"]
    sub.undeclare()
    return out


def joint_positions(b):
    r = Cdr(b)
    r.u32(), r.u32(), r.string()  # header
    [r.string() for _ in range(r.u32())]
    return [r.f64() for _ in range(r.u32())]


def command(seq, epoch, v):
    now = time.time_ns()
    stamp = (now // 1_000_000_000, now % 1_000_000_000)
    return (b"\x00\x01\x00\x00" + struct.pack("<IIIIIII", *stamp, *stamp, seq, epoch, 6)
            + b"\x00" * 4 + struct.pack("<6d", *v))


def main():
    endpoint, who, seconds = sys.argv[1], sys.argv[2], float(sys.argv[3])
    send = "--command" in sys.argv[4:]
    if os.path.exists(who):
        who = open(who).read().strip()
    user, password = who.split(":", 1)
    conf = zenoh.Config.from_json5(json.dumps({
        "mode": "client",
        "connect": {"endpoints": [endpoint]},
        "scouting": {"multicast": {"enabled": False}, "gossip": {"enabled": False}},
        "transport": {"auth": {"usrpwd": {"user": user, "password": password}}},
    }))
    try:
        session = zenoh.open(conf)
    except Exception as e:  # zenoh raises its own ZError
        print(json.dumps({"connected": False, "error": str(e)}))
        return
    if "--preshape" in sys.argv[4:]:
        name = sys.argv[sys.argv.index("--preshape") + 1]
        print(json.dumps(preshape_goal(session, name, seconds)))
        session.close()
        return
    seen = {"states": 0, "first": None, "epoch": None}

    def on_state(sample):
        q = joint_positions(sample.payload.to_bytes())
        seen["states"] += 1
        if seen["first"] is None:
            seen["first"] = q

    def on_status(sample):
        b = sample.payload.to_bytes()
        (seen["epoch"],) = struct.unpack_from("<I", b, 4 + 8)

    subs = [session.declare_subscriber(STATES, on_state),
            session.declare_subscriber(STATUS, on_status)]
    publisher = session.declare_publisher(COMMAND)
    sent = 0
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if send and seen["epoch"] is not None:
            sent += 1
            publisher.put(command(1_000_000 + sent, seen["epoch"], [0.05] * 6))
        time.sleep(0.002)
    print(json.dumps({"connected": True, "states": seen["states"], "first": seen["first"],
                      "epoch": seen["epoch"], "commands_sent": sent}))
    for s in subs:
        s.undeclare()
    session.close()


if __name__ == "__main__":
    main()
