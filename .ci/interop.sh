#!/usr/bin/env bash
# Interoperability with an independent DDS (Eclipse Cyclone DDS, from PyPI): a Cyclone node
# publishes sensor_msgs/JointState as ROS 2 does and ajar reads it exactly; ajar's sim-driver
# publishes joint states and the Cyclone node reads them. Loopback only, unicast discovery.
set -euo pipefail
cd "$(dirname "$0")/.."
AJAR=${AJAR:-target/debug/ajar}
[ -x "$AJAR" ] || cargo build -p ajar-cli
python3 -m pip install --quiet --disable-pip-version-check cyclonedds 2>&1 | grep -v -i "warning" || true
SCRIPT=crates/ajar-ros/interop/cyclone_joint_states.py
# Cyclone on loopback, finding peers by unicast (RustDDS also announces itself to 127.0.0.1).
export CYCLONEDDS_URI='<CycloneDDS><Domain><General><Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>'

# 1. Cyclone publishes, ajar reads.
python3 "$SCRIPT" publish --domain 81 --seconds 40 &
PUB=$!
OUT=$("$AJAR" joint-states --domain 81 --count 3)
kill $PUB 2>/dev/null || true
echo "$OUT" | head -1
python3 - "$OUT" <<'PY'
import json, sys
state = json.loads(sys.argv[1].splitlines()[-1])
# ... with the arm's extension also under the name trajectory goals use (joint_arm).
assert state["name"] == ["joint_lift", "wrist_extension", "joint_wrist_yaw", "joint_head_pan", "joint_arm"], state
assert state["position"] == [0.6125, 0.25, 1.5, -0.75, 0.25], state
assert state["effort"] == [1.0, 2.0, 3.0, 4.0, 2.0], state
print("ajar read Cyclone DDS's joint states exactly")
PY

# 2. ajar publishes (its simulated stretch_driver), Cyclone reads.
"$AJAR" sim-driver --seed 5 --domain 82 --max-seconds 60 > /dev/null 2>&1 &
DRV=$!
python3 "$SCRIPT" subscribe --domain 82 --count 20 --timeout 50
kill $DRV 2>/dev/null || true
echo "interop: ok"
