#!/usr/bin/env bash
# Every test of the project: the Rust workspace (physics, FMI export layer, FMUs through the C
# ABI) and the Python checks of the packaged FMUs with FMPy and libcosim.
# Creates the Python virtual environment .venv from tests/python/requirements.txt when missing
# or when the requirements changed.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== format and lint gates (cargo fmt --check, cargo clippy -D warnings)"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --release -- -D warnings

echo "== building and packaging the FMUs (cargo build --release)"
cargo build --release

echo "== Rust tests"
cargo test --workspace --release

echo "== Memory: instantiate/step/free cycles and a short fuzz run under valgrind"
bash tests/memory.sh

echo "== Python environment"
python=${PYTHON:-python3}
stamp=.venv/requirements.stamp
if ! cmp -s tests/python/requirements.txt "$stamp" 2>/dev/null; then
    rm -rf .venv
    "$python" -m venv .venv
    .venv/bin/pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt
    cp tests/python/requirements.txt "$stamp"
fi

echo "== Python tests (FMPy, libcosimpy)"
.venv/bin/python -m pytest tests/python -q -p no:cacheprovider
