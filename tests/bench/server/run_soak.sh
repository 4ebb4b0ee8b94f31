#!/bin/sh
# The soak and fault benchmark (soak.py) against a build tree:
#   tests/bench/server/run_soak.sh BUILD_DIR [soak.py options...]
# e.g. the reported run:  tests/bench/server/run_soak.sh build/test --duration 600 --json soak.json
set -eu
build=$1
shift
here=$(cd "$(dirname "$0")" && pwd)
PYTHONPATH="$build/client/python/generated${PYTHONPATH:+:$PYTHONPATH}" \
  exec /usr/bin/python3 "$here/soak.py" --server "$build/server/frogger-server" "$@"
