#!/usr/bin/env python3
"""Read a Gauntlet recording with the reference MCAP reader (PyPI `mcap`) and decode every
message with the reference ROS 2 decoder (`mcap-ros2-support`, which builds its CDR decoder
from the file's ros2msg schemas). Prints JSON: per topic the message count and schema, the
first decoded message of each topic, and every command's velocities per command topic
(`/arm/command`, `/a/command`, …; floats as repr, exact).

    tools/.venv/bin/python tools/check_mcap.py FILE.mcap
"""
import json
import sys

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory


def plain(msg):
    """A decoded message as JSON-able data."""
    if isinstance(msg, (list, tuple)):
        return [plain(m) for m in msg]
    if hasattr(msg, "__slots__"):
        return {k: plain(getattr(msg, k)) for k in msg.__slots__}
    if isinstance(msg, (bytes, bytearray)):
        return list(msg)
    if isinstance(msg, float) and msg != msg:
        return None  # NaN ("none") is not JSON
    return msg


def main(path):
    out = {"topics": {}, "metadata": {}, "commands": {}}
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for m in reader.iter_metadata():
            out["metadata"][m.name] = sorted(m.metadata)
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            t = out["topics"].setdefault(
                channel.topic, {"schema": schema.name, "encoding": channel.message_encoding, "count": 0}
            )
            t["count"] += 1
            if t["count"] == 1:
                t["first"] = plain(decoded)
            if channel.topic.endswith("/command"):
                out["commands"].setdefault(channel.topic, []).append([repr(v) for v in decoded.velocity])
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main(sys.argv[1])
