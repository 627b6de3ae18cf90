#!/usr/bin/env python3
"""Flat profile of fw_control's PC samples (image option pcprof=FILE): samples per function
(--callers F: the callers of F's samples, from the stacked LR; exact for leaf functions).

    tools/pc_profile.py build/cortex-m7/bin/fw_control.elf /tmp/pc.bin [--top 40]

A development tool (not part of the tests): it needs python3 and arm-none-eabi-nm."""
import argparse, bisect, collections, struct, subprocess

ap = argparse.ArgumentParser()
ap.add_argument("elf")
ap.add_argument("samples")
ap.add_argument("--top", type=int, default=40)
ap.add_argument("--callers", help="for samples in this function (substring), count the callers (LR)")
a = ap.parse_args()
syms = []
for line in subprocess.run(["arm-none-eabi-nm", "-C", "-S", "--defined-only", a.elf], capture_output=True, text=True).stdout.splitlines():
    p = line.split(maxsplit=3)
    if len(p) == 4 and p[2] in "tTwW":
        syms.append((int(p[0], 16) & ~1, int(p[1], 16), p[3]))
syms.sort()
starts = [s[0] for s in syms]
data = open(a.samples, "rb").read()
words = struct.unpack("<%dI" % (len(data) // 4), data)
pairs = list(zip(words[0::2], words[1::2]))


def name_of(addr):
    i = bisect.bisect_right(starts, addr & ~1) - 1
    if i >= 0 and (addr & ~1) < syms[i][0] + syms[i][1]:
        return syms[i][2]
    return "?"


hist = collections.Counter()
for pc, lr in pairs:
    name = name_of(pc)
    if a.callers and a.callers not in name:
        continue
    hist[name_of(lr) if a.callers else name] += 1
n = sum(hist.values())
print("%d samples" % n)
for name, c in hist.most_common(a.top):
    print("%6.2f%%  %6d  %s" % (100.0 * c / n, c, name[:150]))
