#!/usr/bin/env bash
# MuJoCo check of `modrob mjcf` (issue #18 item 3): MuJoCo (PyPI `mujoco`, in the
# scratch venv benches/reference/.venv, git-ignored; never needed by CI) loads the
# MJCF modrob writes for each AIM — the fixtures' arms and the trees and joint types
# of modrob-kinematics' own MJCF test — and its body poses at seeded random joint
# values equal `modrob fk --json` to 1e-9 (mjcf_mujoco.py).
#
# usage: bash benches/reference/mjcf_mujoco.sh
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="$here/.venv"
out="$here/out/mjcf"
mkdir -p "$out"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c 'import mujoco' 2>/dev/null; then
    "$venv/bin/pip" install --quiet mujoco numpy
fi
target="$(cd "$root" && cargo metadata --format-version 1 --no-deps | sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')"
(cd "$root" && cargo build -q -p modrob --bin modrob)
# the joint types and trees of the MJCF unit test (R_l with keyed orientations, P, C, a hand)
printf '5/1 0 0 FB\n1/1 4 0 L\n0 1 10 L\n0 0 1 L\nRl P R 0\n' > "$out/rl-p-r.aim"
printf '1 0 FB\n3 7 L\n0 2 B\nC R 0\n' > "$out/c-r.aim"
printf '1 3 0 0 B\n4 0 9 0 L\n0 4 0 9/2 L\n0 0 1 0 L\n0 0 0 1/1 L\nR P R Rl 0\n' > "$out/hand.aim"
echo "== MuJoCo $("$venv/bin/python" -c 'import mujoco; print(mujoco.__version__)'), $(date -u '+%Y-%m-%d %H:%M UTC')"
"$venv/bin/python" "$here/mjcf_mujoco.py" "$target/debug/modrob" "$out" \
    "$root/fixtures/aims/arm-6r.aim" "$root/fixtures/aims/example-5.10.aim" \
    "$out/rl-p-r.aim" "$out/c-r.aim" "$out/hand.aim"
