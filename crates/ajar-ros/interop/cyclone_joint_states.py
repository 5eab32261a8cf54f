#!/usr/bin/env python3
"""Interoperability of ajar's ROS 2 messages with an independent DDS: Eclipse Cyclone DDS.

`publish` sends sensor_msgs/JointState on /stretch/joint_states the way a ROS 2 node does (DDS
topic "rt/stretch/joint_states", type "sensor_msgs::msg::dds_::JointState_", reliable, volatile,
keep last 1: stretch_driver's QoS). `subscribe` reads that topic from ajar (its sim-driver) and
checks what arrives. Run by .ci/interop.sh; needs `pip install cyclonedds`.
"""

import argparse
import math
import sys
import time
from dataclasses import dataclass

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl.annotations import final
from cyclonedds.idl.types import float64, int32, sequence, uint32
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration


@dataclass
@final
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: int32
    nanosec: uint32


@dataclass
@final
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time
    frame_id: str


@dataclass
@final
class JointState(IdlStruct, typename="sensor_msgs::msg::dds_::JointState_"):
    header: Header
    name: sequence[str]
    position: sequence[float64]
    velocity: sequence[float64]
    effort: sequence[float64]


QOS = Qos(
    Policy.Reliability.Reliable(max_blocking_time=duration(milliseconds=100)),
    Policy.Durability.Volatile,
    Policy.History.KeepLast(1),
)
TOPIC = "rt/stretch/joint_states"
# What `publish` sends and ajar must read back exactly.
NAMES = ["joint_lift", "wrist_extension", "joint_wrist_yaw", "joint_head_pan"]
POSITIONS = [0.6125, 0.25, 1.5, -0.75]


def publish(domain: int, seconds: float) -> int:
    dp = DomainParticipant(domain)
    writer = DataWriter(dp, Topic(dp, TOPIC, JointState, qos=QOS), qos=QOS)
    end = time.time() + seconds
    k = 0
    while time.time() < end:
        now = time.time()
        stamp = Time(sec=int(now), nanosec=int((now % 1) * 1e9))
        writer.write(
            JointState(
                header=Header(stamp=stamp, frame_id="base_link"),
                name=NAMES,
                position=POSITIONS,
                velocity=[],
                effort=[1.0, 2.0, 3.0, 4.0],
            )
        )
        k += 1
        time.sleep(0.02)
    print(f"published {k} joint states", file=sys.stderr)
    return 0


def subscribe(domain: int, count: int, timeout: float) -> int:
    dp = DomainParticipant(domain)
    reader = DataReader(dp, Topic(dp, TOPIC, JointState, qos=QOS), qos=QOS)
    end = time.time() + timeout
    got = 0
    while time.time() < end and got < count:
        for sample in reader.take(N=10):
            names = list(sample.name)
            positions = list(sample.position)
            if "joint_lift" not in names or len(positions) != len(names):
                print(f"malformed joint state from ajar: {sample}", file=sys.stderr)
                return 1
            if not all(math.isfinite(p) for p in positions):
                print(f"non-finite position from ajar: {positions}", file=sys.stderr)
                return 1
            lift = positions[names.index("joint_lift")]
            if not 0.0 <= lift <= 1.1:
                print(f"joint_lift {lift} outside the Stretch's range", file=sys.stderr)
                return 1
            got += 1
        time.sleep(0.01)
    if got < count:
        print(f"only {got} of {count} joint states from ajar within {timeout} s", file=sys.stderr)
        return 1
    print(f"read {got} joint states from ajar (joint_lift {lift:.3f} m)")
    return 0


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("mode", choices=["publish", "subscribe"])
    p.add_argument("--domain", type=int, default=0)
    p.add_argument("--seconds", type=float, default=20.0)
    p.add_argument("--count", type=int, default=20)
    p.add_argument("--timeout", type=float, default=60.0)
    a = p.parse_args()
    if a.mode == "publish":
        return publish(a.domain, a.seconds)
    return subscribe(a.domain, a.count, a.timeout)


if __name__ == "__main__":
    sys.exit(main())
