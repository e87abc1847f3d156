#!/usr/bin/env bash
# Time, CPU time and peak memory of `csh-dem pack` (docs/pack.md, "Benchmark").
# Cases (d = sphere diameter or envelope; p p f boundaries; seed 1):
#   1e4        random 0.64, 150 x 150 x 50 nm, d 5            (~1e4 spheres)
#   1e5        random 0.64, 320 x 320 x 110 nm, d 5           (~1e5 spheres)
#   full       random 0.64, 700 x 700 x 150 nm, d 5, 2 x 2 tiles of 350 x 350 x 150 (~7.2e5)
#   full-0.64  the report-scale 0.64 specimen: as full with the 5.45 nm envelope (~5.5e5)
#   full-0.56  the report-scale 0.56 specimen: random 0.56, 5.45 nm, 2 x 2 tiles (~4.8e5)
#   full-0.74  the report-scale 0.74 specimen: fcc, 5.45 nm (~6.3e5)
#   full-untiled  random 0.64, 700 x 700 x 150 nm, d 5, one periodic box (slow: ~10 CPU minutes)
# Usage: benches/pack.sh [cases...]   (default: 1e4 1e5 full)
# Needs GNU /usr/bin/time. Prints a Markdown table: spheres, wall and CPU (user+sys) seconds,
# peak resident memory, interior ratio, FIRE steps, and the data file size.
# shellcheck source=benches/gnu_time.sh
. "$(dirname "$0")/gnu_time.sh"
cases=("$@"); [ ${#cases[@]} -gt 0 ] || cases=(1e4 1e5 full)
echo "# $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "| case | options | spheres | wall s | CPU s | peak MiB | data MiB | interior ratio | FIRE steps |"
echo "|---|---|---|---|---|---|---|---|---|"
for c in "${cases[@]}"; do
  case $c in
    1e4)       opt="--method random --ratio 0.64 --box 150 150 50" ;;
    1e5)       opt="--method random --ratio 0.64 --box 320 320 110" ;;
    full)      opt="--method random --ratio 0.64 --box 700 700 150 --tile 2 2 1" ;;
    full-0.64) opt="--method random --ratio 0.64 --box 700 700 150 --diameter 5.45 --tile 2 2 1" ;;
    full-0.56) opt="--method random --ratio 0.56 --box 700 700 150 --diameter 5.45 --tile 2 2 1" ;;
    full-0.74) opt="--method fcc --box 700 700 150 --diameter 5.45" ;;
    full-untiled) opt="--method random --ratio 0.64 --box 700 700 150" ;;
    *) echo "unknown case $c (1e4 1e5 full full-0.64 full-0.56 full-0.74 full-untiled)" >&2; exit 2 ;;
  esac
  # shellcheck disable=SC2086
  /usr/bin/time -v "$bin" pack $opt --boundary p p f --seed 1 --out "$out/$c.data" \
      >"$out/$c.out" 2>"$out/$c.time"
  n=$(sed -n 's/^pack: \([0-9]*\) spheres.*/\1/p' "$out/$c.out")
  gnu_time "$out/$c.time"
  phi=$(sed -n 's/.*exact sphere-box volumes): \([0-9.]*\).*/\1/p' "$out/$c.out")
  steps=$(sed -n 's/^pack: \([0-9]*\) FIRE steps.*/\1/p' "$out/$c.out")
  size=$(du -m "$out/$c.data" | cut -f1)
  printf "| %s | \`%s\` | %s | %.1f | %.1f | %.1f | %s | %s | %s |\n" "$c" "$opt" "$n" "$wall" \
    "$cpu" "$rss_mib" "$size" "$phi" "${steps:--}"
  rm -f "$out/$c.data"
done
