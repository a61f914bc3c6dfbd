#!/usr/bin/env bash
# Runs the same `mace run` with two builds — a git revision (default `main`) and the working
# tree — and compares them: whether summary.csv (without the wall-clock columns planner_s and
# wall_s, and without columns only one side has) and progress.csv (rows at steps both sides
# record) are byte-identical, and, per map and strategy, the mean finish step of each side
# with the paired per-seed differences (head − base; negative = the working tree is faster).
#
# Usage: bash scripts/compare-runs.sh [BASE_REV] [OUT_DIR] [-- RUN ARGS…]
#   default RUN ARGS: --map maze,tunnels,tunnels_modified,urban --strategy mace,rendezvous,opportunistic --seeds 20 --log none
#   (the paper's three by name, which every build knows; add perfect-comm,no-comm for the bounds)
# Also prints each side's wall time for its run and their ratio (both builds, same machine,
# one after the other, so compare ratios only within one run of the script).
# Examples:
#   bash scripts/compare-runs.sh main runs/identity            # a refactor changes nothing
#   bash scripts/compare-runs.sh main runs/fix -- --map maze,tunnels,tunnels_modified,urban \
#     --seeds 20 --seed-base 100 --strategy mace --log none    # what a fix changes
# The other files of the run directories — windows.csv, aggregate.csv, comparisons.csv and
# every figure under plots/ — are compared byte for byte.
# IGNORE_COLUMNS="a b" leaves more summary.csv columns out of the comparison (a counter whose
# definition changed on purpose).
# REPORT_FROM=DIR also rebuilds the report of the finished experiment in DIR with each build
# (`mace experiment --report-only` on a copy of DIR) and compares the two docs directories
# (results.md and every figure, the CFB figures included) byte for byte.
# Exit status: 0 when every compared file is identical, 3 when one differs.
# The base revision is exported with `git archive` (the repository is not touched) and built
# with the working tree's target directory, so only the workspace crates are compiled again.
set -euo pipefail
cd "$(dirname "$0")/.."
base_rev=main
out=runs/compare
if [ $# -gt 0 ] && [ "$1" != "--" ]; then base_rev=$1; shift; fi
if [ $# -gt 0 ] && [ "$1" != "--" ]; then out=$1; shift; fi
if [ $# -gt 0 ] && [ "$1" = "--" ]; then shift; fi
if [ $# -gt 0 ]; then
  run_args=("$@")
else
  run_args=(--map maze,tunnels,tunnels_modified,urban --strategy mace,rendezvous,opportunistic --seeds 20 --log none)
fi
mkdir -p "$out"
out=$(cd "$out" && pwd)
target=$(pwd)/target

# Both builds share the target directory and compile to the same file names, so each must
# find its sources newer than the other's outputs: the base is extracted with fresh mtimes
# (tar -m), the working tree's crates are touched, and each binary is checked to be new.
build() { # build SIDE MANIFEST
  local stamp="$out/.build-$1"
  touch "$stamp"
  sleep 1
  cargo build --release --quiet --manifest-path "$2" --target-dir "$target" -p mace-cli
  if [ ! "$target/release/mace" -nt "$stamp" ]; then
    echo "the $1 binary was not rebuilt" >&2
    exit 1
  fi
  cp "$target/release/mace" "$out/mace-$1"
}
echo "== building $base_rev ($(git rev-parse --short "$base_rev"))"
rm -rf "$out/base-src" "$out/base" "$out/head"
mkdir -p "$out/base-src"
git archive "$base_rev" | tar -x -m -C "$out/base-src"
build base "$out/base-src/Cargo.toml"
echo "== building the working tree"
find crates benches -name '*.rs' -exec touch {} +
build head Cargo.toml

declare -A wall
for side in base head; do
  echo "== mace run ${run_args[*]} ($side)"
  start=$(date +%s.%N)
  "$out/mace-$side" run "${run_args[@]}" --out "$out/$side" >"$out/$side.txt" 2>"$out/$side.log"
  wall[$side]=$(python3 -c "print(f'{$(date +%s.%N) - $start:.1f}')")
  echo "   wall time: ${wall[$side]} s"
done
echo "wall time: base ${wall[base]} s, head ${wall[head]} s: head $(python3 -c "print(f'{${wall[base]} / ${wall[head]}:.2f}')")x as fast (one run each, base first)"

same_files=true
for f in windows.csv aggregate.csv comparisons.csv plots; do
  if [ -e "$out/base/$f" ] || [ -e "$out/head/$f" ]; then
    if diff -rq "$out/base/$f" "$out/head/$f" >/dev/null; then
      echo "$f: identical"
    else
      echo "$f: DIFFERENT"; same_files=false
    fi
  fi
done
if [ -n "${REPORT_FROM:-}" ]; then
  for side in base head; do
    echo "== mace experiment --report-only from $REPORT_FROM ($side)"
    rm -rf "$out/$side-experiment" "$out/$side-docs"
    cp -r "$REPORT_FROM" "$out/$side-experiment"
    "$out/mace-$side" experiment --report-only --out "$out/$side-experiment" \
      --docs "$out/$side-docs" >"$out/$side-report.log" 2>&1
  done
  if diff -rq "$out/base-docs" "$out/head-docs" >/dev/null; then
    echo "report (results.md and its figures): identical"
  else
    echo "report (results.md and its figures): DIFFERENT"; same_files=false
  fi
fi

status=0
python3 - "$out/base" "$out/head" "${IGNORE_COLUMNS:-}" <<'PY' || status=$?
import csv, statistics, sys
base, head, ignore = sys.argv[1], sys.argv[2], sys.argv[3].split()

def table(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]

def project(header, rows, cols):
    idx = [header.index(c) for c in cols]
    return [[r[i] for i in idx] for r in rows]

hb, rb = table(f"{base}/summary.csv")
hh, rh = table(f"{head}/summary.csv")
wall = {"planner_s", "wall_s"}
common = [c for c in hb if c in hh and c not in wall and c not in ignore]
only = sorted(((set(hb) ^ set(hh)) - wall) | (set(ignore) & set(hb) & set(hh)))
same_summary = project(hb, rb, common) == project(hh, rh, common)
pb_h, pb = table(f"{base}/progress.csv")
ph_h, ph = table(f"{head}/progress.csv")
step_b = {(r[0], r[1], r[2], r[3]) for r in pb}
step_h = {(r[0], r[1], r[2], r[3]) for r in ph}
both = step_b & step_h
same_progress = pb_h == ph_h and [r for r in pb if tuple(r[:4]) in both] == [
    r for r in ph if tuple(r[:4]) in both
]
note = f" (compared without {', '.join(only)}: one side lacks it or it is ignored)" if only else ""
print(f"summary.csv without planner_s, wall_s{note}: {'identical' if same_summary else 'DIFFERENT'}")
extra = len(step_b ^ step_h)
note = f" (on the steps both record; {extra} rows only one side has)" if extra else ""
print(f"progress.csv{note}: {'identical' if same_progress else 'DIFFERENT'}")

def finish(header, rows):
    ix = {c: header.index(c) for c in ("map", "strategy", "seed", "steps")}
    return {(r[ix["map"]], r[ix["strategy"]], int(r[ix["seed"]])): int(r[ix["steps"]]) for r in rows}

fb, fh = finish(hb, rb), finish(hh, rh)
print("finish steps per map and strategy (diff = head - base per seed; negative = head faster):")
print(f"{'map':<18}{'strategy':<15}{'seeds':>6}{'base mean':>11}{'head mean':>11}{'mean diff':>11}"
      f"{'diff %':>8}{'sd diff':>9}{'changed':>9}{'faster':>8}{'slower':>8}")
maps = list(dict.fromkeys(k[0] for k in fb))
groups = sorted({(m, s) for (m, s, _) in fb}, key=lambda k: (maps.index(k[0]), k[1]))
for m, s in groups:
    seeds = sorted(k[2] for k in fb if k[0] == m and k[1] == s and k in fh)
    if not seeds:
        continue
    b = [fb[(m, s, k)] for k in seeds]
    h = [fh[(m, s, k)] for k in seeds]
    d = [y - x for x, y in zip(b, h)]
    mb, mh, md = statistics.mean(b), statistics.mean(h), statistics.mean(d)
    sd = statistics.stdev(d) if len(d) > 1 else 0.0
    print(f"{m:<18}{s:<15}{len(seeds):>6}{mb:>11.1f}{mh:>11.1f}{md:>+11.1f}{100 * md / mb:>+7.1f}%"
          f"{sd:>9.1f}{sum(x != 0 for x in d):>9}{sum(x < 0 for x in d):>8}{sum(x > 0 for x in d):>8}")
    print("  per seed: " + " ".join(f"{k}:{x:+d}" for k, x in zip(seeds, d)))
sys.exit(0 if same_summary and same_progress else 3)
PY
$same_files || exit 3
exit $status
