"""pvbatch test of the plugin's "Gatun Volume" representation (vtkGatunStreamingRayCaster as a
volume mapper of ParaView's unstructured-grid volume representation).

    xvfb-run -a pvbatch TestGatunPvbatchVolume.py <GatunPlugin.so> <scratch directory>

Checks that unstructured grids offer "Gatun Volume", that it renders with
vtkGatunStreamingRayCaster (not a fallback mapper), that the image is not blank and that it
matches ParaView's own "Volume" (Projected tetra) rendering of the same mesh, colour map and
opacity: mean channel difference under 3/255 and at most 0.5% of the pixels off by more than 16;
that a screenshot larger than the view (rendered in tiles, with camera window centres) equals
the screenshot of a view of its size within 1/255;
and, in the same run, with VTK's vtkUnstructuredGridVolumeRayCastMapper ("Bunyk ray cast"):
max, mean and RMS per channel reported, bounded as drawn and after displacing the Gatun image the
way VTK's ray cast image reaches the screen (see the bounds below and
gatun_sample.as_vtk_ray_cast_displays).

Streaming from the file: with the reader as source and GatunStreamFromFile on (the default), the
ray caster streams the .gtn (nothing encoded) and the reader holds only its stand-in (no cells,
under a quarter of the full grid's memory); with GatunStreamFromFile off the reader holds the
mesh again, the delivered grid is encoded and the image is the same (within 1/255); a source
that is not the reader (the Tetrahedralize filter) is encoded and renders the same image; a
Clip of the reader gets the mesh while the streaming Gatun Volume is shown (the reader gives the
mesh to all its consumers then; the image does not change), also after its plane moved, and the
stand-in comes back when the Clip is deleted; SaveData of the reader meanwhile writes every
cell; a Surface (then Outline) of the reader in a second view gets cells while the Gatun Volume
is shown, a Gatun Volume or a hidden representation there does not count, and once that view is
deleted the stand-in comes back and the image is drawn as before; once the Gatun Volume is
hidden, a Surface of the reader in another view gets the whole mesh.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from paraview import simple  # noqa: E402

import gatun_sample  # noqa: E402

# Bounds against Bunyk, in levels of 255 (measured on this scene: as drawn, mean 1.3-1.5 and
# 1.04% of the pixels off by more than 16; displaced, mean 0.76-1.11, RMS 1.5-2.0, 7 pixels).
# As drawn, VTK's half-pixel corner rays and W/(W-1) texture stretch shift edges: bounded loosely.
BUNYK_RAW_MEAN = 2.5
BUNYK_RAW_FAR_FRACTION = 0.02
# Displaced the same way, what is left is VTK's optics: colours truncated to 8 bits (about 0.5
# on average), the 128x128x256 pre-integration table with nearest lookup (the default
# integrator for point scalars), screen-space barycentric interpolation, and a few NaN or
# far-plane samples on faces seen edge-on (the isolated pixels off by up to 64).
BUNYK_MEAN = 1.6
BUNYK_RMS = 3.0
BUNYK_FAR_FRACTION = 0.0005

plugin, scratch = sys.argv[1], sys.argv[2]
os.makedirs(scratch, exist_ok=True)
simple.LoadPlugin(plugin, remote=False, ns=globals())

path = os.path.join(scratch, "wavelet.gtn")
tetrahedra = gatun_sample.make_sample(path)
reader = simple.OpenDataFile(path)
assert reader is not None and reader.GetXMLName() == "GatunReader"

view = gatun_sample.black_view()
display = simple.Show(reader, view)
assert "Gatun Volume" in display.Representation.Available, display.Representation.Available

# ParaView's own volume rendering first: it sets up the colour map and opacity function that
# both representations share.
display.SetRepresentationType("Volume")
simple.ColorBy(display, ("POINTS", "RTData"))
display.RescaleTransferFunctionToDataRange(True, False)
view.ResetCamera()
camera = view.GetActiveCamera()
camera.Azimuth(30)
camera.Elevation(20)
view.ResetCamera()
reference = gatun_sample.screenshot_rgb(view, os.path.join(scratch, "projected-tetra.png"))

display.SetRepresentationType("Gatun Volume")
assert display.Representation == "Gatun Volume"
for name in ("GatunIntegrator", "GatunSampleDistance", "GatunNumberOfThreads", "GatunMaximumRayMemory",
             "GatunUseDepthBuffer"):
    assert name in display.ListProperties(), name + " is not a display property"
assert display.GatunIntegrator == "Exact", display.GatunIntegrator
assert display.GatunStreamFromFile == 1, "GatunStreamFromFile must be on by default"
gatun = gatun_sample.screenshot_rgb(view, os.path.join(scratch, "gatun-volume.png"))

# With the reader as source the ray caster streams the file: the reader holds its stand-in.
info = gatun_sample.info
assert info(display, "GatunRenderSucceeded") == 1, "the Gatun render failed"
assert info(display, "GatunStreamingRequested") == 1, "the representation did not ask for streaming"
assert info(display, "GatunRenderedFromFile") == 1, "the ray caster did not stream the .gtn file"
assert info(display, "GatunNumberOfEncodes") == 0, "the ray caster encoded a grid"
assert info(reader, "LastOutputWasStreamingOnly") == 1, "the reader made the whole mesh"
stand_in = reader.GetClientSideObject().GetOutputDataObject(0)
assert stand_in.GetNumberOfCells() == 0, "%d cells in the stand-in" % stand_in.GetNumberOfCells()
assert stand_in.GetNumberOfPoints() == gatun_sample.EXPECTED_POINTS, stand_in.GetNumberOfPoints()
stand_in_kib = stand_in.GetActualMemorySize()

# Interactive renders get the shorter time ParaView allocates to them: AutoAdjustSampleDistances
# may then cast fewer rays (how many depends on the machine's speed: printed, not asserted);
# the still render after them is 1:1 again, as the one before them.
assert info(display, "GatunLastImageSampleDistance") == 1.0, "a still render was not 1:1"
interactive = []
for _ in range(3):
    camera.Azimuth(5)
    view.InteractiveRender()
    interactive.append(info(display, "GatunLastImageSampleDistance"))
camera.Azimuth(-15)
view.StillRender()
print("image sample distance: interactive renders %s, still render %s"
      % (", ".join("%.2f" % d for d in interactive), info(display, "GatunLastImageSampleDistance")))
assert all(d >= 1.0 for d in interactive), interactive
assert info(display, "GatunLastImageSampleDistance") == 1.0, "the still render after interaction was not 1:1"

# The representation that drew it, and its mapper (built-in session: client-side objects).
active = display.GetClientSideObject().GetActiveRepresentation()
assert active.GetClassName() == "vtkGatunVolumeRepresentation", active.GetClassName()
mapper = active.GetActiveVolumeMapper()
assert mapper.GetClassName() == "vtkGatunStreamingRayCaster", mapper.GetClassName()

n = len(gatun)
lit = gatun_sample.lit_pixels(gatun)
assert lit > 0.05 * n, "Gatun Volume image is (nearly) blank: %d of %d pixels lit" % (lit, n)
assert gatun_sample.lit_pixels(reference) > 0.05 * n, "reference image is blank"
stats = gatun_sample.compare(gatun, reference)
mean = sum(stats["pixel"]) / float(n)
far = sum(1 for d in stats["pixel"] if d > 16)
print("Gatun Volume vs Projected tetra: %d of %d pixels lit, mean difference %.3f, max %d, "
      "%d pixels off by more than 16" % (lit, n, mean, max(stats["pixel"]), far))
print("  per channel: " + gatun_sample.describe(stats))
assert mean < 3.0, "mean difference %.3f to Projected tetra" % mean
assert far <= 0.005 * n, "%d pixels differ by more than 16 from Projected tetra" % far

# A screenshot larger than the view is rendered in tiles, each with the camera's window centre
# on the tile and a narrower view: put together they must be the image rendered whole (before
# the ray caster took window centres, a 400x300 screenshot of a 120x90 view was 149 levels off).
whole = gatun_sample.screenshot_rgb(view, os.path.join(scratch, "gatun-volume-whole.png"))
view.ViewSize = [200, 150]
tiled = gatun_sample.screenshot_rgb(view, os.path.join(scratch, "gatun-volume-tiled.png"))
view.ViewSize = [400, 300]
tiles = gatun_sample.compare(tiled, whole)
print("Gatun Volume, a 400x300 screenshot of a 200x150 view (2x2 tiles) vs of a 400x300 view: "
      + gatun_sample.describe(tiles))
assert max(tiles["pixel"]) <= 1, "the tiled screenshot differs by %d levels" % max(tiles["pixel"])

# The same scene with VTK's vtkUnstructuredGridVolumeRayCastMapper: ParaView 5.11 registers it
# as "Bunyk ray cast" (vtkSIUnstructuredGridVolumeRepresentationProxy, sub-proxy
# VolumeBunykMapper); checked below on the object that drew the image.
display.SetRepresentationType("Volume")
display.SelectMapper = "Bunyk ray cast"
bunyk = gatun_sample.screenshot_rgb(view, os.path.join(scratch, "bunyk.png"))
active = display.GetClientSideObject().GetActiveRepresentation()
mapper = active.GetActiveVolumeMapper()
assert mapper.GetClassName() == "vtkUnstructuredGridVolumeRayCastMapper", mapper.GetClassName()
assert gatun_sample.lit_pixels(bunyk) > 0.05 * n, "Bunyk image is blank"
raw = gatun_sample.compare(gatun, bunyk)
raw_far = sum(1 for d in raw["pixel"] if d > 16)
print("Gatun Volume vs Bunyk ray cast (%s), as drawn: %s; %d pixels (%.2f%%) off by more than 16"
      % (mapper.GetClassName(), gatun_sample.describe(raw), raw_far, 100.0 * raw_far / n))
# Most of that is VTK's display geometry (corner rays + the W/(W-1) texture stretch), which
# moves every edge by up to half a pixel: compare with the Gatun image put on screen the same way.
shifted = gatun_sample.as_vtk_ray_cast_displays(gatun, 400, 300)
stats = gatun_sample.compare(shifted, bunyk)
far = sum(1 for d in stats["pixel"] if d > 16)
print("Gatun Volume (displaced like VTK's ray cast image) vs Bunyk: %s; %d pixels (%.2f%%) off "
      "by more than 16" % (gatun_sample.describe(stats), far, 100.0 * far / n))
assert raw_far <= BUNYK_RAW_FAR_FRACTION * n, "%d pixels differ by more than 16 from Bunyk" % raw_far
for c, ch in enumerate("rgb"):
    assert raw["mean"][c] < BUNYK_RAW_MEAN, "%s: mean difference %.3f to Bunyk" % (ch, raw["mean"][c])
    assert stats["mean"][c] < BUNYK_MEAN, "%s: mean difference %.3f to displaced Bunyk" % (ch, stats["mean"][c])
    assert stats["rms"][c] < BUNYK_RMS, "%s: RMS difference %.3f to displaced Bunyk" % (ch, stats["rms"][c])
assert far <= BUNYK_FAR_FRACTION * n, "%d pixels differ by more than 16 from displaced Bunyk" % far

# Streaming off: the reader makes the mesh again, the ray caster encodes ParaView's delivered
# copy; the image must not change (same mesh, same engine).
display.SetRepresentationType("Gatun Volume")
display.GatunStreamFromFile = 0
encoded = gatun_sample.screenshot_rgb(view, os.path.join(scratch, "gatun-volume-encoded.png"))
assert info(display, "GatunRenderedFromFile") == 0 and info(display, "GatunNumberOfEncodes") == 1
assert info(reader, "LastOutputWasStreamingOnly") == 0, "the reader still gives the stand-in"
full = reader.GetClientSideObject().GetOutputDataObject(0)
assert full.GetNumberOfCells() == gatun_sample.EXPECTED_CELLS, full.GetNumberOfCells()
full_kib = full.GetActualMemorySize()
stats = gatun_sample.compare(gatun, encoded)
print("reader output memory: streaming stand-in %d KiB, full grid %d KiB (%.1f%%)"
      % (stand_in_kib, full_kib, 100.0 * stand_in_kib / full_kib))
print("Gatun Volume streamed from the file vs encoded from the delivered grid: "
      + gatun_sample.describe(stats))
# Points (3 floats) and RTData (1 float) against that plus 40000 tetrahedra of 4 ids, an
# offset and a type (about 41 bytes each, 4.3 per point): about a tenth.
assert stand_in_kib < 0.25 * full_kib, "the stand-in is not small"
assert max(stats["max"]) <= 1, "streaming from the file changed the image"

# A source that is not the Gatun reader (the tetrahedralized Wavelet the file was written from)
# renders as before: the delivered grid is encoded.
display.GatunStreamFromFile = 1
simple.Render(view)
assert info(reader, "LastOutputWasStreamingOnly") == 1, "streaming on again: no stand-in"

# A filter applied to the reader while its streaming Gatun Volume is shown gets the mesh: the
# reader's proxy sees a consumer that is not a representation and sets ConsumersNeedMesh, and
# the reader gives the mesh to all its consumers (their data is shared). The Gatun Volume
# renders the same image meanwhile; once the filter is deleted the stand-in comes back.
encodes_before = info(display, "GatunNumberOfEncodes")
clip = simple.Clip(Input=reader)
clip.UpdatePipeline()
clip_cells = clip.GetDataInformation().GetNumberOfCells()
assert reader.ConsumersNeedMesh == 1, "the reader's proxy did not see the Clip"
assert clip_cells > 0, "the Clip of the reader got no cells"
assert info(reader, "LastOutputWasStreamingOnly") == 0, "the reader gave a filter the stand-in"
with_clip = gatun_sample.screenshot_rgb(view, os.path.join(scratch, "gatun-volume-with-clip.png"))
assert info(display, "GatunRenderSucceeded") == 1, "the Gatun render failed beside a Clip"
assert info(reader, "LastOutputWasStreamingOnly") == 0, "rendering took the mesh from the Clip"
clip.ClipType.Origin = [c + 1e-3 for c in clip.ClipType.Origin]
clip.UpdatePipeline()
assert clip.GetDataInformation().GetNumberOfCells() > 0, "the moved Clip got no cells"
stats = gatun_sample.compare(gatun, with_clip)
print("Gatun Volume beside a Clip of the reader (%d cells; streamed from the file: %d, encodes: "
      "%d) vs alone: %s" % (clip_cells, info(display, "GatunRenderedFromFile"),
                            info(display, "GatunNumberOfEncodes"), gatun_sample.describe(stats)))
assert max(stats["max"]) <= 1, "a Clip of the reader changed the Gatun Volume"
# The reader gives the mesh, but the Gatun Volume still streams the file: the representation
# marks its delivered copy of the reader's output (never the reader's output itself, which
# the Clip gets: a Gatun Volume of the Clip must render the Clip).
assert info(display, "GatunRenderedFromFile") == 1, "beside a Clip the Gatun Volume stopped streaming"
assert info(display, "GatunNumberOfEncodes") == encodes_before, "beside a Clip the Gatun Volume encoded the mesh"
clipped = simple.Show(clip, view)
clipped.SetRepresentationType("Gatun Volume")
simple.ColorBy(clipped, ("POINTS", "RTData"))
simple.Hide(reader, view)
clipped_image = gatun_sample.screenshot_rgb(view, os.path.join(scratch, "gatun-volume-of-clip.png"))
assert info(clipped, "GatunRenderSucceeded") == 1 and info(clipped, "GatunRenderedFromFile") == 0, \
    "the Gatun Volume of the Clip streamed the reader's file"
stats = gatun_sample.compare(gatun, clipped_image)
print("Gatun Volume of the Clip vs of the reader: " + gatun_sample.describe(stats))
assert max(stats["max"]) > 16, "the Gatun Volume of the Clip shows the whole mesh"
simple.Delete(clipped)
del clipped
simple.Show(reader, view)
simple.Delete(clip)
del clip
assert reader.ConsumersNeedMesh == 0, "the Clip deleted, the reader's proxy still sees it"
simple.Render(view)
assert info(reader, "LastOutputWasStreamingOnly") == 1, "the Clip deleted: no stand-in again"
# Saving the reader's data while the streaming Gatun Volume is shown writes the whole mesh (a
# writer is a consumer like the Clip), not the stand-in.
saved = os.path.join(scratch, "saved-while-streaming.vtu")
simple.SaveData(saved, proxy=reader)
written = simple.OpenDataFile(saved)
written.UpdatePipeline()
written_cells = written.GetDataInformation().GetNumberOfCells()
simple.Delete(written)
del written
assert written_cells == gatun_sample.EXPECTED_CELLS, "saved %d cells" % written_cells
print("saved while streaming: %d cells" % written_cells)
simple.Render(view)
assert info(reader, "LastOutputWasStreamingOnly") == 1, "after saving: no stand-in again"
# A Surface of the reader in a second view, shown while the streaming Gatun Volume is: the
# reader's proxy counts a visible representation that is not a Gatun Volume, and the surface
# gets the mesh. Deleting that view gives the Gatun Volume its stand-in back, and its next
# image is still drawn (pvbatch's views share one OpenGL context: a texture the mapper kept
# across frames failed to draw once the other view had released its resources).
view2 = simple.CreateView("RenderView")
surface = simple.Show(reader, view2)
surface.SetRepresentationType("Surface")
assert reader.ConsumersNeedMesh == 1, "the reader's proxy did not see the visible Surface"
simple.Render(view2)
surface_cells = surface.GetRepresentedDataInformation().GetNumberOfCells()
assert surface_cells > 0, "a Surface beside the streaming Gatun Volume got no cells"
simple.Render(view)
assert info(display, "GatunRenderedFromFile") == 1, "beside a Surface the Gatun Volume stopped streaming"
surface.SetRepresentationType("Gatun Volume")
assert reader.ConsumersNeedMesh == 0, "a Gatun Volume in the second view still counts as needing the mesh"
surface.SetRepresentationType("Outline")
assert reader.ConsumersNeedMesh == 1, "an Outline in the second view does not count"
simple.Hide(reader, view2)
assert reader.ConsumersNeedMesh == 0, "a hidden representation still counts"
simple.Show(reader, view2)
assert reader.ConsumersNeedMesh == 1, "shown again, the Outline does not count"
simple.Delete(surface)
del surface
simple.Delete(view2)
del view2
assert reader.ConsumersNeedMesh == 0, "the second view deleted, the reader's proxy still sees its Outline"
after_view = gatun_sample.screenshot_rgb(view, os.path.join(scratch, "gatun-volume-after-view.png"))
assert info(display, "GatunRenderSucceeded") == 1, "the Gatun render failed after a view was deleted"
assert info(reader, "LastOutputWasStreamingOnly") == 1, "the second view deleted: no stand-in again"
stats = gatun_sample.compare(gatun, after_view)
print("Surface in a second view beside the streaming Gatun Volume: %d cells; Gatun Volume after "
      "that view was deleted vs before: %s" % (surface_cells, gatun_sample.describe(stats)))
assert max(stats["max"]) <= 1, "the Gatun Volume drew a different image after a view was deleted"
simple.Hide(reader, view)
other = simple.Show(tetrahedra, view)
other.SetRepresentationType("Gatun Volume")
simple.ColorBy(other, ("POINTS", "RTData"))
from_filter = gatun_sample.screenshot_rgb(view, os.path.join(scratch, "gatun-volume-filter.png"))
assert info(other, "GatunRenderSucceeded") == 1 and info(other, "GatunStreamingRequested") == 0
assert info(other, "GatunRenderedFromFile") == 0 and info(other, "GatunNumberOfEncodes") == 1
stats = gatun_sample.compare(gatun, from_filter)
print("Gatun Volume of the Tetrahedralize filter vs of the reader: " + gatun_sample.describe(stats))
assert max(stats["max"]) <= 1, "a non-Gatun source renders differently"
# Hidden, the Gatun Volume gives the reader's port back to the mesh: a surface of the reader
# in another view gets the whole grid.
view2 = simple.CreateView("RenderView")
surface = simple.Show(reader, view2)
surface.SetRepresentationType("Surface")
simple.Render(view2)
assert info(reader, "LastOutputWasStreamingOnly") == 0, "hidden, the reader still gives the stand-in"
cells = reader.GetClientSideObject().GetOutputDataObject(0).GetNumberOfCells()
assert cells == gatun_sample.EXPECTED_CELLS, "the surface's input has %d cells" % cells
print("all checks passed")
