#!/usr/bin/env bash
# Side-by-side run of Liu's serial enumeration: modrob's `enumerate --liu` (release
# build, whole command: reading the database, counting or listing as CoBRA JSON
# lines to /dev/null) against Timor-python 1.1.1's Science2019 (len() for counting;
# iterating every ModuleAssembly for listing, inside one Python process after the
# database is read). Best of REPEATS runs (default 5; listing in Timor best of
# REPEATS/3). Cases (benches/reference/liu_cases.json) marked count_only (too many
# assemblies to list) are counted only. Counting is also timed in-process on both
# sides: the criterion bench `modules` (`LiuRules::space` + `LiuSpace::count` over a
# database already read, the median) against Timor's len(). The Timor venv is built
# by ../shared/tools/timor-venv.sh; never by CI.
#
# With BENCH_JSON=FILE the figures are also written there as JSON (read by
# `cargo xtask bench --side-by-side modules`).
#
# usage: bash benches/reference/liu_timor.sh [REPEATS]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
repeats="${1:-5}"
tools="${TIMOR_VENV_SCRIPT:-$root/../shared/tools/timor-venv.sh}"
[ -f "$tools" ] || tools="$root/../../shared/tools/timor-venv.sh"
[ -f "$tools" ] || tools=/work/shared/tools/timor-venv.sh
python="$(bash "$tools")"
cd "$root"
cargo build -q --release -p modrob
target="$(cargo metadata --format-version 1 --no-deps | sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')"
modrob="$target/release/modrob"
cases="$(cat "$here/liu_cases.json")"
criterion="${CRITERION_HOME:-$target/criterion}"
# in-process counting: criterion, shorter when REPEATS is small
bench_flags=()
[ "$repeats" -ge 3 ] || bench_flags=(--warm-up-time 0.5 --measurement-time 1)
cargo bench -q -p modrob-benches --bench modules -- "${bench_flags[@]}" > /dev/null
in_process() { # median of criterion's liu_count/KEY, in seconds (criterion names the
    # directory after the id, shortened: find it by the full id it records)
    python3 -c "
import glob, json, os, sys
for b in glob.glob(os.path.join(sys.argv[1], '*', 'new', 'benchmark.json')):
    if json.load(open(b))['full_id'] == 'liu_count/' + sys.argv[2]:
        print(json.load(open(os.path.join(os.path.dirname(b), 'estimates.json')))['median']['point_estimate'] * 1e-9)
        break
else:
    sys.exit('liu_timor.sh: no criterion result for liu_count/' + sys.argv[2] + ' under ' + sys.argv[1])
" "$criterion" "$1"
}
echo "== Liu side by side, $(date -u '+%Y-%m-%d %H:%M UTC'), nproc=$(nproc), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"
best() { # best wall time in seconds of REPEATS runs of "$@"
    local b=999999
    for _ in $(seq "$repeats"); do
        local s e; s=$(date +%s.%N); "$@" > /dev/null; e=$(date +%s.%N)
        b=$(python3 -c "print(min($b, $e - $s))")
    done
    echo "$b"
}
flags() { python3 -c "import json,sys; a=json.loads(sys.argv[1]); print(' '.join(f'--{k.replace(\"_\",\"-\")} {v}' for k,v in a.items()))" "$1"; }
timor="$("$python" "$here/liu_timor.py" "$root" "$repeats" "$cases" 2>/dev/null)"
echo "| database | rules | assemblies | Timor count (s) | modrob count (s) | ratio | modrob count in-process (s) | ratio | Timor list (s) | modrob list (s) | ratio |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
lines="$(mktemp)"
trap 'rm -f "$lines"' EXIT
python3 -c "import json,sys; [print(json.dumps(c)) for c in json.loads(sys.argv[1])]" "$timor" | while read -r c; do
    db=$(python3 -c "import json,sys; print(json.loads(sys.argv[1])['db'])" "$c")
    args=$(python3 -c "import json,sys; print(json.dumps(json.loads(sys.argv[1])['args']))" "$c")
    f=$(flags "$args")
    # shellcheck disable=SC2086
    mc=$(best "$modrob" enumerate --catalog "fixtures/modules/$db/modules.json" --liu $f --count --json)
    mi=$(in_process "$(python3 -c "import json,sys; print(json.loads(sys.argv[1])['key'])" "$c")")
    ml=nan
    if [ "$(python3 -c "import json,sys; print(json.loads(sys.argv[1])['count_only'])" "$c")" = False ]; then
        # shellcheck disable=SC2086
        ml=$(best "$modrob" enumerate --catalog "fixtures/modules/$db/modules.json" --liu $f --list --max 100000000)
    fi
    python3 -c "
import json,sys
c=json.loads(sys.argv[1]); mc=float(sys.argv[2]); ml=float(sys.argv[3]); mi=float(sys.argv[5])
rules=' '.join(f'{k}={v}' for k,v in c['args'].items())
ratio=lambda t, m: '—' if m <= 0 else (f'{t / m:.0f}×' if t / m >= 10 else f'{t / m:.1f}×')
tl='—' if c['list_s'] is None else f\"{c['list_s']:.2f}\"
mls='—' if c['list_s'] is None else f'{ml:.4f}'
lr='—' if c['list_s'] is None else ratio(c['list_s'], ml)
print(f\"| {c['db']} | {rules} | {c['count']} | {c['count_s']:.4f} | {mc:.4f} | {ratio(c['count_s'], mc)} | {mi:.6f} | {ratio(c['count_s'], mi)} | {tl} | {mls} | {lr} |\")
c.update(modrob_count_s=mc, modrob_count_in_process_s=mi, modrob_list_s=None if c['list_s'] is None else ml)
print(json.dumps(c), file=open(sys.argv[4], 'a'))
" "$c" "$mc" "$ml" "$lines" "$mi"
done
if [ -n "${BENCH_JSON:-}" ]; then
    python3 -c "import json,sys; print(json.dumps({'repeats': int(sys.argv[2]), 'cases': [json.loads(l) for l in open(sys.argv[1])]}))" "$lines" "$repeats" > "$BENCH_JSON"
fi
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
