"""Compare the screenshots of a parallel session with the one-process session's (same file,
same scene): Gatun Volume and ParaView's own Projected tetra, max / mean / RMS per channel in
levels of 255 and the PSNR.

    python3 compare_sessions.py <label> <gatun.png> <gatun-reference.png> \\
        <projected.png> <projected-reference.png>

Passes when Gatun Volume changes between the sessions no more than ParaView's Projected tetra
does, plus one level in the maximum and 0.05 in the mean (as the client/server test), and its
PSNR is at least 40 dB.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
import gatun_sample  # noqa: E402


def describe(stats):
    return gatun_sample.describe(stats) + "; PSNR %.1f dB" % gatun_sample.psnr(stats)


label, gatun, gatun_ref, projected, projected_ref = sys.argv[1:6]
g = gatun_sample.compare(gatun_sample.read_png(gatun), gatun_sample.read_png(gatun_ref))
p = gatun_sample.compare(gatun_sample.read_png(projected), gatun_sample.read_png(projected_ref))
print("%s vs one process, Gatun Volume: %s" % (label, describe(g)))
print("%s vs one process, Projected tetra: %s" % (label, describe(p)))
ok = gatun_sample.psnr(g) >= 40 and all(
    g["max"][c] <= p["max"][c] + 1 and g["mean"][c] <= p["mean"][c] + 0.05 for c in range(3))
sys.exit(0 if ok else "Gatun Volume changes more than allowed between the sessions")
