#!/usr/bin/env bash
# `cmake --install` puts the Python package where the interpreter finds it under the prefix, and
# the installed package (not the build tree's) imports and fits.
# usage: install_check.sh <build dir> <python> <package dir relative to the prefix> <source dir>
set -euo pipefail
build=$1; python=$2; relative=$3; src=$4
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/$relative/flightid/__init__.py" || { echo "no package in $work/prefix/$relative"; exit 1; }
cd "$work"
PYTHONPATH="$work/prefix/$relative" "$python" - "$work/prefix" "$src" <<'PY'
import sys
import flightid
prefix, src = sys.argv[1], sys.argv[2]
assert flightid.__file__.startswith(prefix), flightid.__file__
fit = flightid.fit(flightid.load_experiment(src + "/datasets/experiments/nt33a-longitudinal/experiment.yaml"))
print(f"installed flightid {flightid.__version__} from {flightid.__file__[len(prefix):]}: "
      f"Mq = {fit.estimates['Mq']:.6g}")
PY
