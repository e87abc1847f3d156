#!/usr/bin/env bash
# Time and peak memory of `csh-dem pack --method random --ratio 0.64` (d 5 nm, periodic x y,
# walled z) for ~1e4, ~1e5 and the full 700 x 700 x 150 nm specimen (~0.7e6 spheres).
# Usage: benches/pack.sh [sizes...]   sizes: 1e4 1e5 full (default: 1e4 1e5)
# Needs /usr/bin/time (GNU). Prints one line per size: spheres, wall seconds, peak RSS MiB.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin="$root/target/release/csh-dem"
[ -x "$bin" ] || (cd "$root" && cargo build --release)
out=$(mktemp -d)
sizes=("$@"); [ ${#sizes[@]} -gt 0 ] || sizes=(1e4 1e5)
printf "%-6s %-18s %10s %10s %12s %10s\n" size box spheres wall_s peak_MiB interior
for s in "${sizes[@]}"; do
  case $s in
    1e4)  box="150 150 50" ;;   # 9.9e3 spheres
    1e5)  box="320 320 110" ;;  # 9.9e4 spheres
    full) box="700 700 150" ;;  # 7.2e5 spheres
    *) echo "unknown size $s (1e4, 1e5, full)" >&2; exit 2 ;;
  esac
  /usr/bin/time -v "$bin" pack --method random --ratio 0.64 --box $box --boundary p p f \
      --seed 1 --out "$out/$s.data" >"$out/$s.out" 2>"$out/$s.time"
  n=$(sed -n 's/^pack: \([0-9]*\) spheres.*/\1/p' "$out/$s.out")
  wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$out/$s.time" \
         | awk -F: '{ if (NF==3) print $1*3600+$2*60+$3; else print $1*60+$2 }')
  rss=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$out/$s.time")
  phi=$(sed -n 's/.*exact sphere-box volumes): \([0-9.]*\).*/\1/p' "$out/$s.out")
  printf "%-6s %-18s %10s %10.1f %12.1f %10s\n" "$s" "$box" "$n" "$wall" "$(echo "$rss/1024" | bc -l)" "$phi"
done
rm -rf "$out"
