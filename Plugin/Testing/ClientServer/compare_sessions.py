"""Compare the screenshots of a parallel session with the one-process session's (same file,
same scene): Gatun Volume and ParaView's own Projected tetra, max / mean / RMS per channel in
levels of 255 and the PSNR.

    python3 compare_sessions.py <label> <gatun.png> <gatun-reference.png> \\
        <projected.png> <projected-reference.png>

Passes when Gatun Volume changes between the sessions no more than ParaView's Projected tetra
does, plus one level in the maximum and 0.05 in the mean (as the client/server test), and its
PSNR is at least 40 dB.
"""
import math
import sys

from vtkmodules.vtkIOImage import vtkPNGReader


def read_png(name):
    png = vtkPNGReader()
    png.SetFileName(name)
    png.Update()
    scalars = png.GetOutput().GetPointData().GetScalars()
    if scalars is None:
        sys.exit("cannot read " + name)
    return [tuple(int(scalars.GetComponent(i, c)) for c in range(3))
            for i in range(scalars.GetNumberOfTuples())]


def compare(a, b):
    if len(a) != len(b):
        sys.exit("images of %d and %d pixels" % (len(a), len(b)))
    n = float(len(a))
    out = {"max": [], "mean": [], "rms": []}
    squares = 0.0
    for c in range(3):
        d = [abs(p[c] - q[c]) for p, q in zip(a, b)]
        out["max"].append(max(d))
        out["mean"].append(sum(d) / n)
        out["rms"].append((sum(x * x for x in d) / n) ** 0.5)
        squares += sum(x * x for x in d)
    rms = (squares / (3 * n)) ** 0.5
    out["psnr"] = float("inf") if rms == 0 else 20 * math.log10(255.0 / rms)
    return out


def describe(s):
    return "; ".join("%s max %d mean %.3f rms %.3f" % (ch, s["max"][c], s["mean"][c], s["rms"][c])
                     for c, ch in enumerate("rgb")) + "; PSNR %.1f dB" % s["psnr"]


label, gatun, gatun_ref, projected, projected_ref = sys.argv[1:6]
g = compare(read_png(gatun), read_png(gatun_ref))
p = compare(read_png(projected), read_png(projected_ref))
print("%s vs one process, Gatun Volume: %s" % (label, describe(g)))
print("%s vs one process, Projected tetra: %s" % (label, describe(p)))
ok = g["psnr"] >= 40 and all(g["max"][c] <= p["max"][c] + 1 and g["mean"][c] <= p["mean"][c] + 0.05
                             for c in range(3))
sys.exit(0 if ok else "Gatun Volume changes more than allowed between the sessions")
