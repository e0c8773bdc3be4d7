#!/usr/bin/env bash
# Regenerates fixtures/modules/timor-reference.json, the Timor-python reference
# numbers of modrob's module-database tests (Science2019 counts; body and TCP poses
# of random assemblies at random joint positions), with Timor-python 1.1.1 in a
# scratch venv (TIMOR_VENV, default /tmp/timorvenv) built offline by
# ../shared/tools/timor-venv.sh. Never needed by CI: the JSON it writes is committed.
#
# usage: bash benches/reference/timor_modules.sh
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
tools="${TIMOR_VENV_SCRIPT:-$root/../../shared/tools/timor-venv.sh}"
[ -f "$tools" ] || tools=/work/shared/tools/timor-venv.sh
python="$(bash "$tools")"
"$python" "$here/timor_modules.py" "$root" "$root/fixtures/modules/timor-reference.json" 2> >(grep -v "WARNING\|INFO" >&2)
