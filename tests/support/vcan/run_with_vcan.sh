#!/usr/bin/env bash
# run_with_vcan.sh CMD [ARGS...]
#
# Runs CMD where a real SocketCAN interface vcan0 exists, and returns CMD's exit code.
#
#   1. native:  vcan0 already exists (it is brought up), or it can be created here
#               (root + a kernel with the vcan module): CMD runs directly.
#   2. UML:     the kernel has no CAN (many containers and CI runners). CMD runs inside
#               User-Mode Linux (/usr/bin/linux.uml from Debian's user-mode-linux package),
#               booted with the host's own filesystem as root (hostfs), so the host's binaries
#               run unchanged and files written inside appear on the host. The guest loads
#               can, can-raw, can-dev, vcan by path (no modprobe config inside), creates vcan0,
#               runs CMD in the current directory, writes CMD's exit code and output to a host
#               directory and powers off. linux.uml's own exit status does not carry the
#               guest's result, hence the file.
#   3. neither: prints "SKIPPED: ..." and exits 77 (ctest: SKIP_RETURN_CODE 77).
#
# Environment:
#   HQPCTL_VCAN_ROUTE=native|uml|auto (default auto)  force a route (for testing the runner)
#   HQPCTL_VCAN_TIMEOUT=seconds (default 120)         wall-clock limit for the UML guest
#   HQPCTL_UML_MEM (default 256M)                      guest memory
#   HQPCTL_UML_BIN (default linux.uml from PATH)       the UML kernel (a missing one = skip)
#   HQPCTL_VCAN_NO_UML="reason"                        never use UML: skip (77) with this reason
#                                                      (e.g. AddressSanitizer builds: ASan's shadow
#                                                      memory cannot be mapped inside UML)
#   HQPCTL_UML_MODULES="net/sched/sch_netem.ko ..."    extra modules (paths under the UML kernel's
#                                                      module dir) to load in the guest, best effort
# Inside CMD, HQPCTL_VCAN_ROUTE tells which route was taken (native or uml). The UML guest starts
# with an empty environment: the runner passes PATH, HOME, LANG and every HQPCTL_* variable in.
# Cost: a UML boot takes ~4-5 s; syscalls inside cost ~100x native (ptrace), so CMD should do
# all its checks in one run and in lockstep, not in wall-clock loops.
set -uo pipefail

if [ "$#" -lt 1 ]; then
  echo "usage: $0 CMD [ARGS...]" >&2
  exit 2
fi

route="${HQPCTL_VCAN_ROUTE:-auto}"
timeout_s="${HQPCTL_VCAN_TIMEOUT:-120}"
iface=vcan0

# IFF_UP is bit 0 of /sys/class/net/<if>/flags.
iface_is_up() { [ $(( $(cat "/sys/class/net/${iface}/flags" 2>/dev/null || echo 0) & 1 )) -eq 1 ]; }

vcan_usable_natively() {
  if [ -d "/sys/class/net/${iface}" ]; then
    iface_is_up || ip link set up "${iface}" 2>/dev/null || true
    iface_is_up
    return
  fi
  [ "$(id -u)" -eq 0 ] || return 1
  modprobe vcan 2>/dev/null || true
  ip link add dev "${iface}" type vcan 2>/dev/null || return 1
  ip link set up "${iface}" 2>/dev/null || return 1
  return 0
}

if [ "${route}" != "auto" ] && [ "${route}" != "native" ] && [ "${route}" != "uml" ]; then
  echo "FAILED: HQPCTL_VCAN_ROUTE must be auto, native or uml (is '${route}')" >&2
  exit 2
fi
if [ "${route}" = "auto" ] || [ "${route}" = "native" ]; then
  if vcan_usable_natively; then
    echo "run_with_vcan: native ${iface}" >&2
    HQPCTL_VCAN_ROUTE=native "$@"
    exit $?
  fi
  if [ "${route}" = "native" ]; then
    echo "FAILED: HQPCTL_VCAN_ROUTE=native but ${iface} does not exist and cannot be created" >&2
    exit 1
  fi
fi

if [ -n "${HQPCTL_VCAN_NO_UML:-}" ]; then
  echo "SKIPPED: no ${iface} here and User-Mode Linux is ruled out: ${HQPCTL_VCAN_NO_UML}" >&2
  exit 77
fi
uml="${HQPCTL_UML_BIN:-$(command -v linux.uml || echo /usr/bin/linux.uml)}"
moddir=""
for d in /usr/lib/uml/modules/*/kernel; do
  if [ -f "${d}/drivers/net/can/vcan.ko" ]; then moddir="${d}"; fi
done
if [ ! -x "${uml}" ] || [ -z "${moddir}" ]; then
  echo "SKIPPED: no ${iface} here (kernel without CAN or no permission) and no User-Mode Linux" \
       "with CAN modules (apt-get install user-mode-linux kmod iproute2 can-utils)" >&2
  # In CI (CI=true) or when asked (HQPCTL_VCAN_REQUIRED=1) a missing route is a failure: the
  # vcan tests must really run there, not pass as skipped because an install step was missed.
  if [ "${CI:-}" = "true" ] || [ -n "${HQPCTL_VCAN_REQUIRED:-}" ]; then
    echo "FAILED: vcan tests are required here (CI=true or HQPCTL_VCAN_REQUIRED)" >&2
    exit 1
  fi
  exit 77
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/hqpctl-vcan.XXXXXX")
umid="hqpctl-vcan-$$"  # UML keeps a control directory ~/.uml/<umid> while it runs
trap 'rm -rf "${work}" "${HOME:-/root}/.uml/${umid}"' EXIT
# The command line and the HQPCTL_* environment, quoted for the guest's bash.
cmdline=$(printf '%q ' "$@")
envlines=""
while IFS= read -r name; do
  [ "${name}" = "HQPCTL_VCAN_ROUTE" ] && continue
  envlines+="export ${name}=$(printf '%q' "${!name}")"$'\n'
done < <(compgen -e | grep '^HQPCTL_' || true)
cat > "${work}/init" <<INIT
#!/bin/bash
# PID 1 of the UML guest: environment is empty at start.
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
export HOME=/root LANG=C.UTF-8 HQPCTL_VCAN_ROUTE=uml
${envlines}
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t tmpfs tmpfs /dev/shm 2>/dev/null
step() { "\$@" >> "${work}/setup.log" 2>&1 || { echo "guest setup failed: \$*" >> "${work}/setup.log"; echo 125 > "${work}/rc"; poweroff -f; }; }
step insmod ${moddir}/net/can/can.ko
step insmod ${moddir}/net/can/can-raw.ko
step insmod ${moddir}/drivers/net/can/dev/can-dev.ko
step insmod ${moddir}/drivers/net/can/vcan.ko
for m in ${HQPCTL_UML_MODULES:-}; do insmod ${moddir}/\${m} >> "${work}/setup.log" 2>&1; done
step ip link add dev ${iface} type vcan
step ip link set up ${iface}
cd $(printf '%q' "${PWD}")
${cmdline} > "${work}/out.log" 2>&1
echo \$? > "${work}/rc.tmp" && mv "${work}/rc.tmp" "${work}/rc"
sync
poweroff -f
INIT
chmod +x "${work}/init"

echo "run_with_vcan: booting User-Mode Linux (${uml}) for ${iface}" >&2
# TMPDIR: UML maps its guest memory from a file there.
TMPDIR="${work}" timeout --kill-after=5 "${timeout_s}" "${uml}" \
  umid="${umid}" mem="${HQPCTL_UML_MEM:-256M}" root=/dev/root rootfstype=hostfs rootflags=/ rw \
  init="${work}/init" con=null con0=null,fd:2 > "${work}/uml.log" 2>&1 < /dev/null
uml_status=$?

[ -f "${work}/out.log" ] && cat "${work}/out.log"
if [ ! -f "${work}/rc" ]; then
  echo "FAILED: the UML guest left no exit code (linux.uml status ${uml_status}," \
       "124 = timeout after ${timeout_s} s). Guest console:" >&2
  tail -n 30 "${work}/uml.log" >&2
  [ -f "${work}/setup.log" ] && cat "${work}/setup.log" >&2
  exit 1
fi
rc=$(cat "${work}/rc")
if [ "${rc}" = "125" ]; then
  echo "FAILED: vcan setup inside UML failed:" >&2
  cat "${work}/setup.log" >&2
  exit 1
fi
exit "${rc}"
