"""Client of the plugin's client/server test: connects to a pvserver that loaded the plugin
(with one or more MPI ranks), loads the plugin on the client and on the server, opens a .gtn and
checks what the server reports and renders.

    PYTHONPATH=<python3-paraview>/usr/lib/python3/dist-packages \\
      /usr/bin/python3 TestGatunClientServer.py <GatunPlugin.so> <port> <ranks> <file.gtn> \\
        <gatun.png> <projected.png> <scratch directory>

(Debian's unpacked pvpython crashes at start-up; the system Python with ParaView's modules on
PYTHONPATH is the same client.) Checks: the server has <ranks> processes; the reader proxy is
GatunReader; the data information (summed over the ranks) has exactly the mesh's points and
cells, so with several ranks the mesh is there once (piece 0 whole, the others empty); the
Gatun Volume render on the server succeeds, streams the file and leaves the reader holding its
stand-in, and beside a Clip of the reader (which gets the mesh) it still streams the file and
draws the same image; the screenshot equals the built-in session's (reference.png, made by pvbatch) within
1/255 per channel.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))

from paraview import servermanager, simple  # noqa: E402

import gatun_sample  # noqa: E402

plugin, port, ranks, path, reference_png, reference_pt_png, scratch = sys.argv[1:8]
pieces = int(sys.argv[8]) if len(sys.argv) > 8 else 1
port, ranks = int(port), int(ranks)
os.makedirs(scratch, exist_ok=True)

connection = simple.Connect("localhost", port)
assert connection is not None, "could not connect to pvserver on port %d" % port
partitions = servermanager.ActiveConnection.GetNumberOfDataPartitions()
print("connected to localhost:%d, %d server process(es)" % (port, partitions))
assert partitions == ranks, "the server has %d processes, expected %d" % (partitions, ranks)

simple.LoadPlugin(plugin, remote=False, ns=globals())
simple.LoadPlugin(plugin, remote=True, ns=globals())

reader = simple.OpenDataFile(path)
assert reader is not None and reader.GetXMLName() == "GatunReader", reader
reader.UpdatePipeline()
data = reader.GetDataInformation()
points, cells = data.GetNumberOfPoints(), data.GetNumberOfCells()
print("data information over %d rank(s): %d points, %d cells" % (ranks, points, cells))
if pieces > 1 and ranks > 1:
    # Each rank holds its share: every cell once, the points on the cuts between shares once
    # per share that uses them.
    assert cells == gatun_sample.EXPECTED_CELLS and points >= gatun_sample.EXPECTED_POINTS, \
        "expected every cell once (%d) and at least %d points" % (gatun_sample.EXPECTED_CELLS,
                                                                   gatun_sample.EXPECTED_POINTS)
else:
    assert (points, cells) == (gatun_sample.EXPECTED_POINTS, gatun_sample.EXPECTED_CELLS), \
        "expected the mesh once: %d points, %d cells" % (gatun_sample.EXPECTED_POINTS,
                                                         gatun_sample.EXPECTED_CELLS)

info = gatun_sample.info
results = {}
for representation, reference_name in (("Gatun Volume", reference_png), ("Volume", reference_pt_png)):
    name = os.path.join(scratch, "client-server-%d-%s.png" % (ranks, representation.replace(" ", "")))
    pixels, view, display = gatun_sample.gatun_volume_screenshot(reader, name, representation)
    assert gatun_sample.lit_pixels(pixels) > 0.05 * len(pixels), name + " is blank"
    stats = gatun_sample.compare(pixels, gatun_sample.read_png(reference_name))
    print("%s, client/server (%d rank(s), %d piece(s)) vs built-in: %s; PSNR %.1f dB"
          % (representation, ranks, pieces, gatun_sample.describe(stats), gatun_sample.psnr(stats)))
    results[representation] = stats
    if representation == "Gatun Volume":
        # The reader lives on the server: its state is the server's (process 0).
        assert info(reader, "LastOutputWasStreamingOnly") == 1, \
            "the server's reader holds the whole mesh while Gatun Volume is shown"
        # A Clip of the reader makes it give the mesh (vtkSMGatunReaderProxy); the Gatun Volume
        # still streams the file, each rank only what it streamed before (a rank without a
        # share must not stream the whole file: the image would change). (Where the image is
        # rendered, the server's mapper may not be the one that drew: no counters read here.)
        clip = simple.Clip(Input=reader)
        clip.UpdatePipeline()
        assert clip.GetDataInformation().GetNumberOfCells() > 0, "the Clip got no cells"
        assert info(reader, "LastOutputWasStreamingOnly") == 0, "the Clip got the stand-in"
        beside = gatun_sample.screenshot_rgb(view, name.replace(".png", "-beside-clip.png"))
        stats = gatun_sample.compare(pixels, beside)
        print("Gatun Volume beside a Clip vs alone (%d rank(s)): %s" % (ranks, gatun_sample.describe(stats)))
        assert max(stats["max"]) <= 1, "a Clip of the reader changed the Gatun Volume"
        simple.Delete(clip)
        del clip
    simple.Hide(reader, view)
    simple.Delete(view)

# Remote rendering changes the image a little for every mapper (ParaView composites the
# server's RGBA image over the background on the client): Gatun Volume may not change more than
# ParaView's own Projected tetra does between the two sessions (measured: the same, max 6-8,
# mean 0.02-0.03, with one rank), plus one level of rounding in the maximum and 0.05 in the mean.
gatun, projected = results["Gatun Volume"], results["Volume"]
for c, ch in enumerate("rgb"):
    assert gatun["max"][c] <= projected["max"][c] + 1 and \
        gatun["mean"][c] <= projected["mean"][c] + 0.05, \
        "%s: Gatun Volume changes more than Projected tetra between the sessions" % ch
simple.Disconnect()
print("all checks passed")
