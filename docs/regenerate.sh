#!/usr/bin/env bash
# Regenerates every report committed under docs/study and docs/eval, and the imported objects'
# renders under docs/renders (about 35 minutes on a 2-core machine). Records are the same on any
# machine and thread count; wall times are not.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p ajar-cli
ajar=target/release/ajar
study() { local out=$1; shift; rm -rf "docs/study/$out"; "$ajar" eval --out "docs/study/$out" "$@"; }
evaluate() { local out=$1; shift; rm -rf "docs/eval/$out"; "$ajar" eval --out "docs/eval/$out" --suite large --episodes 100 "$@"; }

# The study (paper31 and 300 unseen rooms), learned detector unless named.
study paper31
study carpet --floor carpet --frames none
study tile --floor tile --frames none
study no_touch --no-contact-correction --frames none
study no_compliance --no-wrist-compliance --frames none
study ideal_driver --driver ideal --frames none
study baseline --planner baseline --frames none
study gt2d --perception gt2d --frames none
study truth_map --scene truth --frames none
study no_map --scene none --frames none
study radius --radius-error 0,0.025,0.05,0.075,0.1,0.125,0.15 --frames none
study large_radius --suite large --episodes 100 --radius-error 0,0.05,0.1,0.15 --frames none
study large300 --suite large --episodes 300 --frames none
# The same 100 unseen rooms as docs/eval/*_heldout, with the wider front designs (bars along
# door edges, corner knobs, tall pull-outs, glass doors, centre stiles).
study wide_gt2d --suite wide --episodes 100 --seed 1000000 --perception gt2d --frames none
study wide_model --suite wide --episodes 100 --seed 1000000 --frames none

# Conditions on the 100 rooms of seeds 0-99 (the detector trained on other views of them),
# and on 100 rooms it never saw.
evaluate gt2d --seed 0 --perception gt2d --frames none
evaluate model --seed 0 --frames none
evaluate no_touch --seed 0 --perception gt2d --no-contact-correction --frames none
evaluate arm_only --seed 0 --perception gt2d --no-whole-body --frames none
evaluate baseline --seed 0 --perception gt2d --planner baseline --frames none
evaluate no_look --seed 0 --perception gt2d --no-look-again --frames none
evaluate gt2d_heldout --seed 1000000 --perception gt2d --frames none
evaluate model_heldout --seed 1000000 --frames none

# Other people's cabinets: the example objects of docs/examples/objects (a ROS package, a
# PartNet-Mobility folder read y-up, plain primitives), each in 10 generated rooms, and how
# each looks on camera (drawn from its own meshes).
study objects_gt2d --suite dir:docs/examples/objects --episodes 10 --perception gt2d --frames none
study objects_model --suite dir:docs/examples/objects --episodes 10 --frames none
for object in docs/examples/objects/cupboard.urdf \
    docs/examples/objects/kitchen_cabinet_description/urdf/kitchen_cabinet.urdf \
    docs/examples/objects/partnet_dresser/mobility.urdf; do
  name=$(basename "$(dirname "$object")")
  [ "$name" = objects ] && name=$(basename "$object" .urdf)
  [ "$name" = urdf ] && name=$(basename "$(dirname "$(dirname "$object")")")
  rm -rf "docs/renders/imported_$name"
  "$ajar" scene show --scene "$object" --out "docs/renders/imported_$name"
  # Only the pictures the README shows.
  find "docs/renders/imported_$name" -type f ! -name rgb_upright.png ! -name depth_upright.png \
    ! -name overlay.png -delete
done

# Two generated rooms with the wider designs: glass doors (seed 16), a door pair with a centre
# stile (seed 44).
for seed in 16 44; do
  rm -rf "docs/renders/wide_$seed"
  "$ajar" scene render --seed "$seed" --wide --out "docs/renders/wide_$seed"
  find "docs/renders/wide_$seed" -type f ! -name rgb_upright.png ! -name overlay.png -delete
done
