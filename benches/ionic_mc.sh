#!/usr/bin/env bash
# Speed of `csh-dem ionic-mc` (docs/ionic-mc.md, "Speed"): trial moves per second on one thread
# at the report's two surface charges, and the wall time of the full default sweep on all cores
# against the one-hour target of issue 7. Neither LAMMPS nor LIGGGHTS has a primitive-model
# Monte Carlo, so there is no reference column.
# Cases:
#   point-0.57  one point, 0.57 C/m2 (566 ions), gap 0.5 nm, 100 + 400 sweeps, 1 thread
#   point-0.16  one point, 0.16 C/m2 (363 ions), gap 0.5 nm, 100 + 400 sweeps, 1 thread
#   default     the default sweep (5 gaps x 2 sigmas, 300 + 1000 sweeps), all cores
# Usage: benches/ionic_mc.sh [cases...]   (default: point-0.57 point-0.16 default)
# Needs GNU /usr/bin/time. Prints a Markdown table: wall and CPU seconds, trial moves per
# second (per thread, sampling included) and peak memory.
# shellcheck source=benches/gnu_time.sh
. "$(dirname "$0")/gnu_time.sh"
cases=("$@"); [ ${#cases[@]} -gt 0 ] || cases=(point-0.57 point-0.16 default)
echo "# $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "| case | options | wall s | CPU s | trial moves/s per thread | peak MiB |"
echo "|---|---|---|---|---|---|"
for c in "${cases[@]}"; do
  case $c in
    point-0.57) opt="--sigmas 0.57 --gaps 0.5 --equilibration 100 --sweeps 400 --threads 1" ;;
    point-0.16) opt="--sigmas 0.16 --gaps 0.5 --equilibration 100 --sweeps 400 --threads 1" ;;
    default)    opt="" ;;
    *) echo "unknown case $c (point-0.57 point-0.16 default)" >&2; exit 2 ;;
  esac
  # shellcheck disable=SC2086
  /usr/bin/time -v "$bin" ionic-mc $opt --no-png -o "$out/$c" >"$out/$c.out" 2>"$out/$c.time"
  gnu_time "$out/$c.time"
  rate=$(sed -n 's/.*(\([0-9]*\) trial moves\/s per thread on average).*/\1/p' "$out/$c.out")
  printf "| %s | \`%s\` | %.1f | %.1f | %s | %.1f |\n" "$c" "${opt:-(defaults)}" "$wall" \
    "$cpu" "$rate" "$rss_mib"
done
