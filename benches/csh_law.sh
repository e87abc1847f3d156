#!/usr/bin/env bash
# Whole-run cost of the full C-S-H law against plain hertz/material + mindlin on the same packing
# (issue 3 item 6), in csh-dem and lmp; not a test, run by hand from anywhere:
#   bash benches/csh_law.sh              # wall clock: loop time, 1 worker, median of REPEAT (3)
#   CALLGRIND=1 bash benches/csh_law.sh  # instructions per step (valgrind callgrind; quiet-machine proxy)
#   SKIP_LMP=1                           # csh-dem rows only
# Deck: reference/csh_law_full_bench.in (-var law 0 plain, 1 granular+sds + table cohesion under
# hybrid/overlay (runs in lmp too), 2 the full C-S-H law: mindlin/static, rolling csh,
# contact_gap 0.45 + table; csh-dem only). CELLS (default 12: 6,912 spheres), STEPS (200).
# Callgrind runs STEPS_CG steps (default 20) minus the same deck at 0 steps, on CELLS_CG (8: 2,048).
# Prints one markdown row per (code, law) with the ratio to law 0 of the same code.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"
REPEAT="${REPEAT:-3}"; CELLS="${CELLS:-12}"; STEPS="${STEPS:-200}"
CELLS_CG="${CELLS_CG:-8}"; STEPS_CG="${STEPS_CG:-20}"
OUT="$ROOT/target/bench/csh_law"; mkdir -p "$OUT"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 RAYON_NUM_THREADS=1
cargo build --release --quiet
CSH_DEM="$ROOT/target/release/csh-dem"
DECK="$ROOT/reference/csh_law_full_bench.in"
TABLE="$ROOT/inputs/cohesion-0.19nN.table"

# cmd CODE LAW CELLS STEPS: the command line of one run (log to run.log in the cwd)
cmd() {
    local v=(-in "$DECK" -var law "$2" -var cells "$3" -var steps "$4" -var table "$TABLE" -log run.log)
    if [ "$1" = lmp ]; then echo lmp "${v[@]}" -screen none; else echo "$CSH_DEM" "${v[@]}"; fi
}
median() { sort -g | awk '{v[NR]=$1} END {print (NR%2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }

# loop time [s] of one run
loop_time() {
    local dir="$OUT/$1-$2-$3"; rm -rf "$dir"; mkdir -p "$dir"
    (cd "$dir" && $(cmd "$1" "$2" "$CELLS" "$STEPS") > stdout.txt 2> stderr.txt) || { echo nan; return; }
    awk '/^Loop time of/ {print $4}' "$dir/run.log" | tail -1
}
# instructions of one run under callgrind
instructions() {
    local dir="$OUT/cg-$1-$2-$3"; rm -rf "$dir"; mkdir -p "$dir"
    (cd "$dir" && valgrind --tool=callgrind --callgrind-out-file=cg.out $(cmd "$1" "$2" "$CELLS_CG" "$3") \
        > stdout.txt 2> stderr.txt) || { echo nan; return; }
    awk '/^summary:/ {print $2}' "$dir/cg.out"
}

if [ -n "${CALLGRIND:-}" ]; then
    printf "\n| code | law | instructions per step | vs law 0 |\n|---|---|---|---|\n"
else
    printf "\n| code | law | loop time (s) | particle-steps/s | vs law 0 |\n|---|---|---|---|---|\n"
fi
atoms=$((4 * CELLS * CELLS * CELLS))
for code in csh-dem lmp; do
    base=""
    for law in 0 1 2; do
        [ "$code" = lmp ] && [ "$law" = 2 ] && continue
        [ "$code" = lmp ] && [ -n "${SKIP_LMP:-}" ] && continue
        if [ -n "${CALLGRIND:-}" ]; then
            i1=$(instructions "$code" "$law" "$STEPS_CG"); i0=$(instructions "$code" "$law" 0)
            v=$(awk -v a="$i1" -v b="$i0" -v s="$STEPS_CG" 'BEGIN {printf "%.4g", (a-b)/s}')
            [ -z "$base" ] && base="$v"
            printf "| %s | %s | %s | %.2f |\n" "$code" "$law" "$v" "$(awk -v a="$v" -v b="$base" 'BEGIN {print a/b}')"
        else
            v=$(for r in $(seq "$REPEAT"); do loop_time "$code" "$law" "$r"; done | median)
            [ -z "$base" ] && base="$v"
            printf "| %s | %s | %s | %.4g | %.2f |\n" "$code" "$law" "$v" \
                "$(awk -v t="$v" -v n="$atoms" -v s="$STEPS" 'BEGIN {print n*s/t}')" \
                "$(awk -v a="$v" -v b="$base" 'BEGIN {print a/b}')"
        fi
    done
done
echo
echo "law 0 plain, 1 granular+sds + table (hybrid/overlay), 2 full C-S-H (csh-dem only); 1 worker"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg); $(date -u '+%Y-%m-%d %H:%M UTC')"
