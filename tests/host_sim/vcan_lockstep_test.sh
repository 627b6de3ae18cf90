#!/bin/sh
# Runs inside a world with vcan0 (natively or in User-Mode Linux: tests/support/vcan/run_with_vcan.sh).
#   vcan_lockstep_test.sh BINDIR WORKDIR [CONTROLLER]   (CONTROLLER: wbc or pd, default wbc)
# Checks, against independent peers where there are some:
#  1. the same seed over vcan0 (controller and robot side on two sockets) gives a CSV log
#     byte-identical to the in-process loopback run;
#  2. candump (can-utils) on vcan0 sees, in every cycle, one command to each of the 12 motor
#     ids, one SYNC, 12 MIT replies on the master id naming motors 1..12, 7 IMU frames and one
#     STEP_DONE;
#  3. the same over vcan0 with the robot side in its own process (sim_drives) completes and
#     reaches the same final state as the in-process run (its log has no simulator-only
#     columns, so only the controller's view is compared).
# Prints "N passed, M failed" and exits non-zero on any failure.
set -u
BIN=$1
W=$2
DUR=0.15        # 150 cycles: each costs ~25 ms inside UML (every frame is a ptrace'd syscall)
CYCLES=150
mkdir -p "$W"
rm -rf "$W"/*
pass=0
fail=0
ok() { echo "PASS: $*"; pass=$((pass + 1)); }
ko() { echo "FAIL: $*"; fail=$((fail + 1)); }
CTRL=${3:-wbc}
ROBOT_ARGS="--scenario stand --duration $DUR --seed 7"
COMMON="$ROBOT_ARGS --controller $CTRL --no-timing --no-plot"

"$BIN/hqp_sim" $COMMON --out "$W/loopback" > "$W/loopback.txt" 2>&1 || ko "loopback run failed: $(cat "$W/loopback.txt")"

candump -L -r 4194304 vcan0 > "$W/candump.log" 2> "$W/candump.err" &
CD=$!
# Wait until candump really listens: send a marker (id 7FF, outside the simulation's ids)
# until it shows up in the capture (a loaded machine can take seconds to start it in UML).
for i in $(seq 1 100); do
  cansend vcan0 7FF#AA
  sleep 0.1
  grep -q " 7FF#AA" "$W/candump.log" 2>/dev/null && break
done
start=$(date +%s.%N)
"$BIN/hqp_sim" $COMMON --can vcan0 --out "$W/vcan" > "$W/vcan.txt" 2>&1
rc=$?
end=$(date +%s.%N)
# And until it has read everything: an end marker after the last frame of the run.
for i in $(seq 1 100); do
  cansend vcan0 7FF#BB
  sleep 0.1
  grep -q " 7FF#BB" "$W/candump.log" 2>/dev/null && break
done
kill "$CD" 2>/dev/null
wait "$CD" 2>/dev/null
cat "$W/vcan.txt"
echo "vcan0 in-process: $DUR s simulated in $(awk -v a="$start" -v b="$end" 'BEGIN { printf("%.2f", b - a) }') s wall (route ${HQPCTL_VCAN_ROUTE:-?})"
[ "$rc" = 0 ] && ok "hqp_sim over vcan0 completed" || ko "hqp_sim over vcan0 exited $rc"
if cmp -s "$W/loopback/stand.csv" "$W/vcan/stand.csv"; then
  ok "vcan0 log is byte-identical to the loopback log ($(wc -l < "$W/vcan/stand.csv") lines)"
else
  ko "vcan0 log differs from the loopback log"; cmp "$W/loopback/stand.csv" "$W/vcan/stand.csv" | head -3
fi

# Frames per cycle, as candump saw them. A cycle ends with STEP_DONE (081).
awk -v cycles=$CYCLES '
  function hex(s,   i, v) { v = 0; s = toupper(s); for (i = 1; i <= length(s); i++) v = v * 16 + index("0123456789ABCDEF", substr(s, i, 1)) - 1; return v }
  { split($3, a, "#"); id = a[1]; d = a[2];
    if (id == "080") sync++;
    else if (id == "081") {
      done++;
      bad = 0;
      for (m = 1; m <= 12; m++) { if (cmd[m] != 1 || rep[m] != 1) bad = 1 }
      if (imu != 7) bad = 1;
      if (bad) { badcycles++; if (badcycles <= 3) printf("cycle %d: commands/replies/imu wrong (imu %d)\n", done - 1, imu) }
      delete cmd; delete rep; imu = 0;
    }
    else if (id == "000") { m = hex(substr(d, 1, 2)); rep[m]++ }
    else if (id ~ /^09[0-6]$/) imu++;
    else if (id == "7FF") next;
    else { m = hex(id); if (m >= 1 && m <= 12) cmd[m]++; else other++ }
  }
  END { printf("candump: %d SYNC, %d STEP_DONE, %d bad cycles, %d other frames\n", sync, done, badcycles, other);
        exit !(sync == cycles && done == cycles && badcycles == 0 && other == 0) }' "$W/candump.log" \
  && ok "candump saw $CYCLES cycles of 12 commands + SYNC + 12 replies + 7 IMU + STEP_DONE" \
  || ko "candump frame counts (see above; $(wc -l < "$W/candump.log") frames captured)"

# The robot side in its own process.
"$BIN/sim_drives" --can vcan0 $ROBOT_ARGS > "$W/sim_drives.txt" 2>&1 &
SD=$!
sleep 1
start=$(date +%s.%N)
"$BIN/hqp_sim" $COMMON --can vcan0 --external-drives --out "$W/external" > "$W/external.txt" 2>&1
rc=$?
end=$(date +%s.%N)
echo "vcan0, two processes: $DUR s simulated in $(awk -v a="$start" -v b="$end" 'BEGIN { printf("%.2f", b - a) }') s wall"
wait "$SD"
sdrc=$?
cat "$W/sim_drives.txt"
[ "$rc" = 0 ] && [ "$sdrc" = 0 ] && ok "hqp_sim + sim_drives (two processes) completed" \
  || ko "two processes: hqp_sim $rc, sim_drives $sdrc: $(cat "$W/external.txt")"
# Controller-side columns (measured joints, setpoints, reported torques) must match the
# in-process run exactly: same frames, same order, same numbers. Per joint the log has 9
# columns from column 12 on; the 9th (torque applied in the plant) exists only in-process.
ctrl_cols() { awk -F, '{ s = ""; for (c = 12; c <= 119; c++) if ((c - 12) % 9 != 8) s = s $c ","; print s }' "$1"; }
ctrl_cols "$W/loopback/stand.csv" > "$W/loopback_ctrl.csv"
ctrl_cols "$W/external/stand.csv" > "$W/external_ctrl.csv"
if [ -s "$W/external_ctrl.csv" ] && cmp -s "$W/loopback_ctrl.csv" "$W/external_ctrl.csv"; then
  ok "two-process run: the controller's joint measurements and commands equal the loopback run's"
else
  ko "two-process run differs from the loopback run"
fi

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
