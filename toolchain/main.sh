#!/usr/bin/env bash
# README's main job: build the host tools and run the headline demo.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset host > /dev/null
cmake --build --preset host -j "${HQPCTL_JOBS:-2}"
echo "=== hqp_solve: a bundled Maros-Meszaros QP (HS21)"
./build/host/bin/hqp_solve tests/data/maros_meszaros/HS21.json
