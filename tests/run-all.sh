#!/usr/bin/env bash
# All tests: the Rust workspace (core, CLI, solver, C ABI with its C/C++/dlopen tests),
# then the element inside OpenSees (the newest and the oldest supported openseespy, in
# virtualenvs it installs), then the ```sh command blocks of README.md, docs/ffi.md,
# docs/opensees.md and docs/ida.md as written (scratch home, fresh virtualenv), then the
# Python package's pytest suite (docs/python.md).
# This is the README's test command; .ci/run calls it after fmt and clippy.
set -euo pipefail
cd "$(dirname "$0")/.."
echo "== cargo test --workspace --release"
cargo test --workspace --release
echo "== OpenSees (ffi/opensees/ci.sh)"
bash ffi/opensees/ci.sh
echo "== doc command blocks (tests/docs/run_doc_blocks.py)"
"${PYTHON:-python3}" tests/docs/run_doc_blocks.py
echo "== Python package (pip install ./python in a fresh virtualenv under target/, pytest python/tests)"
rm -rf target/python-venv
"${PYTHON:-python3}" -m venv target/python-venv
target/python-venv/bin/pip install --quiet ./python pytest matplotlib pandas
target/python-venv/bin/python -m pytest -q python/tests
echo "== all tests passed"
