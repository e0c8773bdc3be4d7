#!/usr/bin/env bash
# Side-by-side run of modrob's 3-D force-closure test against
# scipy.optimize.linprog(method="highs") on the same 1,000 random grasps
# (4 contacts, m = 100, unit wrenches), with the load of the machine recorded
# before, between and after the two sides. One command, nothing else to run:
#
#   CARGO_TARGET_DIR=/work/target-spatial bash benches/reference/fc3d_scipy.sh
#
# modrob: 21 calls of the whole dense test and 5 of the exact-cone test per grasp;
# scipy: SCIPY_REPEATS (default 5) calls of linprog per grasp. Both report, over
# the 1,000 grasps, the median of the per-grasp median and of the per-grasp minimum
# (the minimum is the figure least disturbed by other load). Creates a scratch venv
# in benches/reference/.venv (git-ignored); never needed by CI. Runs from a fresh
# target directory. With BENCH_JSON=FILE, fc3d_scipy.py also writes the figures there
# as JSON (read by `cargo xtask bench --side-by-side`).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="$here/.venv"
# The venv is shared with kin_pinocchio.sh, which may have made it without scipy.
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c 'import numpy, scipy' 2>/dev/null; then
    "$venv/bin/pip" install --quiet numpy scipy
fi
out="$(mktemp -d)/fc3d_side_by_side.json"
load() { cut -d' ' -f1-3 /proc/loadavg; }
echo "== fc3d side by side, $(date -u '+%Y-%m-%d %H:%M UTC'), nproc=$(nproc), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "== build (release)"
(cd "$root" && cargo bench -q -p modrob-benches --bench fc3d --no-run 2>&1 | tail -n 3)
echo "load before modrob: $(load)  (1/5/15-minute averages; $(uptime | sed 's/^ *//'))"
echo "== modrob (FC3D_SIDE_BY_SIDE=$out)"
(cd "$root" && FC3D_SIDE_BY_SIDE="$out" cargo bench -q -p modrob-benches --bench fc3d)
echo "load before scipy: $(load)"
echo "== scipy $("$venv/bin/python" -c 'import scipy; print(scipy.__version__)') on the same LPs"
"$venv/bin/python" "$here/fc3d_scipy.py" "$out" "${SCIPY_REPEATS:-5}"
echo "load after: $(load)"
