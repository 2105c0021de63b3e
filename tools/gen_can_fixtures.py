#!/usr/bin/env python3
"""Reference CAN frames for Gauntlet's field bus, written by libraries someone else wrote.

- python `canopen` 2.4.1 as the CANopen master (NMT, SYNC, SDO client, PDO maps) and as the
  drive (its LocalNode SDO server), talking over python-can's in-process `virtual` bus: every
  frame on the bus is captured with its COB-ID and data;
- `canopen`'s CiA 402 tables (controlwords per transition, statusword masks per state);
- `cantools` 45.1 encoding seed 003's broadcast frames from `assets/can/seed003_broadcast.dbc`.

Usage: tools/.venv/bin/python tools/gen_can_fixtures.py > crates/drivers/tests/fixtures/can.json
"""

import json
import os
import sys
import tempfile
import time

import can
import canopen
import cantools
from canopen.profiles.p402 import State402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NODE = 5

# The drive's object dictionary: what Gauntlet's simulated CiA 402 drive implements.
EDS = """[FileInfo]
FileName=gauntlet_finger_drive.eds
FileVersion=1
[DeviceInfo]
VendorName=Gauntlet
ProductName=finger drive
[MandatoryObjects]
SupportedObjects=1
1=0x1000
[OptionalObjects]
SupportedObjects=4
1=0x1400
2=0x1600
3=0x1800
4=0x1A00
[ManufacturerObjects]
SupportedObjects=9
1=0x6040
2=0x6041
3=0x6060
4=0x6061
5=0x6064
6=0x606C
7=0x607A
8=0x60FF
9=0x1017
[1000]
ParameterName=Device type
DataType=0x0007
AccessType=ro
DefaultValue=0x00020192
PDOMapping=0
[1017]
ParameterName=Producer heartbeat time
DataType=0x0006
AccessType=rw
DefaultValue=0
PDOMapping=0
[1400]
SubNumber=3
ParameterName=RPDO1 communication
ObjectType=0x9
[1400sub0]
ParameterName=Highest sub-index
DataType=0x0005
AccessType=ro
DefaultValue=2
PDOMapping=0
[1400sub1]
ParameterName=COB-ID
DataType=0x0007
AccessType=rw
DefaultValue=0x205
PDOMapping=0
[1400sub2]
ParameterName=Transmission type
DataType=0x0005
AccessType=rw
DefaultValue=1
PDOMapping=0
[1600]
SubNumber=3
ParameterName=RPDO1 mapping
ObjectType=0x9
[1600sub0]
ParameterName=Number of entries
DataType=0x0005
AccessType=rw
DefaultValue=2
PDOMapping=0
[1600sub1]
ParameterName=Entry 1
DataType=0x0007
AccessType=rw
DefaultValue=0x60400010
PDOMapping=0
[1600sub2]
ParameterName=Entry 2
DataType=0x0007
AccessType=rw
DefaultValue=0x607A0020
PDOMapping=0
[1800]
SubNumber=3
ParameterName=TPDO1 communication
ObjectType=0x9
[1800sub0]
ParameterName=Highest sub-index
DataType=0x0005
AccessType=ro
DefaultValue=2
PDOMapping=0
[1800sub1]
ParameterName=COB-ID
DataType=0x0007
AccessType=rw
DefaultValue=0x185
PDOMapping=0
[1800sub2]
ParameterName=Transmission type
DataType=0x0005
AccessType=rw
DefaultValue=1
PDOMapping=0
[1A00]
SubNumber=3
ParameterName=TPDO1 mapping
ObjectType=0x9
[1A00sub0]
ParameterName=Number of entries
DataType=0x0005
AccessType=rw
DefaultValue=2
PDOMapping=0
[1A00sub1]
ParameterName=Entry 1
DataType=0x0007
AccessType=rw
DefaultValue=0x60410010
PDOMapping=0
[1A00sub2]
ParameterName=Entry 2
DataType=0x0007
AccessType=rw
DefaultValue=0x60640020
PDOMapping=0
[6040]
ParameterName=Controlword
DataType=0x0006
AccessType=rw
DefaultValue=0
PDOMapping=1
[6041]
ParameterName=Statusword
DataType=0x0006
AccessType=ro
DefaultValue=0
PDOMapping=1
[6060]
ParameterName=Modes of operation
DataType=0x0002
AccessType=rw
DefaultValue=0
PDOMapping=1
[6061]
ParameterName=Modes of operation display
DataType=0x0002
AccessType=ro
DefaultValue=0
PDOMapping=1
[6064]
ParameterName=Position actual value
DataType=0x0004
AccessType=ro
DefaultValue=0
PDOMapping=1
[606C]
ParameterName=Velocity actual value
DataType=0x0004
AccessType=ro
DefaultValue=0
PDOMapping=1
[607A]
ParameterName=Target position
DataType=0x0004
AccessType=rw
DefaultValue=0
PDOMapping=1
[60FF]
ParameterName=Target velocity
DataType=0x0004
AccessType=rw
DefaultValue=0
PDOMapping=1
"""


def frame(msg):
    return {"id": msg.arbitration_id, "extended": msg.is_extended_id, "data": list(msg.data)}


def canopen_frames():
    with tempfile.NamedTemporaryFile("w", suffix=".eds", delete=False) as f:
        f.write(EDS)
        eds = f.name
    channel = "gauntlet-fixtures"
    master_bus = can.Bus(interface="virtual", channel=channel, receive_own_messages=False)
    drive_bus = can.Bus(interface="virtual", channel=channel)
    spy = can.Bus(interface="virtual", channel=channel)
    master = canopen.Network(master_bus)
    drive_net = canopen.Network(drive_bus)
    master.connect()
    drive_net.connect()
    drive = canopen.LocalNode(NODE, canopen.import_od(eds, NODE))
    drive_net.add_node(drive)
    node = canopen.RemoteNode(NODE, canopen.import_od(eds, NODE))
    master.add_node(node)

    def capture(action):
        while spy.recv(timeout=0) is not None:
            pass
        action()
        time.sleep(0.05)
        out = []
        while (m := spy.recv(timeout=0.05)) is not None:
            # The LocalNode's heartbeat (0x700 + id) runs on its own timer once 0x1017 is set:
            # not part of any exchange.
            if m.arbitration_id != 0x700 + NODE:
                out.append(frame(m))
        return out

    cases = []
    for state in ["OPERATIONAL", "PRE-OPERATIONAL", "STOPPED", "RESET", "RESET COMMUNICATION"]:
        cases.append({"what": f"nmt {state}", "frames": capture(lambda s=state: setattr(node.nmt, "state", s))})
    cases.append({"what": "sync", "frames": capture(lambda: master.sync.transmit())})
    # SDO expedited downloads (request and the LocalNode's response) and uploads.
    for index, sub, value, size in [
        (0x6060, 0, 8, 1),
        (0x6060, 0, 9, 1),
        (0x6040, 0, 0x0006, 2),
        (0x607A, 0, -123456, 4),
        (0x1017, 0, 100, 2),
    ]:
        data = value.to_bytes(size, "little", signed=value < 0)
        cases.append(
            {
                "what": f"sdo download {index:04x}:{sub} = {value}",
                "frames": capture(lambda i=index, s=sub, d=data: node.sdo.download(i, s, d)),
            }
        )
    drive.sdo["Statusword"].raw = 0x0237
    cases.append({"what": "sdo upload 6041:0", "frames": capture(lambda: node.sdo.upload(0x6041, 0))})
    # A refused request: an object the drive does not have.
    def missing():
        try:
            node.sdo.upload(0x2000, 0)
        except canopen.SdoAbortedError:
            pass

    cases.append({"what": "sdo upload 2000:0 (no such object)", "frames": capture(missing)})
    master.disconnect()
    drive_net.disconnect()
    spy.shutdown()

    # PDO payloads from canopen's maps (read from the dictionary's default mapping).
    pdo_net = canopen.Network(can.Bus(interface="virtual", channel="gauntlet-pdo"))
    pdo_net.connect()
    node = canopen.RemoteNode(NODE, canopen.import_od(eds, NODE))
    pdo_net.add_node(node)
    node.rpdo.read(from_od=True)
    node.tpdo.read(from_od=True)
    pdos = []
    for controlword, target in [(0x0006, 0), (0x000F, 12345), (0x008F, -987654), (0x000F, 2**31 - 1)]:
        m = node.rpdo[1]
        m["Controlword"].raw = controlword
        m["Target position"].raw = target
        pdos.append({"map": "rpdo1", "cob_id": m.cob_id, "values": [controlword, target], "data": list(m.data)})
    for statusword, position in [(0x0250, 0), (0x0237, 4096), (0x0218, -1)]:
        m = node.tpdo[1]
        m["Statusword"].raw = statusword
        m["Position actual value"].raw = position
        pdos.append({"map": "tpdo1", "cob_id": m.cob_id, "values": [statusword, position], "data": list(m.data)})
    pdo_net.disconnect()
    os.unlink(eds)
    return cases, pdos


def cia402_tables():
    transitions = [
        {"from": a, "to": b, "controlword": cw} for (a, b), cw in State402.TRANSITIONTABLE.items()
    ]
    states = [{"state": s, "mask": m, "value": v} for s, (m, v) in State402.SW_MASK.items()]
    return transitions, states


def broadcast():
    dbc = os.path.join(ROOT, "assets", "can", "seed003_broadcast.dbc")
    db = cantools.database.load_file(dbc)
    out = []
    for volts in [
        [0.0] * 12,
        [1.0, -1.0, 12.0, -12.0, 0.001, -0.001, 3.3, 5.5, -7.25, 10.0, 2.5, -2.5],
        [32.767, -32.768, 0.5, -0.5, 11.999, 0.0, 0.25, -0.25, 6.0, -6.0, 9.876, -9.876],
    ]:
        for k in range(3):
            msg = db.get_message_by_name(f"JointCommands{k}")
            values = {f"Joint{4 * k + j}": volts[4 * k + j] for j in range(4)}
            data = msg.encode(values)
            out.append({"frame": k, "id": msg.frame_id, "extended": msg.is_extended_frame, "volts": volts[4 * k:4 * k + 4], "data": list(data)})
    return out


def main():
    cases, pdos = canopen_frames()
    transitions, states = cia402_tables()
    json.dump(
        {
            "generator": "tools/gen_can_fixtures.py",
            "canopen": canopen.__version__,
            "cantools": cantools.__version__,
            "node": NODE,
            "cases": cases,
            "pdos": pdos,
            "transitions": transitions,
            "states": states,
            "broadcast": broadcast(),
        },
        sys.stdout,
        indent=1,
    )
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
