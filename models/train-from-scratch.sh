#!/usr/bin/env bash
# Trains a MobileNetV2 detector in one run from the ImageNet trunk, on data this script makes
# with today's `ajar dataset` (so the run can be replayed, unlike the shipped model's five
# rounds: see models/README.md): 2,000 randomised views of generated rooms, 1,500 views of
# kitchens (a fifth of them looking up at wall cabinets) and DoorDetect's 1,198 real photos with
# boxes (its room and fridge doors ignored; its labels come with no stated licence). 6,000 steps
# of 2 images, about 2 hours on 2 cores with nothing else running. Run it again after an
# interruption: it resumes from the last checkpoint (every 100 steps).
#
#   bash models/train-from-scratch.sh [OUT.safetensors]     (default data/scratch/scratch.safetensors)
#
# SHARED names the folder holding pretrained/ and real-train/ (default ../shared).
set -euo pipefail
cd "$(dirname "$0")/.."
shared=${SHARED:-../shared}
out=${1:-data/scratch/scratch.safetensors}
cargo build --release -p ajar-cli
ajar=target/release/ajar
[ -f data/scratch_sim/annotations.json ] ||
  "$ajar" dataset --n 2000 --seed 0 --out data/scratch_sim
[ -f data/sim_up/annotations.json ] ||
  "$ajar" dataset --n 1500 --seed 600000 --environment kitchen --out data/sim_up
[ -f data/doordetect_noneg/annotations.json ] ||
  "$ajar" dataset import --coco "$shared/real-train/doordetect/annotations.coco.json" \
    --images "$shared/real-train/doordetect/images" \
    --map cabinet_door=front,handle=handle,door=ignore,refrigerator_door=ignore \
    --out data/doordetect_noneg
mkdir -p "$(dirname "$out")"
start=()
[ -f "$out" ] && start=(--resume "$out")
"$ajar" train --data data/scratch_sim:1 --data data/sim_up:0.6 --data data/doordetect_noneg:0.5 \
  --settings models/train-settings-scratch.toml \
  --backbone-weights "$shared/pretrained/mobilenetv2/mobilenetv2_1.0_224_imagenet.safetensors" \
  --out "$out" "${start[@]}"
