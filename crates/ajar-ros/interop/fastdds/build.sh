#!/usr/bin/env bash
# Builds the Fast DDS interop peer: installs Fast DDS 2.9, Fast CDR 1.0 and Fast DDS Gen 2.3
# (Debian bookworm's packages) when missing, generates the C++ of ros2_types.idl into build/
# (gitignored, never committed) and compiles build/peer. Prints the path of the peer.
# Run by .ci/interop.sh; BUILD_DIR overrides where it builds.
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
BUILD_DIR=${BUILD_DIR:-$HERE/build}
PACKAGES=(libfastrtps-dev libfastcdr-dev fastddsgen)
missing=()
for p in "${PACKAGES[@]}"; do
    dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO=sudo
    echo "installing ${missing[*]}" >&2
    $SUDO apt-get install -y --no-install-recommends "${missing[@]}" >&2 ||
        { $SUDO apt-get update >&2 && $SUDO apt-get install -y --no-install-recommends "${missing[@]}" >&2; }
fi
mkdir -p "$BUILD_DIR/gen"
# Regenerated and rebuilt only when the IDL or the peer changed.
if [ ! -x "$BUILD_DIR/peer" ] || [ "$HERE/ros2_types.idl" -nt "$BUILD_DIR/peer" ] ||
    [ "$HERE/peer.cpp" -nt "$BUILD_DIR/peer" ] || [ "$0" -nt "$BUILD_DIR/peer" ]; then
    (cd "$BUILD_DIR/gen" && fastddsgen -replace -d "$BUILD_DIR/gen" "$HERE/ros2_types.idl") \
        > "$BUILD_DIR/fastddsgen.log" 2>&1 || { cat "$BUILD_DIR/fastddsgen.log" >&2; exit 1; }
    g++ -std=c++14 -O1 -w -I"$BUILD_DIR/gen" -o "$BUILD_DIR/peer.tmp" "$HERE/peer.cpp" \
        "$BUILD_DIR/gen/ros2_types.cxx" "$BUILD_DIR/gen/ros2_typesPubSubTypes.cxx" \
        -lfastrtps -lfastcdr -lpthread
    mv "$BUILD_DIR/peer.tmp" "$BUILD_DIR/peer"
fi
echo "$BUILD_DIR/peer"
