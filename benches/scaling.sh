#!/usr/bin/env bash
# Scaling study (issue 6 item 3): loop time per step and peak memory vs N for csh-dem on periodic
# fcc blocks squeezed to 0.999 d (reference/bench_fcc.in: hertz/material + tsuji + mindlin +
# rolling sds, 12 contacts a sphere), 1e3 to ~7e5 spheres; and the full C-S-H law
# (reference/csh_law_full_bench.in -var law 2: contact + table cohesion) at the largest size,
# for the cost of a full-size indentation. Not a test; run by hand:
#   bash benches/scaling.sh                 # CELLS="6 10 14 22 30 46 56", STEPS=100
#   CELLS="6 14 30" STEPS=50 THREADS=2 bash benches/scaling.sh
#   LAW_CELLS=56 LAW_STEPS=20 (the C-S-H law row; LAW_CELLS= to skip)
# Prints markdown rows: spheres, steps, loop time, s/step, us per sphere-step, peak RSS.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"
CELLS="${CELLS:-6 10 14 22 30 46 56}"; STEPS="${STEPS:-100}"; THREADS="${THREADS:-1}"
LAW_CELLS="${LAW_CELLS-56}"; LAW_STEPS="${LAW_STEPS:-20}"
OUT="$ROOT/target/bench/scaling"; mkdir -p "$OUT"
[ -x /usr/bin/time ] || { echo "benches/scaling.sh: /usr/bin/time missing"; exit 1; }
cargo build --release --quiet
BIN="$ROOT/target/release/csh-dem"
export RAYON_NUM_THREADS="$THREADS"

# row LABEL DECK CELLS STEPS [vars...]
row() {
    local label="$1" deck="$2" cells="$3" steps="$4"; shift 4
    local dir="$OUT/$label-$cells"; rm -rf "$dir"; mkdir -p "$dir"
    (cd "$dir" && /usr/bin/time -v -o time.txt "$BIN" -in "$ROOT/reference/$deck" -var cells "$cells" \
        -var steps "$steps" "$@" -log run.log > stdout.txt 2> stderr.txt) || { echo "| $label | FAILED ($dir) |"; return; }
    local rss; rss=$(awk -F: '/Maximum resident set size/ {gsub(/ /,"",$2); print $2}' "$dir/time.txt")
    awk -v rss="$rss" -v label="$label" '/^Loop time of/ {t=$4; s=$9; n=$12}
        END {printf "| %s | %d | %d | %.3f | %.4g | %.3f | %.0f |\n", label, n, s, t, t/s, 1e6*t/(s*n), rss/1024}' "$dir/run.log"
}

printf "\n| deck | spheres | steps | loop time (s) | s/step | us per sphere-step | peak RSS (MiB) |\n"
printf "|---|---|---|---|---|---|---|\n"
for c in $CELLS; do row fcc-sds bench_fcc.in "$c" "$STEPS"; done
if [ -n "$LAW_CELLS" ]; then
    row csh-law csh_law_full_bench.in "$LAW_CELLS" "$LAW_STEPS" -var law 2 -var table "$ROOT/inputs/cohesion-0.19nN.table"
fi
echo
echo "RAYON_NUM_THREADS=$THREADS; load average $(cut -d' ' -f1-3 /proc/loadavg); $(date -u '+%Y-%m-%d %H:%M UTC')"
