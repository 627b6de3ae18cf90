#!/usr/bin/env bash
# README's main job: build the simulation and show the quadruped standing up and taking pushes.
# The robot (MuJoCo plant, 12 simulated MIT-mode drives, an IMU stand-in) and the controller
# (the firmware's control loop with the whole-body controller) talk over the in-process
# loopback CAN bus, in lockstep on simulated time. The vcan0 variant: host_sim/README.md.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset host > /dev/null
cmake --build --preset host --target hqp_sim sim_drives -j "${HQPCTL_JOBS:-2}"
out=build/host/out
for scenario in stand push; do
  echo
  echo "=== hqp_sim --scenario ${scenario} (loopback CAN bus, whole-body controller)"
  ./build/host/bin/hqp_sim --scenario "${scenario}" --render --out "${out}/${scenario}"
done
echo
echo "Logs (CSV, one row per 1 ms cycle), plots and rendered snapshots (PNG):"
for scenario in stand push; do
  echo "  ${out}/${scenario}/${scenario}.csv"
  echo "  ${out}/${scenario}/${scenario}.png"
  if [ -f "${out}/${scenario}/${scenario}_frames.png" ]; then echo "  ${out}/${scenario}/${scenario}_frames.png"; fi
done
echo "More: ./build/host/bin/hqp_sim --list (three-legs, drive-fault), --can vcan0 (host_sim/README.md)"
