# Sourced by the Pinocchio reference scripts: makes (once) the scratch venv
# benches/reference/.venv (git-ignored; never needed by CI) with Pinocchio (PyPI `pin`)
# and sets `venv` to it. `cargo xtask fixtures` uses the same venv when it is there.
here="${here:-$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)}"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c 'import pinocchio' 2>/dev/null; then
    "$venv/bin/pip" install --quiet pin
fi
