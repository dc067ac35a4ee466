/**
 * @class   vtkGatunStreamingRayCaster
 * @brief   volume-renders tetrahedral meshes with Gatun's streaming ray caster, decoding the
 *          compressed mesh while it renders
 *
 * A vtkUnstructuredGridVolumeMapper whose every frame is drawn by the Gatun core engine
 * (gatun::renderStream): the tetrahedra are taken from a .gtn byte stream one at a time, in
 * decode order, and freed as soon as no ray needs them, so the uncompressed mesh never exists.
 *
 * Where the tetrahedra come from, in this order of precedence:
 * - SetFileName(path): streams straight from a .gtn file. No input and no vtkUnstructuredGrid
 *   at all; the file's bytes are read once and kept (compressed) until the file's name, size or
 *   modification time changes.
 * - An input connection whose producer is a vtkGatunReader: its FileName is used the same way,
 *   and the reader is only asked for its information, never to decode the mesh.
 * - An input that is a vtkGatunReader's streaming-only stand-in (vtkGatunReader::StreamingOnly
 *   or its STREAMING_ONLY() request: points, no cells, field data naming the file), however it
 *   got here (other filters, ParaView's data delivery): the file it names is streamed exactly
 *   as with SetFileName. The pipeline is updated first, so that the stand-in is current.
 * - Any other vtkUnstructuredGrid of tetrahedra as input (one without cells draws nothing): the mesh is encoded in memory with only the
 *   chosen scalar array (original order not kept, generic compressors not tried) and the bytes
 *   are kept until the input, the scalar choice or the selected array changes (the input's
 *   MTime), so later frames re-stream the compressed bytes instead of re-encoding.
 *
 * The scalar is chosen like every VTK volume mapper does (ScalarMode, ArrayAccessMode,
 * ArrayId / ArrayName; the active point scalars, else the active cell scalars by default),
 * point or cell data (constant over each tetrahedron), component 0. When streaming from a file, where no dataset exists, the
 * file's arrays stand in for the dataset's: "default" means the file's first point array, else
 * its first cell array (the file does not say which array was active), and an ArrayName or
 * ArrayId picks a point (or cell) array of the file.
 *
 * Optics are VTK's unstructured model: component 0 of the vtkVolumeProperty, its
 * vtkColorTransferFunction (or gray function) and scalar opacity vtkPiecewiseFunction taken as
 * piecewise linear through their nodes in RGB space, attenuation per world unit = opacity /
 * ScalarOpacityUnitDistance, emission = colour x attenuation. Functions that are not piecewise
 * linear in RGB (another colour space such as ParaView's default diverging map, midpoints or
 * sharpness away from 0.5 / 0) are sampled at 4096 points over their range and at their nodes,
 * then thinned to the fewest samples whose linear interpolant stays within 1/10 of an 8-bit
 * level of colour and 1/100 of opacity of all of them (51 for Cool to Warm): the exact
 * integrator splits a piece at every node it crosses, so dense nodes cost time. Integrator: Exact (default: the closed-form integral
 * of each piece, split at every node) or Sampled (unit-distance sampling at SampleDistance).
 *
 * Opaque geometry drawn before the volume is respected: when UseDepthBuffer is on (default) and
 * the renderer has drawn props, the z-buffer is read, every pixel's depth is turned into a
 * distance along that pixel's ray and the rays stop there. The engine's premultiplied image is
 * rounded to 8 bits and drawn 1:1 over the renderer's pixels (nearest-texel texture over the
 * exact viewport, no stretching or filtering), blended with (GL_ONE, GL_ONE_MINUS_SRC_ALPHA).
 *
 * The volume's matrix may be any similarity transform (rotation, translation, uniform scale).
 * The camera's WindowCenter is taken (VTK and ParaView render images larger than the window
 * in tiles that way); its ViewShear and off-axis projection are not supported (a warning is
 * given and they are ignored). BlendMode must be composite.
 *
 * Events: VolumeMapperRenderStartEvent, VolumeMapperRenderProgressEvent (call data: a double,
 * the fraction of tetrahedra decoded), VolumeMapperRenderEndEvent. The render stops early when
 * the render window's CheckAbortStatus() says so.
 *
 * After each render the engine's counters are available (tetrahedra decoded / touched /
 * skipped, peaks of live tetrahedra, faces, rays and bytes, time to the first finished ray,
 * total time, rays dropped).
 *
 * Needs an OpenGL render window (VTK::RenderingOpenGL2).
 *
 * @sa vtkGatunReader vtkGatunWriter vtkUnstructuredGridVolumeRayCastMapper
 */

#ifndef vtkGatunStreamingRayCaster_h
#define vtkGatunStreamingRayCaster_h

#include "vtkGatunModule.h" // for export macro
#include "vtkUnstructuredGridVolumeMapper.h"

#include <string> // for std::string

class vtkOpenGLRenderWindow;
class vtkRenderer;
class vtkVolume;
class vtkVolumeProperty;
class vtkWindow;
struct vtkGatunStreamingRayCasterFrame;
namespace gatun
{
struct FileRenderCounters;
struct TransferFunction;
}

class VTKGATUN_EXPORT vtkGatunStreamingRayCaster : public vtkUnstructuredGridVolumeMapper
{
public:
  static vtkGatunStreamingRayCaster* New();
  vtkTypeMacro(vtkGatunStreamingRayCaster, vtkUnstructuredGridVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * A .gtn file to stream from instead of the input (nullptr or "" to use the input).
   */
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  enum IntegratorType
  {
    EXACT = 0,
    SAMPLED = 1
  };

  ///@{
  /**
   * How each piece of a ray is integrated: EXACT (default) or SAMPLED.
   */
  vtkSetClampMacro(Integrator, int, EXACT, SAMPLED);
  vtkGetMacro(Integrator, int);
  void SetIntegratorToExact() { this->SetIntegrator(EXACT); }
  void SetIntegratorToSampled() { this->SetIntegrator(SAMPLED); }
  ///@}

  ///@{
  /**
   * Distance between samples for the SAMPLED integrator, in world units (0, the default:
   * a quarter of the scalar opacity unit distance).
   */
  vtkSetClampMacro(SampleDistance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(SampleDistance, double);
  ///@}

  ///@{
  /**
   * Threads (default 2): the image is cast in that many bands of rows, each on its own
   * thread, all walking the same decoded tetrahedra; whichever band runs out of them decodes
   * the next batch. 1: decoding and casting on the rendering thread.
   */
  vtkSetClampMacro(NumberOfThreads, int, 1, 64);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /**
   * Most memory, in MiB, for the rays in flight (default 64; 0: no bound). The rays of the whole
   * image are set up before the first tetrahedron, 48 bytes per ray end; when they would need
   * more, the image is rendered in slabs of rows, one pass over the data each, so the memory
   * stops growing with the image size (at the price of decoding once per slab).
   */
  vtkSetClampMacro(MaximumRayMemory, double, 0.0, 1.0e9);
  vtkGetMacro(MaximumRayMemory, double);
  ///@}

  ///@{
  /**
   * Rays per pixel along each axis, as in vtkUnstructuredGridVolumeRayCastMapper: the image is
   * cast at 1/ImageSampleDistance of the viewport's size along x and y and drawn stretched over
   * the viewport (linear filtering). Default 1: one ray through every pixel centre.
   */
  vtkSetClampMacro(ImageSampleDistance, double, 1.0, 32.0);
  vtkGetMacro(ImageSampleDistance, double);
  vtkSetClampMacro(MinimumImageSampleDistance, double, 1.0, 32.0);
  vtkGetMacro(MinimumImageSampleDistance, double);
  vtkSetClampMacro(MaximumImageSampleDistance, double, 1.0, 32.0);
  vtkGetMacro(MaximumImageSampleDistance, double);
  ///@}

  ///@{
  /**
   * Adapt the image sample distance to the time the renderer allocates to the volume
   * (vtkProp::GetAllocatedRenderTime, from the render window's desired update rate), as VTK's
   * unstructured ray caster does: interactive renders (ParaView, vtkRenderWindowInteractor
   * while the mouse moves) cast fewer rays, still renders one per pixel (the distance is then
   * MinimumImageSampleDistance, default 1). Default on; off uses ImageSampleDistance.
   */
  vtkSetMacro(AutoAdjustSampleDistances, vtkTypeBool);
  vtkGetMacro(AutoAdjustSampleDistances, vtkTypeBool);
  vtkBooleanMacro(AutoAdjustSampleDistances, vtkTypeBool);
  ///@}

  ///@{
  /**
   * The image sample distance the last render used and the size of the image it cast.
   */
  vtkGetMacro(LastImageSampleDistance, double);
  vtkGetVector2Macro(LastImageSize, int);
  ///@}

  ///@{
  /**
   * Draw the last image again, without casting, when a render's inputs all equal the last
   * cast's: the compressed bytes (the same buffer, no input encoded and no file read since),
   * the arrays and scalar, the camera in the volume's coordinates, the image and viewport
   * sizes, the transfer functions as the engine takes them, the integrator and its settings and
   * the depth of opaque geometry, pixel by pixel. ParaView renders twice when a representation
   * is first shown, and again on events that change nothing the volume shows. The counters
   * then repeat the last cast's. Default on; off casts every render, as VTK's ray caster does
   * (the rendering benchmark's steady frames).
   */
  vtkSetMacro(ReuseImage, vtkTypeBool);
  vtkGetMacro(ReuseImage, vtkTypeBool);
  vtkBooleanMacro(ReuseImage, vtkTypeBool);
  /** How many renders drew the last image again, and whether the last one did. */
  vtkGetMacro(NumberOfImageReuses, int);
  vtkGetMacro(LastRenderReusedImage, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Stop the rays at opaque geometry already drawn (read from the z-buffer). Default on.
   */
  vtkSetMacro(UseDepthBuffer, vtkTypeBool);
  vtkGetMacro(UseDepthBuffer, vtkTypeBool);
  vtkBooleanMacro(UseDepthBuffer, vtkTypeBool);
  ///@}

  /**
   * Render the volume (called by vtkVolume).
   */
  void Render(vtkRenderer* ren, vtkVolume* vol) override;

  ///@{
  /**
   * When streaming from a file (FileName, or a vtkGatunReader as producer) the pipeline is not
   * updated: vtkVolume updates its mapper before every render, which would make the reader
   * decode the whole mesh. Otherwise as usual.
   */
  using Superclass::Update;
  void Update() override;
  void Update(int port) override;
  ///@}

  /**
   * The input, or, when streaming from FileName without an input, an empty placeholder (a
   * vtkVolume does not render a mapper without input data).
   */
  vtkDataObject* GetDataObjectInput() override;

  ///@{
  /**
   * Bounds of what is rendered: from the file's header when streaming from a file (without
   * decoding anything), else those of the input.
   */
  double* GetBounds() VTK_SIZEHINT(6) override;
  void GetBounds(double bounds[6]) override { this->Superclass::GetBounds(bounds); }
  ///@}

  ///@{
  /**
   * What the last render did (zeros before the first). Tetrahedra "touched" had a ray walked
   * through them, "skipped" none (touched + skipped = decoded); "freed at once" are the skipped
   * ones that cost only their classification (unreachable, or transparent), "forced" were
   * processed at the end without being ready, "transparent" have zero opacity over their scalar
   * range (never kept: rays end on their faces, and RaysSpawned new ones start past them); the
   * peaks are of tetrahedra, faces and ray ends alive at once and of the engine's bytes (with
   * several threads: what all bands held at once, a tetrahedron in two bands counted twice,
   * sampled every 1024 tetrahedra and at least any band's own exact peak); FirstPartialSeconds is the time until the first ray was finished,
   * TotalSeconds the engine's whole time; RaysDropped must be 0.
   */
  vtkGetMacro(TetsDecoded, vtkTypeUInt64);
  vtkGetMacro(TetsTouched, vtkTypeUInt64);
  vtkGetMacro(TetsSkipped, vtkTypeUInt64);
  vtkGetMacro(TetsFreedAtOnce, vtkTypeUInt64);
  vtkGetMacro(TetsForced, vtkTypeUInt64);
  vtkGetMacro(TetsTransparent, vtkTypeUInt64);
  vtkGetMacro(PeakLiveTets, vtkTypeUInt64);
  vtkGetMacro(PeakLiveFaces, vtkTypeUInt64);
  vtkGetMacro(PeakRaysInFlight, vtkTypeUInt64);
  vtkGetMacro(PeakBytes, vtkTypeUInt64);
  vtkGetMacro(RaysDropped, vtkTypeUInt64);
  vtkGetMacro(RaysSpawned, vtkTypeUInt64);
  vtkGetMacro(FirstPartialSeconds, double);
  vtkGetMacro(TotalSeconds, double);
  ///@}

  ///@{
  /**
   * Multi-piece files (vtkGatunWriter::NumberOfPieces): the pieces of the last render (all of
   * the file's, or this process's share when the input is a stand-in of a parallel
   * vtkGatunReader), how many were rendered and how many were skipped without being decoded
   * because their bounding box lies outside the view frustum. 1, 1, 0 for a one-piece file.
   */
  vtkGetMacro(PiecesInFrame, vtkTypeUInt64);
  vtkGetMacro(PiecesRendered, vtkTypeUInt64);
  vtkGetMacro(PiecesCulled, vtkTypeUInt64);
  ///@}

  ///@{
  /**
   * Bookkeeping of the caches: how many times an input grid was encoded, how many times a
   * file was read, how many times the volume property's transfer functions were converted for
   * the engine (again only when one of them changed), the size of the compressed bytes
   * rendered last, and whether the last render streamed from a file (1) or from an encoded
   * input (0).
   */
  vtkGetMacro(NumberOfEncodes, int);
  vtkGetMacro(NumberOfTransferFunctionConversions, int);
  vtkGetMacro(NumberOfFileReads, int);
  vtkGetMacro(CompressedBytes, vtkTypeUInt64);
  vtkGetMacro(LastRenderFromFile, vtkTypeBool);
  ///@}

  /**
   * The range of the scalar Render() would use (component 0), without rendering: from the
   * input's array, or, when streaming from a file, by streaming that one array once (no mesh is
   * built). Returns 1 on success, 0 (with an error) otherwise. Handy for transfer functions.
   */
  int ComputeScalarRange(double range[2]);

  /**
   * True when the last Render() drew an image (false after any error).
   */
  vtkGetMacro(LastRenderSucceeded, vtkTypeBool);

protected:
  vtkGatunStreamingRayCaster();
  ~vtkGatunStreamingRayCaster() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;

  char* FileName = nullptr;
  int Integrator = EXACT;
  double SampleDistance = 0.0;
  int NumberOfThreads = 2;
  double MaximumRayMemory = 64.0;
  vtkTypeBool UseDepthBuffer = 1;
  double ImageSampleDistance = 1.0;
  double MinimumImageSampleDistance = 1.0;
  double MaximumImageSampleDistance = 10.0;
  vtkTypeBool AutoAdjustSampleDistances = 1;
  vtkTypeBool ReuseImage = 1;
  int NumberOfImageReuses = 0;
  vtkTypeBool LastRenderReusedImage = 0;
  double LastImageSampleDistance = 1.0;
  int LastImageSize[2] = { 0, 0 };

  vtkTypeUInt64 TetsDecoded = 0;
  vtkTypeUInt64 TetsTouched = 0;
  vtkTypeUInt64 TetsSkipped = 0;
  vtkTypeUInt64 TetsFreedAtOnce = 0;
  vtkTypeUInt64 TetsForced = 0;
  vtkTypeUInt64 TetsTransparent = 0;
  vtkTypeUInt64 PeakLiveTets = 0;
  vtkTypeUInt64 PeakLiveFaces = 0;
  vtkTypeUInt64 PeakRaysInFlight = 0;
  vtkTypeUInt64 PeakBytes = 0;
  vtkTypeUInt64 RaysDropped = 0;
  vtkTypeUInt64 RaysSpawned = 0;
  double FirstPartialSeconds = 0.0;
  double TotalSeconds = 0.0;
  vtkTypeUInt64 PiecesInFrame = 0;
  vtkTypeUInt64 PiecesRendered = 0;
  vtkTypeUInt64 PiecesCulled = 0;

  int NumberOfEncodes = 0;
  int NumberOfFileReads = 0;
  int NumberOfTransferFunctionConversions = 0;
  vtkTypeUInt64 CompressedBytes = 0;
  vtkTypeBool LastRenderFromFile = 0;
  vtkTypeBool LastRenderSucceeded = 0;

private:
  vtkGatunStreamingRayCaster(const vtkGatunStreamingRayCaster&) = delete;
  void operator=(const vtkGatunStreamingRayCaster&) = delete;

  void RenderInternal(vtkRenderer* ren, vtkVolume* vol, vtkOpenGLRenderWindow* window);
  bool PrepareFrame(vtkGatunStreamingRayCasterFrame& frame);
  bool PrepareFromFile(const std::string& path, vtkGatunStreamingRayCasterFrame& frame);
  bool PrepareFromInput(vtkGatunStreamingRayCasterFrame& frame);
  double ChooseImageSampleDistance(vtkVolume* vol) const;
  void SetCounters(const gatun::FileRenderCounters& counters);
  gatun::TransferFunction TransferFunctionOf(vtkVolumeProperty* property);
  void DrawImage(vtkOpenGLRenderWindow* window, const float* rgba, int width, int height,
    int x0, int y0, int viewportWidth, int viewportHeight);

  class vtkInternals;
  vtkInternals* Internals;
};

#endif
