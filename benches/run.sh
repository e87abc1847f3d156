#!/usr/bin/env bash
# Benchmark csh-dem against LAMMPS on the reference decks (not a test; run by hand):
#   bash benches/run.sh            # 3 repeats, median
#   REPEAT=1 bash benches/run.sh   # quick
#   SKIP_CSH_DEM=1 / SKIP_LMP=1    # one side only
# Cases: fcc_walls.in (2,048 spheres, six granular walls) and bench_fcc.in with 14, 30 and 56
# cells (10,976, 108,000 and 702,464 spheres: the 10^4, 10^5 and full 7x10^5 sizes; periodic fcc
# squeezed to 0.999 d, 12 contacts each), all hertz/material + tsuji + mindlin + rolling sds;
# then csh_law_full_bench.in at the same three sizes: law 1 (granular + sds + the cohesion table
# under hybrid/overlay, both codes) and law 2 (the full C-S-H law of inputs/in.indent: csh-dem
# only, its ratios are against lmp's law 1 row of the same size, the nearest law lmp runs).
# FULL=0 skips the 7x10^5 cases. Both codes do the same
# work: the decks set `neighbor 0.5 bin` and `neigh_modify every 1 delay 0 check yes` (rebuild
# when a particle moved half the skin), and both loop times exclude the run setup. csh-dem runs with RAYON_NUM_THREADS=1 and 2,
# lmp with `mpirun -np 1` and `-np 2`. Throughput = atoms x steps / loop time, read from the
# "Loop time of T on P procs for S steps with N atoms" line of the log (wall time of the whole
# process where a log has no such line, marked *). Peak memory: maximum resident set size of the
# largest process, from /usr/bin/time -v.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"
REPEAT="${REPEAT:-3}"
OUT="$ROOT/target/bench"
mkdir -p "$OUT"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
[ -x /usr/bin/time ] || { echo "benches/run.sh: /usr/bin/time missing (apt-get install time)"; exit 1; }

if [ -z "${SKIP_CSH_DEM:-}" ]; then
    cargo build --release --quiet
fi
CSH_DEM="$ROOT/target/release/csh-dem"

# name | deck | -var list | lmp (yes, or no: csh-dem only, ratios against the case before)
# (lmp gets the wall workaround of REFERENCE-NOTES.md defect 1)
TABLE="-var table $ROOT/inputs/cohesion-0.19nN.table"
CASES=(
    "walls_2k|fcc_walls.in|-var steps 1000 -var every 1000000|yes"
    "fcc_11k|bench_fcc.in|-var cells 14 -var steps 200|yes"
    "fcc_108k|bench_fcc.in|-var cells 30 -var steps 200|yes"
    "csh1_11k|csh_law_full_bench.in|-var law 1 -var cells 14 -var steps 200 $TABLE|yes"
    "csh2_11k|csh_law_full_bench.in|-var law 2 -var cells 14 -var steps 200 $TABLE|no"
    "csh1_108k|csh_law_full_bench.in|-var law 1 -var cells 30 -var steps 100 $TABLE|yes"
    "csh2_108k|csh_law_full_bench.in|-var law 2 -var cells 30 -var steps 100 $TABLE|no"
)
if [ "${FULL:-1}" != 0 ]; then
    CASES+=(
        "fcc_702k|bench_fcc.in|-var cells 56 -var steps 20|yes"
        "csh1_702k|csh_law_full_bench.in|-var law 1 -var cells 56 -var steps 10 $TABLE|yes"
        "csh2_702k|csh_law_full_bench.in|-var law 2 -var cells 56 -var steps 10 $TABLE|no"
    )
fi
LMP_WALL="-var Ew 45600 -var ktw 52114.2857142857"

# run_one LABEL DIR CMD... : runs CMD in DIR under /usr/bin/time; prints "psps rss_kib mark"
run_one() {
    local dir="$1"; shift
    rm -rf "$dir"; mkdir -p "$dir"
    local start end
    start=$(date +%s.%N)
    (cd "$dir" && /usr/bin/time -v -o time.txt "$@" > stdout.txt 2> stderr.txt) || {
        echo "FAILED: $* (see $dir)" >&2; echo "nan nan !"; return 0; }
    end=$(date +%s.%N)
    local rss loop
    rss=$(awk -F: '/Maximum resident set size/ {gsub(/ /,"",$2); print $2}' "$dir/time.txt")
    loop=$(grep -h "^Loop time of" "$dir"/run.log 2>/dev/null | tail -1 || true)
    if [ -n "$loop" ]; then
        echo "$loop" | awk -v rss="$rss" '{printf "%.4g %s \n", $12*$9/$4, rss}'
    else
        local atoms steps
        atoms="$(cat "$dir/../atoms")"; steps="$(cat "$dir/../steps")"
        awk -v a="$atoms" -v s="$steps" -v t0="$start" -v t1="$end" -v rss="$rss" \
            'BEGIN {printf "%.4g %s *\n", a*s/(t1-t0), rss}'
    fi
}

median() { sort -g | awk '{v[NR]=$1} END {print (NR%2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }

printf "\n| case | code | workers | particle-steps/s | peak RSS (MiB) | vs lmp 1 rank | vs lmp 2 ranks | RSS vs lmp 1 rank |\n"
printf "|---|---|---|---|---|---|---|---|\n"
for c in "${CASES[@]}"; do
    IFS='|' read -r name deck vars with_lmp <<< "$c"
    base="$OUT/$name"; mkdir -p "$base"
    if [ "$with_lmp" = yes ]; then
        # atoms and steps for runs whose log has no Loop time line: from a lmp run of 0 steps
        (cd "$base" && lmp -in "$ROOT/reference/$deck" $vars -var steps 0 -log count.log -screen none $LMP_WALL >/dev/null)
        awk '/^Loop time of/ {print $12}' "$base/count.log" | tail -1 > "$base/atoms"
        unset lmp_psps lmp_rss
        declare -A lmp_psps=()
        declare -A lmp_rss=()
    else
        cp "$OUT/$prev/atoms" "$base/atoms"
    fi
    prev="$name"
    echo "$vars" | sed -n 's/.*-var steps \([0-9]*\).*/\1/p' > "$base/steps"
    for code in lmp csh-dem; do
        [ "$code" = lmp ] && { [ -n "${SKIP_LMP:-}" ] || [ "$with_lmp" != yes ]; } && continue
        [ "$code" = csh-dem ] && [ -n "${SKIP_CSH_DEM:-}" ] && continue
        for np in 1 2; do
            results=()
            for r in $(seq "$REPEAT"); do
                dir="$base/$code-$np-$r"
                if [ "$code" = lmp ]; then
                    results+=("$(run_one "$dir" mpirun --allow-run-as-root --oversubscribe -np "$np" \
                        lmp -in "$ROOT/reference/$deck" $vars $LMP_WALL -log run.log -screen none)")
                else
                    results+=("$(RAYON_NUM_THREADS=$np run_one "$dir" "$CSH_DEM" \
                        -in "$ROOT/reference/$deck" $vars -log run.log)")
                fi
            done
            psps=$(printf "%s\n" "${results[@]}" | awk '{print $1}' | median)
            rss=$(printf "%s\n" "${results[@]}" | awk '{print $2}' | median)
            mark=$(printf "%s\n" "${results[@]}" | awk '{print $3}' | head -1)
            if [ "$code" = lmp ]; then lmp_psps[$np]="$psps"; lmp_rss[$np]="$rss"; fi
            r1="-"; r2="-"; rm="-"
            if [ "$code" = csh-dem ]; then
                ratio() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.2fx", a/b}'; }
                [ -n "${lmp_psps[1]:-}" ] && r1=$(ratio "$psps" "${lmp_psps[1]}")
                [ -n "${lmp_psps[2]:-}" ] && r2=$(ratio "$psps" "${lmp_psps[2]}")
                [ -n "${lmp_rss[1]:-}" ] && rm=$(ratio "$rss" "${lmp_rss[1]}")
            fi
            printf "| %s (%s atoms) | %s | %s | %s%s | %s | %s | %s | %s |\n" "$name" "$(cat "$base/atoms")" \
                "$code" "$np" "$psps" "$mark" "$(awk -v k="$rss" 'BEGIN {printf "%.0f", k/1024}')" "$r1" "$r2" "$rm"
        done
    done
done
echo
echo "lmp: mpirun -np N; csh-dem: RAYON_NUM_THREADS=N; median of $REPEAT; * = whole-process wall time"
echo "peak RSS: largest process (lmp 2 ranks: one rank of two); load average during the run: $(cut -d' ' -f1-3 /proc/loadavg)"
