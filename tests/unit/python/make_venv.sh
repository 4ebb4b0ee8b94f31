#!/usr/bin/env bash
# make_venv.sh SOURCE_DIR WORK_DIR [PYTHON]: what a newcomer does with client/python, as the
# fixture of the Python client tests. Builds the frogger_client wheel (its stubs generated from
# SOURCE_DIR/proto at build time), creates a fresh venv with --system-site-packages (Debian's
# python3-grpcio, -protobuf, -numpy), installs the wheel with pip --no-build-isolation --no-deps
# and imports it from outside the source tree. The wheel is built from a copy of client/python,
# so that setuptools' build/ and .egg-info never land in the source tree. Offline (--no-index).
set -euo pipefail
source_dir=$1
work=$2
python=${3:-/usr/bin/python3}
export PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_INDEX=1 PYTHONDONTWRITEBYTECODE=1

rm -rf "$work"
mkdir -p "$work"
cp -r "$source_dir/client/python" "$work/src"
rm -rf "$work/src/build" "$work/src"/*.egg-info
FROGGER_PROTO_DIR="$source_dir/proto" "$python" -m pip wheel --no-build-isolation --no-deps -q \
  -w "$work/dist" "$work/src"
"$python" -m venv --system-site-packages "$work/venv"
"$work/venv/bin/python" -m pip install --no-build-isolation --no-deps -q "$work/dist"/frogger_client-*.whl
cd "$work"
"$work/venv/bin/python" - <<'PY'
import os, sys
import frogger_client
here = os.path.realpath(frogger_client.__file__)
if not here.startswith(os.path.realpath(sys.prefix)):
    sys.exit(f"frogger_client was imported from {here}, not from the venv {sys.prefix}")
print(f"frogger_client {frogger_client.__version__} installed in {sys.prefix}")
PY
