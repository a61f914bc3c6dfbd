#!/usr/bin/env bash
# Measures the fine-map targets of docs/performance.md for two builds in one run:
# the code before the issue (BASE_REV, default 3cfbeb5, built from a git worktree in a temp
# directory with its own target directory, kept in target/perf-base for the next run) and
# the working tree. Prints one line per target: the figure of each build, the ratio to the
# same-run baseline and the before/after ratio. Release builds; --threads 1 except the sweep
# (2 threads, as the target says). Needs ../shared/maps/ros (depot, tb3_sandbox); part 1 also
# runs an office-sized map at 0.1 m it generates (urban, 540 x 587 cells).
#
# Usage: bash scripts/performance-fine.sh [OUT_DIR]      (default runs/performance-fine)
# Environment: BASE_REV (default 3cfbeb5); SEEDS (seeds per fine-map run, default 3);
#   SKIP="fine sweep growth big" leaves those parts out (fine: parts 1 and 2);
#   BIG_SIDES="base head" runs part 5 with both builds (default: the working tree only).
# Per robot-step = Σ wall_s / (Σ steps × robots) over the run's summary.csv.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
base_rev=${BASE_REV:-3cfbeb5}
seeds=${SEEDS:-3}
skip=" ${SKIP:-} "
out=${1:-runs/performance-fine}
ros=../shared/maps/ros
if [ ! -f "$ros/depot.yaml" ] || [ ! -f "$ros/tb3_sandbox.yaml" ]; then
  echo "needs $ros/depot.yaml and $ros/tb3_sandbox.yaml (the shared maps)" >&2
  exit 1
fi
ros=$(cd "$ros" && pwd)
mkdir -p "$out"
out=$(cd "$out" && pwd)

echo "== building $base_rev ($(git rev-parse --short "$base_rev")) in a worktree, target/perf-base"
tmp=$(mktemp -d)
cleanup() { git worktree remove --force "$tmp/base" 2>/dev/null || true; rm -rf "$tmp"; }
trap cleanup EXIT
git worktree add --quiet --detach "$tmp/base" "$base_rev"
cargo build --release --quiet --manifest-path "$tmp/base/Cargo.toml" \
  --target-dir "$root/target/perf-base" -p mace-cli
cp "$root/target/perf-base/release/mace" "$out/mace-base"
echo "== building the working tree"
cargo build --release --quiet -p mace-cli
cp target/release/mace "$out/mace-head"

# per_rs DIR: seconds per robot-step of a run directory.
per_rs() { python3 - "$1" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(f"{sys.argv[1]}/summary.csv")))
wall = sum(float(r["wall_s"]) for r in rows)
rs = sum(int(r["steps"]) * int(r["team_size"]) for r in rows)
print(wall / rs)
PY
}
steps_of() { python3 -c "import csv,sys; print(sum(int(r['steps']) for r in csv.DictReader(open(sys.argv[1]+'/summary.csv'))))" "$1"; }
ms() { python3 -c "print(f'{$1*1e3:.3f}')"; }
ratio() { python3 -c "print(f'{$1/$2:.2f}')"; }
# run SIDE NAME ARGS…: one run of the SIDE binary into $out/SIDE-NAME.
run() {
  local side=$1 name=$2
  shift 2
  rm -rf "$out/$side-$name"
  "$out/mace-$side" run "$@" --log none --out "$out/$side-$name" >/dev/null 2>"$out/$side-$name.log"
}
fine_args=(--seeds "$seeds" --strategy opportunistic --threads 1)
# The long-sensor config: the shipped maze config with a 100 m LiDAR and 10 m per step (a
# whole file, since the base build's --config replaces the map's config).
sed -e 's/^lidar_range_m: .*/lidar_range_m: 100.0/' -e 's/^speed_m_per_step: .*/speed_m_per_step: 10.0/' \
  configs/maze.yaml >"$out/maze-long.yaml"

if [[ $skip != *" fine "* ]]; then
echo "== 1. fine maps (native resolution, defaults scaled for them) and long sensors against maze; opportunistic, $seeds seeds, 1 thread"
# An office-sized SLAM-like map at 0.1 m, 540 x 587 cells (317 000, like a floor of an
# office building): the shipped urban generator at that many cells, rendered to a PNG one
# pixel per cell, declared at 0.1 m per cell in a ROS map_server YAML.
"$out/mace-head" map generate --generator urban --width-m 540 --height-m 587 --out "$out/office.map" >/dev/null
"$out/mace-head" map show --map "$out/office.map" --png "$out/office.png" >/dev/null
printf 'image: office.png\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n' \
  >"$out/office.yaml"
# The two builds alternate run by run, so that the machine's drift hits both alike.
declare -A per
for name in maze depot tb3 office maze-long; do
  for side in base head; do
    case $name in
      maze) run "$side" maze --map maze "${fine_args[@]}" ;;
      depot) run "$side" depot --map "$ros/depot.yaml" "${fine_args[@]}" ;;
      tb3) run "$side" tb3 --map "$ros/tb3_sandbox.yaml" "${fine_args[@]}" ;;
      office) run "$side" office --map "$out/office.yaml" "${fine_args[@]}" ;;
      maze-long) run "$side" maze-long --map maze --config "$out/maze-long.yaml" "${fine_args[@]}" ;;
    esac
    per[$side-$name]=$(per_rs "$out/$side-$name")
  done
done
for name in depot tb3 office maze-long; do
  for side in base head; do
    echo "$name ($side): $(ms "${per[$side-$name]}") ms per robot-step ($(steps_of "$out/$side-$name") steps), maze $(ms "${per[$side-maze]}") ms: $(ratio "${per[$side-$name]}" "${per[$side-maze]}")x maze"
  done
  echo "$name: before/after per robot-step $(ratio "${per[base-$name]}" "${per[head-$name]}")x faster; target at most 10x maze: $(python3 -c "print('met' if ${per[head-$name]} <= 10 * ${per[head-maze]} else 'NOT met')")"
done

echo "== 2. resampling: depot at --cell-size 0.1 and 0.2 (working tree)"
for c in 0.1 0.2; do
  run head "depot-$c" --map "$ros/depot.yaml" "${fine_args[@]}" --cell-size "$c"
  p=$(per_rs "$out/head-depot-$c")
  warn=$(grep -c "warning" "$out/head-depot-$c.log" || true)
  echo "depot at $c m: $(ms "$p") ms per robot-step ($(steps_of "$out/head-depot-$c") steps), $(ratio "${per[head-depot]}" "$p")x faster than at 0.05 m; warnings: $warn"
  grep "warning" "$out/head-depot-$c.log" | sed 's/^/  /' || true
done
fi

strip_wall() { python3 - "$1" 2>/dev/null <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
drop = [i for i, h in enumerate(rows[0]) if h in ("planner_s", "wall_s")]
for r in rows:
    print(",".join(v for i, v in enumerate(r) if i not in drop))
PY
}
if [[ $skip != *" sweep "* ]]; then
  echo "== 3. the paper's sweep: 4 maps x 3 strategies x 20 seeds, --log none, 2 threads"
  declare -A sweep
  for side in base head; do
    rm -rf "$out/$side-sweep"
    start=$(date +%s.%N)
    "$out/mace-$side" run --map maze,tunnels,tunnels_modified,urban --strategy mace,rendezvous,opportunistic --seeds 20 --log none \
      --threads 2 --out "$out/$side-sweep" >/dev/null 2>"$out/$side-sweep.log"
    sweep[$side]=$(python3 -c "print(round($(date +%s.%N) - $start, 1))")
  done
  same=$(cmp -s <(strip_wall "$out/base-sweep/summary.csv") <(strip_wall "$out/head-sweep/summary.csv") \
    && cmp -s "$out/base-sweep/progress.csv" "$out/head-sweep/progress.csv" && echo identical || echo DIFFERENT)
  echo "sweep: before ${sweep[base]} s, after ${sweep[head]} s, $(ratio "${sweep[base]}" "${sweep[head]}")x faster (targets: at most 60 s, at least 1.6x); summary.csv (timing aside) and progress.csv $same"
fi

if [[ $skip != *" growth "* ]]; then
  echo "== 4. growth: generated urban at 1x, 2x, 4x the shipped area (600 x 500 m); opportunistic, 2 seeds, 1 thread"
  prev=""
  for dims in "600 500" "849 707" "1200 1000"; do
    set -- $dims
    "$out/mace-head" map generate --generator urban --width-m "$1" --height-m "$2" --out "$out/urban_$1.map" >/dev/null
    declare -A g
    for side in base head; do
      run "$side" "grow-$1" --map "$out/urban_$1.map" --seeds 2 --strategy opportunistic --threads 1
      g[$side]=$(per_rs "$out/$side-grow-$1")
    done
    line="urban ${1}x${2}: before $(ms "${g[base]}") ms, after $(ms "${g[head]}") ms per robot-step ($(ratio "${g[base]}" "${g[head]}")x faster)"
    if [ -n "$prev" ]; then line="$line; after, per doubling of the area $(ratio "${g[head]}" "$prev")x (target: at most 1.2x)"; fi
    echo "$line"
    prev=${g[head]}
  done
fi

if [[ $skip != *" big "* ]]; then
  echo "== 5. a 1.7-million-cell map: generated urban 1700 x 1000 m, one 3-robot trial (opportunistic, seed 0)"
  "$out/mace-head" map generate --generator urban --width-m 1700 --height-m 1000 --out "$out/urban_1700.map" >/dev/null
  for side in ${BIG_SIDES:-head}; do
    rm -rf "$out/$side-big"
    /usr/bin/time -f "%e %M" -o "$out/$side-big.time" "$out/mace-$side" run --map "$out/urban_1700.map" \
      --seeds 1 --strategy opportunistic --threads 1 --log none --out "$out/$side-big" >/dev/null 2>"$out/$side-big.log"
    read -r secs kb <"$out/$side-big.time"
    echo "urban 1700x1000 ($side): $secs s, peak $((kb / 1024)) MB, $(steps_of "$out/$side-big") steps, finished $(python3 -c "import csv; print(next(csv.DictReader(open('$out/$side-big/summary.csv')))['finished'])") (target: within 500 MB)"
  done
fi
