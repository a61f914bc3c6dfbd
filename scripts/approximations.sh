#!/usr/bin/env bash
# The effect of the fine-map approximations on finish steps: the planning radius
# (`exploration.plan_radius_m`) and gains on blocks (`gain_cell_m`), which `scaled_for` turns
# on for maps finer than 1 m. Runs each map four ways on the same seeds — exact (`--exact`),
# radius only, blocks only, and the defaults (both) — with the paper's three strategies, and
# prints per map and strategy the mean finish step and the paired change against exact:
# mean of (steps - exact steps) / exact steps over seeds, with its 95 % t interval
# (positive = slower than exact). Also prints each way's time per robot-step. Release build.
#
# Usage: bash scripts/approximations.sh [OUT_DIR]     (default runs/approximations)
# Environment: MAPS (default: depot and tb3_sandbox from ../shared/maps/ros), SEEDS
#   (default 20), SEED_BASE (default 0), THREADS (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/approximations}
seeds=${SEEDS:-20}
seed_base=${SEED_BASE:-0}
threads=${THREADS:-2}
maps=${MAPS:-../shared/maps/ros/depot.yaml ../shared/maps/ros/tb3_sandbox.yaml}
for m in $maps; do
  [ -f "$m" ] || { echo "needs $m (the shared maps); set MAPS to other fine maps" >&2; exit 1; }
done
cargo build --release --quiet -p mace-cli
mace=target/release/mace
mkdir -p "$out"

# name and the flags that make it
ways=(exact radius blocks defaults)
flags() {
  case $1 in
    exact) echo "--exact" ;;
    radius) echo "--set gain_cell_m=0" ;;
    blocks) echo "--set exploration.plan_radius_m=0" ;;
    defaults) echo "" ;;
  esac
}

for m in $maps; do
  name=$(basename "$m" .yaml)
  for way in "${ways[@]}"; do
    dir="$out/$name-$way"
    if [ ! -f "$dir/summary.csv" ] || [ "$(($(wc -l <"$dir/summary.csv") - 1))" -lt $((3 * seeds)) ]; then
      rm -rf "$dir"
      # shellcheck disable=SC2046
      "$mace" run --map "$m" --strategy paper --seeds "$seeds" --seed-base "$seed_base" \
        --log none --threads "$threads" --out "$dir" $(flags "$way") >/dev/null
    fi
  done
done

# Column positions by header name, then the paired statistics.
report() {
  awk -F, -v way="$2" '
    FNR == 1 { file++; for (i = 1; i <= NF; i++) col[$i] = i; next }
    file == 1 { base[$col["strategy"] "," $col["seed"]] = $col["steps"]; next }
    {
      key = $col["strategy"] "," $col["seed"]
      s = $col["strategy"]
      n[s]++; sum[s] += $col["steps"]
      d = ($col["steps"] - base[key]) / base[key] * 100
      dsum[s] += d; dsq[s] += d * d
      wall += $col["wall_s"]; rsteps += $col["steps"] * $col["team_size"]
      unfinished += ($col["finished"] != "true")
    }
    END {
      for (s in n) {
        k = n[s]; mu = dsum[s] / k
        sd = k > 1 ? sqrt((dsq[s] - k * mu * mu) / (k - 1)) : 0
        # two-sided 95 % t quantiles for k - 1 degrees of freedom (k = 20: 2.093)
        t = (k == 20) ? 2.093 : (k == 10) ? 2.262 : (k == 5) ? 2.776 : 1.96
        h = t * sd / sqrt(k)
        verdict = (mu - h > 0) ? "slower" : (mu + h < 0) ? "faster" : "no clear difference"
        printf "  %-9s %-14s mean %7.1f  vs exact %+6.1f %% [%+6.1f, %+6.1f]  %s\n", way, s, sum[s] / k, mu, mu - h, mu + h, verdict
      }
      printf "  %-9s %.4f ms per robot-step, %d unfinished\n", way, 1000 * wall / rsteps, unfinished
    }' "$1/summary.csv" "$3/summary.csv" | sort
}

for m in $maps; do
  name=$(basename "$m" .yaml)
  echo "== $name (seeds $seed_base..$((seed_base + seeds - 1)), paired change in finish steps against exact; + = slower)"
  for way in "${ways[@]}"; do
    report "$out/$name-exact" "$way" "$out/$name-$way"
  done
done
