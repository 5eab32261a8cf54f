#!/bin/sh
# Regenerates every study in docs/study, as the README's tables report them, with the release
# binary (`cargo build --release -p ajar-cli`); about 25 minutes on a 2-core machine.
set -e
cd "$(dirname "$0")/../.."
A=${AJAR:-target/release/ajar}
O=docs/study
$A eval --suite paper31 --out $O/paper31
$A eval --suite paper31 --frames none --floor carpet --out $O/carpet
$A eval --suite paper31 --frames none --floor tile --out $O/tile
$A eval --suite paper31 --frames none --no-contact-correction --out $O/no_touch
$A eval --suite paper31 --frames none --no-wrist-compliance --out $O/no_compliance
$A eval --suite paper31 --frames none --planner baseline --out $O/baseline
$A eval --suite paper31 --frames none --perception gt2d --out $O/gt2d
$A eval --suite paper31 --frames none --driver ideal --out $O/ideal_driver
$A eval --suite paper31 --frames none --radius-error 0,0.025,0.05,0.075,0.1,0.125,0.15 --out $O/radius
$A eval --suite large --episodes 300 --frames none --out $O/large300
$A eval --suite large --episodes 100 --frames none --radius-error 0,0.05,0.1,0.15 --out $O/large_radius
