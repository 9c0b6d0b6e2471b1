#!/usr/bin/env bash
# The whole test suite: the Rust workspace, then the Python package's tests against the CLI.
# Exactly what CI runs (.ci/run). The Python part builds the package once in release mode into
# a virtual environment under cargo's target folder (made on the first run, reused after) with
# its test dependencies (pytest, numpy, pandas, dask[distributed]).
set -euo pipefail
cd "$(dirname "$0")"

cargo test --workspace

python=${PYTHON:-python3}
# Where cargo put the CLI the Python results are checked against: CARGO_TARGET_DIR or a
# configured target-dir move it out of ./target.
target=$(cargo metadata --format-version 1 --no-deps |
    "$python" -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
export SPACEARM_BIN="$target/debug/spacearm"
venv=$target/py-venv
if [ ! -x "$venv/bin/python" ]; then
    if ! "$python" -m venv "$venv"; then
        # Debian's python3 ships venv apart.
        rm -rf "$venv"
        apt-get update -qq && apt-get install -y -qq python3-venv
        "$python" -m venv "$venv"
    fi
fi
start=$(date +%s)
"$venv/bin/python" -m pip install -q --disable-pip-version-check "./crates/python[test]"
echo "python package built and installed in $(( $(date +%s) - start )) s"
# pytest's own exit code: 5 (no test collected) fails too.
"$venv/bin/python" -m pytest -q crates/python/tests
