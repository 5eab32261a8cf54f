#!/usr/bin/env bash
# Interoperability with two independent DDS implementations, the two ROS 2 Humble ships:
# - Eclipse Cyclone DDS (Python, from PyPI): a Cyclone node publishes sensor_msgs/JointState as
#   ROS 2 does and ajar reads it exactly; ajar's sim-driver publishes joint states and the
#   Cyclone node reads them.
# - eProsima Fast DDS (Humble's default; C++, Debian's libfastrtps-dev, built here with
#   fastddsgen): the same two checks, then the Fast DDS peer calls a std_srvs/Trigger service of
#   the sim-driver (rmw_fastrtps_cpp's service mapping), reads a colour image (fragmented), and
#   runs a FollowJointTrajectory goal through the action's send_goal/get_result services.
# Loopback only, unicast discovery. Every step has a timeout; any failure fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
AJAR=${AJAR:-target/debug/ajar}
[ -x "$AJAR" ] || cargo build -p ajar-cli
T0=$(date +%s)
PIDS=()
LOGS=$(mktemp -d)
# On the way out: the background nodes stopped; on a failure, what the sim-drivers said.
cleanup() {
    local rc=$?
    for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
    if [ $rc -ne 0 ]; then
        for f in "$LOGS"/*; do [ -s "$f" ] && { echo "--- $f" >&2; tail -20 "$f" >&2; }; done
        echo "interop: FAILED" >&2
    fi
    rm -rf "$LOGS"
}
trap cleanup EXIT

# The last of ajar's joint-states lines is exactly what the peer (named $2) published.
check_joint_states() {
    python3 - "$1" "$2" <<'PY'
import json, sys
state = json.loads(sys.argv[1].splitlines()[-1])
# ... with the arm's extension also under the name trajectory goals use (joint_arm).
assert state["name"] == ["joint_lift", "wrist_extension", "joint_wrist_yaw", "joint_head_pan", "joint_arm"], state
assert state["position"] == [0.6125, 0.25, 1.5, -0.75, 0.25], state
assert state["effort"] == [1.0, 2.0, 3.0, 4.0, 2.0], state
print(f"ajar read {sys.argv[2]}'s joint states exactly")
PY
}

# ---- Eclipse Cyclone DDS ----------------------------------------------------------------------
python3 -m pip install --quiet --disable-pip-version-check cyclonedds 2>&1 | grep -v -i "warning" || true
SCRIPT=crates/ajar-ros/interop/cyclone_joint_states.py
# Cyclone on loopback, finding peers by unicast (RustDDS also announces itself to 127.0.0.1).
CYCLONE_URI='<CycloneDDS><Domain><General><Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>'
export CYCLONEDDS_URI=$CYCLONE_URI

# 1. Cyclone publishes, ajar reads.
timeout 50 python3 "$SCRIPT" publish --domain 81 --seconds 40 &
PUB=$!
PIDS+=($PUB)
OUT=$(timeout 40 "$AJAR" joint-states --domain 81 --count 3)
kill $PUB 2>/dev/null || true
echo "$OUT" | head -1
check_joint_states "$OUT" "Cyclone DDS"

# 2. ajar publishes (its simulated stretch_driver), Cyclone reads.
timeout 70 "$AJAR" sim-driver --seed 5 --domain 82 --max-seconds 60 > "$LOGS/sim-driver-82" 2>&1 &
DRV=$!
PIDS+=($DRV)
timeout 60 python3 "$SCRIPT" subscribe --domain 82 --count 20 --timeout 50
kill $DRV 2>/dev/null || true
T1=$(date +%s)
echo "interop: Cyclone DDS ok ($((T1 - T0)) s)"

# ---- eProsima Fast DDS ------------------------------------------------------------------------
unset CYCLONEDDS_URI
# Installs Fast DDS when missing, generates the IDL's C++ (gitignored build/), compiles the peer.
PEER=$(timeout 600 bash crates/ajar-ros/interop/fastdds/build.sh)
T2=$(date +%s)
echo "Fast DDS peer built ($(dpkg-query -W -f='libfastrtps ${Version}' libfastrtps-dev), $((T2 - T1)) s)"

# 1. Fast DDS publishes, ajar reads.
timeout 50 "$PEER" publish --domain 83 --seconds 40 &
PUB=$!
PIDS+=($PUB)
OUT=$(timeout 40 "$AJAR" joint-states --domain 83 --count 3)
kill $PUB 2>/dev/null || true
echo "$OUT" | head -1
check_joint_states "$OUT" "Fast DDS"

# 2.-5. ajar's sim-driver, with Fast DDS's service mapping (as on a Stretch: Humble's default
# RMW), and the Fast DDS peer: joint states, a Trigger service, a colour image, the action.
RMW_IMPLEMENTATION=rmw_fastrtps_cpp timeout 70 "$AJAR" sim-driver --seed 5 --domain 84 \
    --max-seconds 60 > "$LOGS/sim-driver-84" 2>&1 &
DRV=$!
PIDS+=($DRV)
timeout 45 "$PEER" subscribe --domain 84 --count 20 --timeout 40
timeout 25 "$PEER" trigger --domain 84 --service /switch_to_position_mode --timeout 20
# The sim-driver's head camera: a D435i's raw colour stream, 640 x 480 (ajar-sim's camera.rs),
# 921,600 bytes a frame. The peer's UDP sockets take 4 MiB (its --socket-buffer default): with
# the OS default (208 KiB) a Fast DDS reader gets ajar's frames only now and then.
RMEM_MAX=$(cat /proc/sys/net/core/rmem_max 2>/dev/null || echo 0)
[ "$RMEM_MAX" -ge 4194304 ] ||
    echo "warning: net.core.rmem_max is $RMEM_MAX (< 4 MiB): the Fast DDS image check may be slow" >&2
timeout 25 "$PEER" image --domain 84 --width 640 --height 480 --timeout 20
timeout 25 "$PEER" action --domain 84 --timeout 20
kill $DRV 2>/dev/null || true
T3=$(date +%s)
echo "interop: Fast DDS ok ($((T3 - T2)) s)"
echo "interop: ok ($((T3 - T0)) s)"
