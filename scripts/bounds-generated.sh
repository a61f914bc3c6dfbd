#!/usr/bin/env bash
# The information bounds on generated maps: every generator at two sizes (generator seed 7),
# Opportunistic with line of sight against perfect communication and no communication, seeds
# 0–19, paired by seed. The terminal table per map (and comparisons.csv) says whether perfect
# communication is faster than Opportunistic (interval wholly below 0) and whether no
# communication is slower than perfect communication.
#
# Usage: bash scripts/bounds-generated.sh [OUT_DIR]   (default runs/bounds-generated; the
# maps go to OUT_DIR/maps). Takes about 4 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/bounds-generated}
cargo build --release -q -p mace-cli
mace=target/release/mace
mkdir -p "$out/maps"
maps=()
gen() { # generator width height tag
  "$mace" map generate --generator "$1" --width-m "$2" --height-m "$3" --seed 7 --out "$out/maps/$1_$4.map" >/dev/null
  maps+=("$out/maps/$1_$4.map")
}
gen maze 150 150 a; gen maze 300 300 b
for g in tunnels tunnels_modified; do gen "$g" 300 210 a; gen "$g" 450 315 b; done
gen urban 300 250 a; gen urban 420 350 b
rm -rf "$out/run"
"$mace" run --map "$(IFS=,; echo "${maps[*]}")" --strategy opportunistic,bounds --seeds 20 \
  --log none --out "$out/run"
