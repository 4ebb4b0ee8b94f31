#!/usr/bin/env bash
# Writes the seed corpus of the robot_model harness (tests/fuzz/corpus/robot_model) from the
# project's own robots: URDF, "\n@@@@\n", hand spec, then per mesh "\n@@@@\n" name "\n" bytes
# (see fuzz_robot_model.cpp).
#   tests/fuzz/make_robot_seeds.sh tests/fuzz/corpus/robot_model
set -euo pipefail
cd "$(dirname "$0")/../.."
out=$1
mkdir -p "$out"
sep=$'\n@@@@\n'
seed() {  # name urdf spec [mesh_name mesh_file]...
  local name=$1 urdf=$2 spec=$3
  shift 3
  {
    cat "$urdf"
    printf '%s' "$sep"
    cat "$spec"
    while [ $# -gt 0 ]; do
      printf '%s%s\n' "$sep" "$1"
      cat "$2"
      shift 2
    done
  } >"$out/$name"
}
for r in allegro_rh barrett_bh280 fr3_allegro_rh; do
  seed "$r" "assets/robots/$r/$r.urdf" "assets/robots/$r/$r.hand.json"
done
data=tests/unit/robot/data
seed chain_floating "$data/chain.urdf" "$data/chain_floating.hand.json" cube.obj "$data/cube.obj"
seed chain_fixed "$data/chain.urdf" "$data/chain_fixed.hand.json" cube.obj "$data/cube.obj"
seed chain_flat_mesh "$data/chain.urdf" "$data/chain_fixed.hand.json" cube.obj "$data/flat.obj"
seed chain_missing_mesh "$data/chain.urdf" "$data/chain_floating.hand.json"
seed mimic "$data/mimic.urdf" "$data/mimic.hand.json"
