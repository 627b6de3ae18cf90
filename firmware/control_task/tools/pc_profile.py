#!/usr/bin/env python3
"""Flat profile of fw_control's PC samples (image option pcprof=FILE): samples per function.

    tools/pc_profile.py build/cortex-m7/bin/fw_control.elf /tmp/pc.bin [--top 40]

A development tool (not part of the tests): it needs python3 and arm-none-eabi-nm."""
import argparse, bisect, collections, struct, subprocess

ap = argparse.ArgumentParser()
ap.add_argument("elf")
ap.add_argument("samples")
ap.add_argument("--top", type=int, default=40)
a = ap.parse_args()
syms = []
for line in subprocess.run(["arm-none-eabi-nm", "-C", "-S", "--defined-only", a.elf], capture_output=True, text=True).stdout.splitlines():
    p = line.split(maxsplit=3)
    if len(p) == 4 and p[2] in "tTwW":
        syms.append((int(p[0], 16) & ~1, int(p[1], 16), p[3]))
syms.sort()
starts = [s[0] for s in syms]
data = open(a.samples, "rb").read()
pcs = struct.unpack("<%dI" % (len(data) // 4), data)
hist = collections.Counter()
for pc in pcs:
    i = bisect.bisect_right(starts, pc & ~1) - 1
    name = "?"
    if i >= 0 and pc < syms[i][0] + syms[i][1]:
        name = syms[i][2]
    hist[name] += 1
n = len(pcs)
print("%d samples" % n)
for name, c in hist.most_common(a.top):
    print("%6.2f%%  %6d  %s" % (100.0 * c / n, c, name[:150]))
