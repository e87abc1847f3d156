# Sourced by benchmark scripts that time single csh-dem runs: sets root, bin (the release
# binary, built if missing) and out (a scratch directory removed on exit), and defines
# gnu_time FILE, which reads a GNU `/usr/bin/time -v` report into wall and cpu (seconds) and
# rss_mib (peak resident memory).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin="$root/target/release/csh-dem"
[ -x "$bin" ] || (cd "$root" && cargo build --release)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

gnu_time() {
  wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$1" \
         | awk -F: '{ if (NF==3) print $1*3600+$2*60+$3; else print $1*60+$2 }')
  local user sys rss
  user=$(sed -n 's/.*User time (seconds): //p' "$1")
  sys=$(sed -n 's/.*System time (seconds): //p' "$1")
  rss=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$1")
  cpu=$(echo "$user + $sys" | bc -l)
  rss_mib=$(echo "$rss/1024" | bc -l)
}
