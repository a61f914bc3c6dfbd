#!/usr/bin/env bash
# Livelock soak: every MACE-named strategy must finish every trial on generated maps of every
# generator, sizes 60–200 m, two trial seeds each. Exits 1 and names the trials that did not
# finish (coverage target not reached by max_steps).
#
# Usage: bash scripts/soak-generated.sh [OUT_DIR] [MAPS_PER_GENERATOR]
#   (defaults runs/soak-generated and 12; the maps go to OUT_DIR/maps). The default, 48 maps x
#   every MACE-named strategy x 2 seeds, takes a few minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/soak-generated}
per=${2:-12}
cargo build --release -q -p mace-cli
mace=target/release/mace
mkdir -p "$out/maps"
strategies=$("$mace" run --help | awk '$1 ~ /^mace(-[a-z]+)*$/ { print $1 }' | paste -sd, -)
maps=()
for g in maze tunnels tunnels_modified urban; do
  for ((k = 0; k < per; k++)); do
    # Widths and heights spread over 60–200 m, a different generator seed per map.
    w=$((60 + (k * 37 + 11) % 141))
    h=$((60 + (k * 53 + 29) % 141))
    seed=$((1000 + k))
    f="$out/maps/${g}_${w}x${h}_s${seed}.map"
    # Some generators cannot place their features at some sizes; those maps are skipped.
    if ! "$mace" map generate --generator "$g" --width-m "$w" --height-m "$h" --seed "$seed" \
      --out "$f" >/dev/null 2>"$out/maps/error.txt"; then
      echo "skipped $g ${w}x${h} seed $seed: $(tail -1 "$out/maps/error.txt")"
      continue
    fi
    maps+=("$f")
  done
done
rm -rf "$out/run"
"$mace" run --map "$(IFS=,; echo "${maps[*]}")" --strategy "$strategies" --seeds 2 \
  --log none --out "$out/run" >"$out/run.log" 2>&1
total=$(($(wc -l <"$out/run/summary.csv") - 1))
unfinished=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
  $col["finished"] != "true" { print $col["map"], $col["strategy"], "seed", $col["seed"], "coverage", $col["shared_coverage"] }' \
  "$out/run/summary.csv")
echo "strategies: $strategies"
echo "$total trials on ${#maps[@]} maps"
if [[ -n $unfinished ]]; then
  echo "did not finish:"
  echo "$unfinished"
  exit 1
fi
echo "every trial finished"
