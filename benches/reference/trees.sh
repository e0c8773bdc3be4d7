#!/usr/bin/env bash
# Side by side: free-tree generation, modrob's WROM generator against nauty's
# gentreeg (Debian package `nauty`), n = 18..22, measured in one run.
# Installs nauty if missing (as root, through apt). Never needed by CI.
#
# Also counts instructions of both sides at N_MIN under valgrind's callgrind when
# valgrind is present: unlike seconds, that count does not depend on what else the
# machine is doing.
#
# With BENCH_JSON=FILE the timings are also written there as JSON (read by
# `cargo xtask bench --side-by-side`). Set TREES_CALLGRIND=0 to skip the count.
#
# Usage: bash benches/reference/trees.sh [N_MIN] [N_MAX]
set -euo pipefail
cd "$(dirname "$0")/../.."
lo=${1:-18}
hi=${2:-22}
if ! command -v gentreeg >/dev/null 2>&1 && ! [ -x /usr/bin/nauty-gentreeg ]; then
  apt-get update -qq && apt-get install -y -qq nauty >/dev/null
fi
gentreeg=$(command -v gentreeg || echo /usr/bin/nauty-gentreeg)
# Any target directory, a fresh one included: the one cargo itself uses.
target="$(cargo metadata --format-version 1 --no-deps | sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')"
[ -n "$target" ] || { echo "trees.sh: cannot read the target directory from cargo metadata" >&2; exit 1; }
cargo build --release -q -p modrob-benches --example free_trees
rows=""
echo "n  trees  modrob_s  gentreeg_s  ratio(gentreeg/modrob)"
for n in $(seq "$lo" "$hi"); do
  m=$("$target"/release/examples/free_trees "$n")
  mt=$(sed -E 's/.*best_seconds=([0-9.]+).*/\1/' <<<"$m")
  mc=$(sed -E 's/.*trees=([0-9]+).*/\1/' <<<"$m")
  best=""
  for _ in 1 2 3; do
    s=$(date +%s.%N)
    gc=$("$gentreeg" -u "$n" 2>&1 | sed -nE 's/.*>Z ([0-9]+) trees.*/\1/p')
    e=$(date +%s.%N)
    t=$(echo "$e - $s" | bc -l)
    if [ -z "$best" ] || (( $(echo "$t < $best" | bc -l) )); then best=$t; fi
  done
  if [ "$gc" != "$mc" ]; then echo "count mismatch at n=$n: modrob $mc, gentreeg $gc" >&2; exit 1; fi
  printf '%s  %s  %s  %.4f  %.2f\n' "$n" "$mc" "$mt" "$best" "$(echo "$best / $mt" | bc -l)"
  rows="$rows${rows:+, }{\"n\": $n, \"trees\": $mc, \"modrob_s\": $mt, \"gentreeg_s\": $(printf '%.4f' "$best")}"
done
# The figures for `cargo xtask bench --side-by-side`.
if [ -n "${BENCH_JSON:-}" ]; then echo "{\"rows\": [$rows]}" > "$BENCH_JSON"; fi
if [ "${TREES_CALLGRIND:-1}" != 0 ] && command -v valgrind >/dev/null 2>&1; then
  count_ins() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 >/dev/null | sed -nE 's/.*Collected : ([0-9]+).*/\1/p'; }
  mi=$(count_ins "$target"/release/examples/free_trees "$lo" 1)
  gi=$(count_ins "$gentreeg" -u "$lo")
  printf 'instructions at n=%s (callgrind): modrob %s, gentreeg %s (process start included), ratio(modrob/gentreeg) %.2f\n' \
    "$lo" "$mi" "$gi" "$(echo "$mi / $gi" | bc -l)"
fi
