#!/usr/bin/env bash
# The README's main job: installs dependencies, builds (Release), starts frogger-server on a free
# loopback port with its built-in models, refines a batch of 64 sampled candidates on a built-in
# object through the server (`frogger refine --server`), prints the summary and stops the server
# with SIGTERM (which must exit 0).
#
# Environment: FROGGER_DEMO_ROBOT (allegro_rh), FROGGER_DEMO_OBJECT (box), FROGGER_DEMO_N (64),
# FROGGER_DEMO_THREADS (server worker threads; default: all cores), FROGGER_SKIP_DEPS=1 to skip
# the apt-get step, FROGGER_BUILD_DIR (build/release) to use another build tree.
set -euo pipefail
cd "$(dirname "$0")/.."

robot=${FROGGER_DEMO_ROBOT:-allegro_rh}
object=${FROGGER_DEMO_OBJECT:-box}
count=${FROGGER_DEMO_N:-64}
threads=${FROGGER_DEMO_THREADS:-$(nproc)}

if [[ "${FROGGER_SKIP_DEPS:-0}" != 1 ]]; then
  ./deploy/install-deps.sh
fi
bin=${FROGGER_BUILD_DIR:-build/release}
if [[ -z "${FROGGER_BUILD_DIR:-}" ]]; then
  cmake -S . -B "$bin" -G Ninja -DCMAKE_BUILD_TYPE=Release -DFROGGER_BUILD_TESTS=OFF
fi
cmake --build "$bin" -j "$(nproc)" --target frogger frogger-server

log=$(mktemp -t frogger-demo-server.XXXXXX)
# Port 0: the server binds a free port and prints "frogger-server listening on HOST:PORT".
"$bin/server/frogger-server" --address 127.0.0.1:0 --metrics-address off --threads "$threads" \
  --log-level warn >"$log" 2>&1 &
server_pid=$!
cleanup() { kill -9 "$server_pid" 2>/dev/null || true; rm -f "$log"; }
trap cleanup EXIT

target=""
for _ in $(seq 1 600); do  # up to 60 s: the built-ins are preloaded before listening
  target=$(sed -n 's/^frogger-server listening on //p' "$log" | head -n 1)
  [[ -n "$target" ]] && break
  kill -0 "$server_pid" 2>/dev/null || { cat "$log"; echo "demo: frogger-server died" >&2; exit 1; }
  sleep 0.1
done
[[ -n "$target" ]] || { cat "$log"; echo "demo: frogger-server did not start" >&2; exit 1; }
echo "demo: frogger-server (pid $server_pid, $threads worker threads) listening on $target"

"$bin/client/cli/frogger" health --server "$target"
"$bin/client/cli/frogger" refine --server "$target" --robot "$robot" --object "$object" \
  --n "$count" --seed 0

kill -TERM "$server_pid"
status=0
wait "$server_pid" || status=$?
trap - EXIT
rm -f "$log"
if [[ $status -ne 0 ]]; then
  echo "demo: frogger-server exited with status $status after SIGTERM" >&2
  exit 1
fi
echo "demo: frogger-server stopped cleanly (exit 0)"
