#!/usr/bin/env bash
# Measures the performance targets of docs/performance.md on this machine, each against its
# baseline in the same run, and prints one line per target. Release build; takes about
# 20 minutes on 2 cores. Usage: bash scripts/performance.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/performance}
mkdir -p "$out"
cargo build --release --quiet
mace=target/release/mace
t() { /usr/bin/time -f "%e %M" "$@" 2>"$out/time.txt" >/dev/null; cat "$out/time.txt" | tail -1; }
csv_sum() { python3 - "$@" <<'PY'
import csv, sys
path, col = sys.argv[1], sys.argv[2]
print(sum(float(r[col]) for r in csv.DictReader(open(path))))
PY
}
strip_wall() { python3 - "$1" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
drop = [i for i, h in enumerate(rows[0]) if h in ("planner_s", "wall_s")]
for r in rows:
    print(",".join(v for i, v in enumerate(r) if i not in drop))
PY
}

echo "== 1. the paper's whole experiment, CSVs only, 2 threads vs 1 thread"
rm -rf "$out/exp2" "$out/exp1"
read -r wall2 rss2 < <(t $mace run --map maze,tunnels,tunnels_modified,urban --strategy mace,rendezvous,opportunistic --seeds 20 --log none --threads 2 --out "$out/exp2")
read -r wall1 rss1 < <(t $mace run --map maze,tunnels,tunnels_modified,urban --strategy mace,rendezvous,opportunistic --seeds 20 --log none --threads 1 --out "$out/exp1")
same=$(cmp <(strip_wall "$out/exp2/summary.csv") <(strip_wall "$out/exp1/summary.csv") && cmp "$out/exp2/progress.csv" "$out/exp1/progress.csv" && echo identical || echo DIFFERENT)
echo "experiment: 2 threads ${wall2} s, 1 thread ${wall1} s, speed-up $(python3 -c "print(round($wall1/$wall2, 2))")x, outputs $same (target: under 180 s, at least 1.8x)"

echo "== 2. memory and logging on the 20-seed urban run"
rm -rf "$out/urban-none" "$out/urban-full"
read -r wn rssn < <(t $mace run --map urban --seeds 20 --log none --threads 2 --out "$out/urban-none")
read -r wf rssf < <(t $mace run --map urban --seeds 20 --log full --threads 2 --out "$out/urban-full")
echo "urban 20 seeds: --log none ${wn} s peak $((rssn / 1024)) MB; --log full ${wf} s peak $((rssf / 1024)) MB; logging adds $(python3 -c "print(round(100*($wf-$wn)/$wn, 1))") % (targets: at most 150 MB, at most +50 %)"
du -sh "$out/urban-full/trials" | sed 's/^/urban logs: /'
rm -rf "$out/maze-full" && $mace run --map maze --seeds 1 --log full --threads 2 --out "$out/maze-full" >/dev/null
ls -l "$out/maze-full/trials" | awk 'NR>1 {printf "maze log %s: %.1f MB\n", $9, $5/1e6}'

echo "== 3. growth with the map area (maze generator at 1x, 2x, 4x the area; 5 seeds, opportunistic, 1 thread)"
prev=""
for side in 250 354 500; do
  $mace map generate --generator maze --width-m $side --height-m $side --out "$out/maze_$side.map" >/dev/null
  rm -rf "$out/grow-$side"
  $mace run --map "$out/maze_$side.map" --seeds 5 --strategy opportunistic --log none --threads 1 --out "$out/grow-$side" >/dev/null
  wall=$(csv_sum "$out/grow-$side/summary.csv" wall_s)
  steps=$(csv_sum "$out/grow-$side/summary.csv" steps)
  per=$(python3 -c "print($wall/($steps*3)/($side*$side)*1e9)")
  line="area ${side}x${side}: $(python3 -c "print(round($wall/($steps*3)*1e6, 2))") us per robot-step, $(python3 -c "print(round($per, 4))") ns per robot-step per cell"
  if [ -n "$prev" ]; then line="$line, ratio to the half area $(python3 -c "print(round($per/$prev, 3))") (target: at most 1.1)"; fi
  echo "$line"
  prev=$per
done

echo "== 4. ten robots against three on urban (3 seeds, every strategy, 1 thread; three rounds, 3 and 10 alternating, the fastest round of each counts)"
for n in 3 10; do
  sed "s/^team_size: .*/team_size: $n/" configs/urban.yaml > "$out/urban-$n.yaml"
done
for round in 1 2 3; do
  for n in 3 10; do
    rm -rf "$out/team-$n-$round"
    $mace run --map urban --config "$out/urban-$n.yaml" --seeds 3 --log none --threads 1 --out "$out/team-$n-$round" >/dev/null
  done
done
python3 - "$out" <<'PY'
import csv, sys
out = sys.argv[1]
per = {}
for n in (3, 10):
    rounds = []
    for k in (1, 2, 3):
        rows = list(csv.DictReader(open(f"{out}/team-{n}-{k}/summary.csv")))
        fin = sum(r["finished"] == "true" for r in rows)
        rounds.append(sum(float(r["wall_s"]) for r in rows) / sum(float(r["steps"]) for r in rows))
    per[n] = min(rounds)
    print(f"{n} robots: {fin}/{len(rows)} trials finished, {per[n]*1e3:.3f} ms per step (rounds: {', '.join(f'{x*1e3:.3f}' for x in rounds)})")
print(f"ten robots cost {per[10]/per[3]:.2f}x per step what three do (target: at most 4x)")
PY
