#!/usr/bin/env python3
"""Read a Gauntlet recording with `rosbags` (PyPI), a second reader independent of the reference
MCAP one: its own MCAP storage reader, its own CDR deserialiser, message types built from the
file's own ros2msg schemas (Gauntlet's `gauntlet_msgs` included). Prints JSON in the shape of
`check_mcap.py`: per topic the message count, schema and first message; every command's
velocities per command topic (floats as repr, exact); and each topic's offered durability.

    tools/.venv/bin/python tools/check_rosbags.py FILE.mcap
"""
import json
import sys
from pathlib import Path

from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore


def plain(msg):
    """A deserialised message as JSON-able data."""
    if isinstance(msg, (list, tuple)):
        return [plain(m) for m in msg]
    if hasattr(msg, "__dataclass_fields__"):
        return {k: plain(getattr(msg, k)) for k in msg.__dataclass_fields__ if k != "__msgtype__"}
    if hasattr(msg, "tolist"):
        return msg.tolist()
    if isinstance(msg, float) and msg != msg:
        return None
    return msg


def durability(connection):
    """The first offered QoS profile's durability, by name."""
    profiles = getattr(connection.ext, "offered_qos_profiles", None) or []
    if not profiles:
        return None
    d = getattr(profiles[0], "durability", None)
    if d is None:
        return None
    return getattr(d, "name", str(d)).lower()


def main(path):
    out = {"topics": {}, "commands": {}, "qos": {}}
    store = get_typestore(Stores.ROS2_HUMBLE)
    with AnyReader([Path(path)], default_typestore=store) as reader:
        for c in reader.connections:
            out["qos"][c.topic] = durability(c)
        for connection, _, raw in reader.messages():
            msg = reader.deserialize(raw, connection.msgtype)
            t = out["topics"].setdefault(
                connection.topic, {"schema": connection.msgtype, "count": 0}
            )
            t["count"] += 1
            if t["count"] == 1:
                t["first"] = plain(msg)
            if connection.topic.endswith("/command"):
                out["commands"].setdefault(connection.topic, []).append(
                    [repr(float(v)) for v in msg.velocity]
                )
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main(sys.argv[1])
