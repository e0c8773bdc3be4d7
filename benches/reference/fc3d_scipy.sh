#!/usr/bin/env bash
# Side-by-side run of modrob's 3-D force-closure test against
# scipy.optimize.linprog(method="highs") on the same 1,000 random grasps
# (4 contacts, m = 100, unit wrenches). Creates a scratch venv in
# benches/reference/.venv (git-ignored); never needed by CI.
#
# usage: bash benches/reference/fc3d_scipy.sh
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet numpy scipy
fi
out="$(mktemp -d)/fc3d_side_by_side.json"
echo "== modrob (cargo bench --bench fc3d, FC3D_SIDE_BY_SIDE=$out)"
(cd "$root" && FC3D_SIDE_BY_SIDE="$out" cargo bench -q -p modrob-benches --bench fc3d)
echo "== scipy $("$venv/bin/python" -c 'import scipy; print(scipy.__version__)') on the same LPs"
"$venv/bin/python" "$here/fc3d_scipy.py" "$out"
