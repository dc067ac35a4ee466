#include "vtkGatunStreamingRayCaster.h"

#include "vtkGatunMeshAdapter.h"
#include "vtkGatunReader.h"

#include "vtkAlgorithmOutput.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkCellTypes.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDiscretizableColorTransferFunction.h"
#include "vtkFieldData.h"
#include "vtkTypeUInt32Array.h"
#include "vtkInformation.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkTextureObject.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include "gatun/Gatun.h"
#include "gatun/Render.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <new>
#include <sstream>
#include <string>
#include <vector>

namespace
{
// Functions that are not piecewise linear in RGB are sampled at this many points (and at their
// nodes), then thinned to the fewest samples whose linear interpolant stays within a tolerance
// of all of them: a tenth of an 8-bit level of colour, a hundredth of opacity, whose error the
// attenuation compounds along a ray (the "colormaps" check renders both against 8192 nodes).
constexpr int kTransferSamples = 4096;
constexpr double kColorTolerance = 0.1 / 255;
constexpr double kOpacityTolerance = 0.01 / 255;
// Discretized colour maps with at least this many table values are taken as continuous.
constexpr vtkIdType kContinuousTableValues = 256;

void Normalize(double v[3])
{
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (n > 0)
  {
    v[0] /= n;
    v[1] /= n;
    v[2] /= n;
  }
}

// Make the engine's function clamp to zero outside [first, last] node, as VTK does with
// clamping off: zero-valued nodes just outside the range.
template <typename Y>
void AddUnclampedEnds(std::vector<double>& xs, std::vector<Y>& ys, const Y& zero)
{
  if (xs.empty())
  {
    return;
  }
  const double width = std::max(std::abs(xs.back() - xs.front()), std::abs(xs.back()));
  const double eps = std::max(width, 1.0) * 1e-9;
  xs.insert(xs.begin(), xs.front() - eps);
  ys.insert(ys.begin(), zero);
  xs.push_back(xs.back() + eps);
  ys.push_back(zero);
}


// The values of one sample of a transfer function (opacity, or RGB) as a flat row.
inline const double* ValuesOf(const double& v)
{
  return &v;
}
inline const double* ValuesOf(const std::array<double, 3>& v)
{
  return v.data();
}
inline int ChannelsOf(const double&)
{
  return 1;
}
inline int ChannelsOf(const std::array<double, 3>&)
{
  return 3;
}

// A transfer function that is not piecewise linear in RGB between its nodes (HSV/Lab/diverging
// colour space, midpoints, sharpness, range colours) is re-sampled instead: densely, then thinned
// (gatun::thinSamples). Dense nodes cost the exact integrator a split of every ray piece at each
// node it crosses: ParaView's default map (Cool to Warm, diverging) at 1024 uniform nodes made
// its renders 3-4 times slower (with the discretization below).
template <typename Y, typename Eval>
void Resample(double lo, double hi, double tolerance, std::vector<double>& xs, std::vector<Y>& ys, Eval&& eval)
{
  std::vector<double> dense;
  for (int i = 0; i < kTransferSamples; ++i)
  {
    dense.push_back(lo + (hi - lo) * i / (kTransferSamples - 1));
  }
  dense.insert(dense.end(), xs.begin(), xs.end()); // the nodes themselves: kinks lie there
  std::sort(dense.begin(), dense.end());
  dense.erase(std::unique(dense.begin(), dense.end()), dense.end());
  std::vector<Y> values;
  std::vector<double> flat;
  for (double x : dense)
  {
    values.push_back(eval(x));
    const double* v = ValuesOf(values.back());
    flat.insert(flat.end(), v, v + ChannelsOf(values.back()));
  }
  const int channels = values.empty() ? 1 : ChannelsOf(values.front());
  xs.clear();
  ys.clear();
  for (size_t k : gatun::thinSamples(dense, flat, channels, tolerance))
  {
    xs.push_back(dense[k]);
    ys.push_back(values[k]);
  }
}

void OpacityFromVTK(vtkPiecewiseFunction* f, std::vector<double>& xs, std::vector<double>& ys)
{
  xs.clear();
  ys.clear();
  if (!f || f->GetSize() == 0)
  {
    return;
  }
  bool linear = true;
  for (int i = 0; i < f->GetSize(); ++i)
  {
    double node[4];
    f->GetNodeValue(i, node);
    linear = linear && node[2] == 0.5 && node[3] == 0.0;
    if (!xs.empty() && !(node[0] > xs.back()))
    {
      continue; // keep x strictly increasing
    }
    xs.push_back(node[0]);
    ys.push_back(node[1]);
  }
  if (!linear)
  {
    Resample(xs.front(), xs.back(), kOpacityTolerance, xs, ys, [f](double x) { return f->GetValue(x); });
  }
  if (!f->GetClamping())
  {
    AddUnclampedEnds(xs, ys, 0.0);
  }
}

void ColorFromVTK(vtkColorTransferFunction* f, std::vector<double>& xs,
  std::vector<std::array<double, 3>>& ys)
{
  xs.clear();
  ys.clear();
  if (!f || f->GetSize() == 0)
  {
    return;
  }
  // ParaView's colour maps are vtkDiscretizableColorTransferFunctions discretized to 256 table
  // values: steps of about a level on its default map, which as nodes would split every ray
  // piece at up to 512 places. From kContinuousTableValues values on, the volume gets the
  // continuous function the table samples; a coarser table (banding someone asked for) is
  // kept as its steps.
  auto* discretizable = vtkDiscretizableColorTransferFunction::SafeDownCast(f);
  const bool discretized = discretizable && discretizable->GetDiscretize();
  const bool steps = discretized && discretizable->GetNumberOfValues() < kContinuousTableValues;
  vtkSmartPointer<vtkColorTransferFunction> continuous; // made only when needed: every render
  vtkColorTransferFunction* eval = f;
  if (steps)
  {
    discretizable->Build(); // its table, which GetColor reads, up to date (a no-op if it is)
  }
  else if (discretized)
  {
    continuous = vtkSmartPointer<vtkColorTransferFunction>::New();
    continuous->DeepCopy(f); // a plain vtkColorTransferFunction: the same nodes, no table
    eval = continuous;
  }
  bool linear = !steps && f->GetColorSpace() == VTK_CTF_RGB && !f->GetUseAboveRangeColor() &&
    !f->GetUseBelowRangeColor();
  for (int i = 0; i < f->GetSize(); ++i)
  {
    double node[6];
    f->GetNodeValue(i, node);
    linear = linear && node[4] == 0.5 && node[5] == 0.0;
    if (!xs.empty() && !(node[0] > xs.back()))
    {
      continue;
    }
    xs.push_back(node[0]);
    ys.push_back({ node[1], node[2], node[3] });
  }
  if (!linear)
  {
    Resample(xs.front(), xs.back(), kColorTolerance, xs, ys, [eval](double x) {
      double rgb[3];
      eval->GetColor(x, rgb);
      return std::array<double, 3>{ rgb[0], rgb[1], rgb[2] };
    });
  }
  if (!f->GetClamping())
  {
    AddUnclampedEnds(xs, ys, std::array<double, 3>{ 0, 0, 0 });
  }
}

void GrayFromVTK(vtkPiecewiseFunction* f, std::vector<double>& xs,
  std::vector<std::array<double, 3>>& ys)
{
  std::vector<double> gray;
  OpacityFromVTK(f, xs, gray);
  ys.clear();
  for (double g : gray)
  {
    ys.push_back({ g, g, g });
  }
}

std::string CellTypeName(int type)
{
  const char* name = vtkCellTypes::GetClassNameFromTypeId(type);
  std::ostringstream s;
  s << (name && *name ? name : "unknown cell type") << " (VTK cell type " << type << ")";
  return s.str();
}

// A similarity transform x -> s R x + t: its inverse and the scale s. False for anything else.
bool InvertSimilarity(vtkMatrix4x4* m, double inverse[16], double& scale)
{
  double a[16];
  vtkMatrix4x4::DeepCopy(a, m);
  if (a[12] != 0 || a[13] != 0 || a[14] != 0 || a[15] != 1)
  {
    return false;
  }
  double lin[3][3];
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      lin[i][j] = a[4 * i + j];
    }
  }
  const double det = vtkMath::Determinant3x3(lin);
  if (!(det > 0))
  {
    return false;
  }
  scale = std::cbrt(det);
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      double d = 0;
      for (int k = 0; k < 3; ++k)
      {
        d += lin[k][i] * lin[k][j];
      }
      if (std::abs(d / (scale * scale) - (i == j ? 1.0 : 0.0)) > 1e-6)
      {
        return false;
      }
    }
  }
  vtkMatrix4x4::Invert(a, inverse);
  return true;
}

void TransformPoint(const double m[16], const double in[3], double out[3])
{
  double p[3];
  for (int i = 0; i < 3; ++i)
  {
    p[i] = m[4 * i] * in[0] + m[4 * i + 1] * in[1] + m[4 * i + 2] * in[2] + m[4 * i + 3];
  }
  out[0] = p[0];
  out[1] = p[1];
  out[2] = p[2];
}

void TransformVector(const double m[16], const double in[3], double out[3])
{
  double p[3];
  for (int i = 0; i < 3; ++i)
  {
    p[i] = m[4 * i] * in[0] + m[4 * i + 1] * in[1] + m[4 * i + 2] * in[2];
  }
  out[0] = p[0];
  out[1] = p[1];
  out[2] = p[2];
}

// Name, size and modification time: a file that changes gets read again.
bool FileKeyOf(const std::string& path, std::string& key, std::string& problem)
{
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
  {
    problem = "no such file";
    return false;
  }
  if (!std::filesystem::is_regular_file(path, ec))
  {
    problem = "not a regular file";
    return false;
  }
  const auto size = std::filesystem::file_size(path, ec);
  const auto time = std::filesystem::last_write_time(path, ec);
  if (ec)
  {
    problem = ec.message();
    return false;
  }
  std::ostringstream s;
  s << path << '\n' << size << '\n' << time.time_since_epoch().count();
  key = s.str();
  return true;
}
} // namespace

//------------------------------------------------------------------------------
class vtkGatunStreamingRayCaster::vtkInternals
{
public:
  // Streaming from a file: its bytes, header and state.
  std::string FileKey;
  std::vector<uint8_t> FileBytes;
  gatun::FileInfo FileInfo;
  std::string FileProblem; // "" when FileBytes/FileInfo are valid for FileKey
  // The sections of FileBytes that every frame's stream would decompress whole again (arrays
  // stored with zstd / lzma: a few bytes per point), kept from frame to frame; cleared whenever
  // FileBytes change. (An encoded input has none: it is range coded only.)
  gatun::SectionCache FileSections;

  // Encoded input: what it was made from.
  const void* EncodedInput = nullptr;
  vtkMTimeType EncodedInputTime = 0;
  const void* EncodedArray = nullptr;
  vtkMTimeType EncodedArrayTime = 0;
  int EncodedCellFlag = -1;
  std::vector<uint8_t> EncodedBytes;
  uint64_t EncodedTets = 0;

  // Drawing: the image as bytes (the buffer is reused from frame to frame).
  std::vector<unsigned char> Pixels;

  // The last image cast, what it was cast from, and what the cast reported and took.
  std::string LastKey; // "" when there is no image to reuse
  gatun::Image LastImage;
  gatun::FileRenderCounters LastCounters;
  double LastCastSeconds = 0.0;
  bool Reused = false; // the current render drew LastImage again

  bool WarnedCamera = false;

  // The transfer functions of the last render as the engine takes them, and what they were
  // made from. A map that is not linear in RGB is re-sampled and thinned, which takes up to
  // ~20 ms (a nearly linear Lab map: one long chord checked at every sample); interactive
  // renders with the same maps skip that. MTimes only grow, so a new object at an old address
  // never matches.
  struct TransferKey
  {
    const void* Color = nullptr;
    const void* Opacity = nullptr;
    vtkMTimeType ColorTime = 0;
    vtkMTimeType OpacityTime = 0;
    int Channels = 0;
    bool operator==(const TransferKey& o) const
    {
      return this->Color == o.Color && this->Opacity == o.Opacity &&
        this->ColorTime == o.ColorTime && this->OpacityTime == o.OpacityTime &&
        this->Channels == o.Channels;
    }
  };
  TransferKey LastTransferKey;
  gatun::TransferFunction LastTransfer; // all but unitDistance
  bool HaveTransfer = false;

  // What GetDataObjectInput() returns when streaming from FileName without an input.
  vtkNew<vtkUnstructuredGrid> Placeholder;

  // Load (or keep) the file's bytes. False with `problem` when it cannot be streamed.
  bool LoadFile(const std::string& path, int& reads, std::string& problem)
  {
    std::string key;
    if (!FileKeyOf(path, key, problem))
    {
      this->FileKey.clear();
      this->FileSections.clear();
      this->FileBytes.clear();
      return false;
    }
    if (key == this->FileKey)
    {
      problem = this->FileProblem;
      return problem.empty();
    }
    this->FileKey = key;
    this->FileSections.clear();
    this->FileBytes.clear();
    this->FileBytes.shrink_to_fit();
    this->FileInfo = gatun::FileInfo();
    ++reads;
    gatun::Status status = gatun::readFile(path, this->FileBytes);
    if (status)
    {
      status = gatun::readInfo(this->FileBytes.data(), this->FileBytes.size(), this->FileInfo);
    }
    this->FileProblem = status ? std::string() : status.message();
    if (!status)
    {
      this->FileBytes.clear();
      this->FileBytes.shrink_to_fit();
    }
    problem = this->FileProblem;
    return problem.empty();
  }
};

//------------------------------------------------------------------------------
vtkStandardNewMacro(vtkGatunStreamingRayCaster);

vtkGatunStreamingRayCaster::vtkGatunStreamingRayCaster()
  : Internals(new vtkInternals)
{
}

vtkGatunStreamingRayCaster::~vtkGatunStreamingRayCaster()
{
  this->SetFileName(nullptr);
  delete this->Internals;
}

int vtkGatunStreamingRayCaster::FillInputPortInformation(int port, vtkInformation* info)
{
  const int ok = this->Superclass::FillInputPortInformation(port, info);
  // Streaming from FileName needs no input at all.
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return ok;
}

//------------------------------------------------------------------------------
// The file to stream from without looking at the input data: FileName, else the FileName of a
// vtkGatunReader feeding the input (neither needs the pipeline to run).
static std::string StreamFileName(vtkGatunStreamingRayCaster* self, const char* fileName)
{
  if (fileName && *fileName)
  {
    return fileName;
  }
  if (self->GetNumberOfInputConnections(0) > 0)
  {
    vtkAlgorithmOutput* connection = self->GetInputConnection(0, 0);
    auto* reader =
      vtkGatunReader::SafeDownCast(connection ? connection->GetProducer() : nullptr);
    if (reader && reader->GetFileName() && *reader->GetFileName())
    {
      return reader->GetFileName();
    }
  }
  return std::string();
}

// The file named by a streaming-only stand-in (vtkGatunReader::StreamingOnly) as input, after
// the pipeline has run: that input reached us through other filters or ParaView's delivery.
static std::string StandInFileName(vtkGatunStreamingRayCaster* self)
{
  const char* name = self->GetNumberOfInputConnections(0) > 0
    ? vtkGatunReader::GetStreamFileName(self->GetInputDataObject(0, 0))
    : nullptr;
  return name ? std::string(name) : std::string();
}

void vtkGatunStreamingRayCaster::Update()
{
  if (StreamFileName(this, this->FileName).empty())
  {
    this->Superclass::Update();
  }
}

void vtkGatunStreamingRayCaster::Update(int port)
{
  if (StreamFileName(this, this->FileName).empty())
  {
    this->Superclass::Update(port);
  }
}

vtkDataObject* vtkGatunStreamingRayCaster::GetDataObjectInput()
{
  vtkDataObject* input = this->Superclass::GetDataObjectInput();
  if (!input && this->FileName && *this->FileName)
  {
    return this->Internals->Placeholder;
  }
  return input;
}

double* vtkGatunStreamingRayCaster::GetBounds()
{
  // From the file's header also for a stand-in input: a filter on the way (e.g. ParaView's
  // tetrahedra-only preprocessor) may have dropped its points.
  std::string path = StreamFileName(this, this->FileName);
  if (path.empty())
  {
    path = StandInFileName(this);
  }
  if (path.empty())
  {
    return this->Superclass::GetBounds();
  }
  std::string problem;
  if (this->Internals->LoadFile(path, this->NumberOfFileReads, problem))
  {
    std::copy(this->Internals->FileInfo.bounds, this->Internals->FileInfo.bounds + 6,
      this->Bounds);
  }
  else
  {
    vtkMath::UninitializeBounds(this->Bounds);
  }
  return this->Bounds;
}

//------------------------------------------------------------------------------
// Component 0's colour and opacity as the engine takes them (unit distance apart), converted
// again only when a function changed.
gatun::TransferFunction vtkGatunStreamingRayCaster::TransferFunctionOf(vtkVolumeProperty* property)
{
  vtkInternals& in = *this->Internals;
  const int channels = property->GetColorChannels(0);
  vtkObject* color = channels == 1
    ? static_cast<vtkObject*>(property->GetGrayTransferFunction(0))
    : static_cast<vtkObject*>(property->GetRGBTransferFunction(0));
  vtkPiecewiseFunction* opacity = property->GetScalarOpacity(0);
  auto keyNow = [&]() {
    return vtkInternals::TransferKey{ color, opacity, color ? color->GetMTime() : 0,
      opacity ? opacity->GetMTime() : 0, channels };
  };
  if (!in.HaveTransfer || !(keyNow() == in.LastTransferKey))
  {
    gatun::TransferFunction tf;
    if (channels == 1)
    {
      GrayFromVTK(property->GetGrayTransferFunction(0), tf.colorX, tf.colorRGB);
    }
    else
    {
      ColorFromVTK(property->GetRGBTransferFunction(0), tf.colorX, tf.colorRGB);
    }
    OpacityFromVTK(opacity, tf.opacityX, tf.opacity);
    in.LastTransfer = std::move(tf);
    in.LastTransferKey = keyNow(); // after: building a discretized map's table may touch it
    in.HaveTransfer = true;
    ++this->NumberOfTransferFunctionConversions;
  }
  return in.LastTransfer;
}

//------------------------------------------------------------------------------
void vtkGatunStreamingRayCaster::Render(vtkRenderer* ren, vtkVolume* vol)
{
  this->LastRenderSucceeded = 0;
  this->TetsDecoded = this->TetsTouched = this->TetsSkipped = this->TetsForced = 0;
  this->TetsTransparent = 0;
  this->TetsFreedAtOnce = 0;
  this->PeakLiveTets = this->PeakLiveFaces = this->PeakRaysInFlight = this->PeakBytes = 0;
  this->RaysDropped = 0;
  this->RaysSpawned = 0;
  this->FirstPartialSeconds = this->TotalSeconds = 0.0;
  this->PiecesInFrame = this->PiecesRendered = this->PiecesCulled = 0;
  this->LastRenderReusedImage = 0;
  this->Internals->Reused = false;
  if (!ren || !vol || !vol->GetProperty())
  {
    vtkErrorMacro("Render needs a renderer and a volume with a property.");
    return;
  }
  vtkOpenGLRenderWindow* window = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  if (!window)
  {
    vtkErrorMacro("vtkGatunStreamingRayCaster needs an OpenGL render window.");
    return;
  }
  if (this->BlendMode != vtkUnstructuredGridVolumeMapper::COMPOSITE_BLEND)
  {
    vtkErrorMacro("Only composite blending is supported (BlendMode " << this->BlendMode << ").");
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  try
  {
    this->RenderInternal(ren, vol, window);
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorMacro("Out of memory while rendering.");
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Rendering failed: " << e.what());
  }
  // What vtkVolume adds to its estimated render time (for LOD decisions), and what
  // AutoAdjustSampleDistances scales by: a reused image costs next to nothing, but the next
  // cast costs what the last one did.
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!this->Internals->Reused)
  {
    this->Internals->LastCastSeconds = seconds;
  }
  this->TimeToDraw = this->Internals->LastCastSeconds;
}

//------------------------------------------------------------------------------
// Everything that can fail before the engine runs, and the engine's inputs.
struct vtkGatunStreamingRayCasterFrame
{
  const uint8_t* Data = nullptr;
  size_t Size = 0;
  gatun::StreamOptions Stream;
  gatun::ScalarSelection Scalar;
  bool Empty = false;
  std::string Path; // the file streamed, "" for an encoded input
  std::vector<uint32_t> Pieces; // a parallel reader's share of a multi-piece file; empty: all
};

// The share of a multi-piece file a parallel vtkGatunReader's stand-in names. False when the
// stand-in names no share (one process, or a one-piece file): render every piece.
static bool StandInShare(vtkGatunStreamingRayCaster* self, std::vector<uint32_t>& pieces)
{
  vtkDataObject* input =
    self->GetNumberOfInputConnections(0) > 0 ? self->GetInputDataObject(0, 0) : nullptr;
  vtkFieldData* fields = input ? input->GetFieldData() : nullptr;
  auto* share = vtkTypeUInt32Array::SafeDownCast(
    fields ? fields->GetAbstractArray(vtkGatunReader::GetStreamPiecesArrayName()) : nullptr);
  pieces.clear();
  if (!share)
  {
    return false;
  }
  for (vtkIdType i = 0; i < share->GetNumberOfValues(); ++i)
  {
    pieces.push_back(share->GetValue(i));
  }
  return true;
}

bool vtkGatunStreamingRayCaster::PrepareFromFile(const std::string& path,
  vtkGatunStreamingRayCasterFrame& frame)
{
  vtkInternals& in = *this->Internals;
  std::string problem;
  if (!in.LoadFile(path, this->NumberOfFileReads, problem))
  {
    vtkErrorMacro("Cannot stream '" << path << "': " << problem);
    return false;
  }
  const gatun::FileInfo& info = in.FileInfo;
  const std::vector<gatun::ArrayInfo>* arrays = nullptr;
  size_t index = 0;
  bool cell = false;
  const char* what = "";
  auto byName = [&](const std::vector<gatun::ArrayInfo>& list) -> bool {
    for (size_t i = 0; i < list.size(); ++i)
    {
      if (this->ArrayName && list[i].name == this->ArrayName)
      {
        index = i;
        return true;
      }
    }
    return false;
  };
  switch (this->ScalarMode)
  {
    case VTK_SCALAR_MODE_DEFAULT:
      cell = info.pointArrays.empty() && !info.cellArrays.empty();
      arrays = cell ? &info.cellArrays : &info.pointArrays;
      what = "a point or cell array";
      break;
    case VTK_SCALAR_MODE_USE_POINT_DATA:
      arrays = &info.pointArrays;
      what = "a point array";
      break;
    case VTK_SCALAR_MODE_USE_CELL_DATA:
      arrays = &info.cellArrays;
      cell = true;
      what = "a cell array";
      break;
    case VTK_SCALAR_MODE_USE_POINT_FIELD_DATA:
    case VTK_SCALAR_MODE_USE_CELL_FIELD_DATA:
    {
      cell = this->ScalarMode == VTK_SCALAR_MODE_USE_CELL_FIELD_DATA;
      arrays = cell ? &info.cellArrays : &info.pointArrays;
      const bool found = this->ArrayAccessMode == VTK_GET_ARRAY_BY_ID
        ? (this->ArrayId >= 0 && static_cast<size_t>(this->ArrayId) < arrays->size() &&
            ((index = static_cast<size_t>(this->ArrayId)), true))
        : byName(*arrays);
      if (!found)
      {
        std::ostringstream which;
        if (this->ArrayAccessMode == VTK_GET_ARRAY_BY_ID)
        {
          which << "array number " << this->ArrayId;
        }
        else
        {
          which << "array '" << (this->ArrayName ? this->ArrayName : "") << "'";
        }
        vtkErrorMacro("'" << path << "' has no " << (cell ? "cell" : "point") << " "
                          << which.str() << ".");
        return false;
      }
      what = "";
      break;
    }
    default:
      vtkErrorMacro("Scalar mode " << this->GetScalarModeAsString()
                                   << " cannot be streamed from '" << path
                                   << "' (field data are not per point or cell).");
      return false;
  }
  if (arrays->empty())
  {
    vtkErrorMacro("'" << path << "' has no " << what << " to use as scalars.");
    return false;
  }
  const gatun::ArrayInfo& array = (*arrays)[index];
  if (array.name.empty())
  {
    vtkErrorMacro("'" << path << "': the scalar array has no name and cannot be selected for "
                         "streaming.");
    return false;
  }
  (cell ? frame.Stream.cellArrays : frame.Stream.pointArrays).push_back(array.name);
  frame.Scalar.cellData = cell;
  frame.Scalar.which = 0;
  frame.Scalar.component = 0;
  frame.Data = in.FileBytes.data();
  frame.Size = in.FileBytes.size();
  frame.Stream.sections = &in.FileSections;
  frame.Empty = info.tets == 0;
  frame.Path = path;
  this->CompressedBytes = in.FileBytes.size();
  this->LastRenderFromFile = 1;
  return true;
}

// FileName or a vtkGatunReader producer: stream its file without running the pipeline. Else run
// it; a streaming-only stand-in then names the file to stream, any other input is rendered.
bool vtkGatunStreamingRayCaster::PrepareFrame(vtkGatunStreamingRayCasterFrame& frame)
{
  std::string path = StreamFileName(this, this->FileName);
  if (!path.empty())
  {
    return this->PrepareFromFile(path, frame);
  }
  if (!this->GetInputAlgorithm())
  {
    vtkErrorMacro("No input and no FileName: nothing to render.");
    return false;
  }
  this->GetInputAlgorithm()->UpdateWholeExtent();
  path = StandInFileName(this);
  if (path.empty())
  {
    return this->PrepareFromInput(frame);
  }
  if (!this->PrepareFromFile(path, frame))
  {
    return false;
  }
  if (StandInShare(this, frame.Pieces))
  {
    frame.Empty = frame.Empty || frame.Pieces.empty(); // more processes than pieces
  }
  return true;
}

bool vtkGatunStreamingRayCaster::PrepareFromInput(vtkGatunStreamingRayCasterFrame& frame)
{
  vtkInternals& in = *this->Internals;
  vtkUnstructuredGridBase* base = this->GetInput();
  vtkUnstructuredGrid* grid = vtkUnstructuredGrid::SafeDownCast(base);
  if (!grid)
  {
    vtkErrorMacro("The input must be a vtkUnstructuredGrid of tetrahedra (got "
      << (base ? base->GetClassName() : "nothing") << ").");
    return false;
  }
  if (grid->GetNumberOfCells() == 0)
  {
    // Nothing to draw, and no scalars are needed for that: e.g. the empty pieces a parallel
    // ParaView server's other processes get from vtkGatunReader.
    frame.Empty = true;
    this->CompressedBytes = 0;
    this->LastRenderFromFile = 0;
    return true;
  }
  const long long bad = vtkGatunMeshAdapter::FirstNonTetrahedron(grid);
  if (bad >= 0)
  {
    vtkErrorMacro("Only tetrahedra can be rendered: cell "
      << bad << " is a " << CellTypeName(grid->GetCellType(static_cast<vtkIdType>(bad)))
      << ".");
    return false;
  }
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(grid, this->ScalarMode,
    this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!scalars)
  {
    vtkErrorMacro("The input has no scalars to render (scalar mode "
      << this->GetScalarModeAsString() << ").");
    return false;
  }
  if (cellFlag == 2)
  {
    vtkErrorMacro("Field-data scalars are not per point or cell and cannot be rendered.");
    return false;
  }
  const vtkIdType expected = cellFlag ? grid->GetNumberOfCells() : grid->GetNumberOfPoints();
  if (scalars->GetNumberOfTuples() != expected)
  {
    vtkErrorMacro("The scalar array '" << (scalars->GetName() ? scalars->GetName() : "")
      << "' has " << scalars->GetNumberOfTuples() << " tuples for " << expected
      << (cellFlag ? " cells." : " points."));
    return false;
  }
  frame.Empty = grid->GetNumberOfCells() == 0;
  const bool cached = in.EncodedInput == grid && in.EncodedInputTime == grid->GetMTime() &&
    in.EncodedArray == scalars && in.EncodedArrayTime == scalars->GetMTime() &&
    in.EncodedCellFlag == cellFlag && !in.EncodedBytes.empty();
  if (!cached && !frame.Empty)
  {
    in.EncodedBytes.clear();
    in.EncodedBytes.shrink_to_fit();
    in.EncodedInput = nullptr;
    // Only the geometry, the tetrahedra and component 0 of the scalars go into the stream.
    vtkNew<vtkUnstructuredGrid> bare;
    bare->SetPoints(grid->GetPoints());
    bare->SetCells(grid->GetCellTypesArray(), grid->GetCells());
    // A new array object (sharing the values when there is one component), so that naming it
    // leaves the caller's array alone.
    vtkSmartPointer<vtkDataArray> one = vtk::TakeSmartPointer(scalars->NewInstance());
    if (scalars->GetNumberOfComponents() == 1)
    {
      one->ShallowCopy(scalars);
    }
    else
    {
      one->SetNumberOfComponents(1);
      one->SetNumberOfTuples(scalars->GetNumberOfTuples());
      one->CopyComponent(0, scalars, 0);
    }
    one->SetName("scalar");
    (cellFlag ? static_cast<vtkFieldData*>(bare->GetCellData())
              : static_cast<vtkFieldData*>(bare->GetPointData()))
      ->AddArray(one);
    gatun::Mesh mesh;
    std::string problem;
    if (!vtkGatunMeshAdapter::ToMesh(bare, mesh, problem))
    {
      vtkErrorMacro("Cannot encode the input: " << problem);
      return false;
    }
    gatun::EncoderOptions options;
    options.keepOriginalOrder = false;
    options.tryGenericCompressors = false;
    const gatun::Status status = gatun::encode(mesh, options, in.EncodedBytes);
    ++this->NumberOfEncodes;
    if (!status)
    {
      in.EncodedBytes.clear();
      vtkErrorMacro("Cannot encode the input: " << status.message());
      return false;
    }
    in.EncodedInput = grid;
    in.EncodedInputTime = grid->GetMTime();
    in.EncodedArray = scalars;
    in.EncodedArrayTime = scalars->GetMTime();
    in.EncodedCellFlag = cellFlag;
    in.EncodedTets = mesh.tetCount();
  }
  (cellFlag ? frame.Stream.cellArrays : frame.Stream.pointArrays).push_back("scalar");
  frame.Scalar.cellData = cellFlag != 0;
  frame.Scalar.which = 0;
  frame.Scalar.component = 0;
  frame.Data = in.EncodedBytes.data();
  frame.Size = in.EncodedBytes.size();
  this->CompressedBytes = in.EncodedBytes.size();
  this->LastRenderFromFile = 0;
  return true;
}

//------------------------------------------------------------------------------
// Everything a cast and its drawing depend on, flattened: two renders with equal keys draw the
// same image. The compressed bytes are named by their buffer and by how often the mapper
// encoded an input or read a file (either refills the buffer).
static std::string FrameKeyOf(const vtkGatunStreamingRayCasterFrame& frame, int encodes, int reads,
  const gatun::Camera& cam, const gatun::TransferFunction& tf, const gatun::RenderOptions& o,
  const int viewport[4])
{
  std::string key;
  auto put = [&key](const void* p, size_t n) { key.append(static_cast<const char*>(p), n); };
  auto putValue = [&put](const auto& v) { put(&v, sizeof(v)); };
  auto putVector = [&put, &putValue](const auto& v) {
    putValue(v.size());
    if (!v.empty())
    {
      put(v.data(), v.size() * sizeof(v[0]));
    }
  };
  putValue(frame.Data);
  putValue(frame.Size);
  putValue(encodes);
  putValue(reads);
  for (const auto* names : { &frame.Stream.pointArrays, &frame.Stream.cellArrays })
  {
    putValue(names->size());
    for (const std::string& name : *names)
    {
      putVector(name);
    }
  }
  putValue(frame.Stream.vertexOrder);
  putValue(frame.Scalar.cellData);
  putValue(frame.Scalar.which);
  putValue(frame.Scalar.component);
  putVector(frame.Pieces);
  put(cam.position, sizeof(cam.position));
  put(cam.focalPoint, sizeof(cam.focalPoint));
  put(cam.viewUp, sizeof(cam.viewUp));
  putValue(cam.parallel);
  putValue(cam.viewAngle);
  putValue(cam.parallelScale);
  putValue(cam.nearClip);
  putValue(cam.farClip);
  putValue(cam.width);
  putValue(cam.height);
  put(cam.windowCenter, sizeof(cam.windowCenter)); // (the tiles of a large image differ only there)
  putVector(tf.colorX);
  putVector(tf.colorRGB);
  putVector(tf.opacityX);
  putVector(tf.opacity);
  putValue(tf.unitDistance);
  putValue(o.integrator);
  putValue(o.sampleDistance);
  putValue(o.threads);
  putValue(o.maxWalkerBytes);
  putVector(o.depthLimit);
  put(viewport, 4 * sizeof(int));
  return key;
}

//------------------------------------------------------------------------------
void vtkGatunStreamingRayCaster::RenderInternal(
  vtkRenderer* ren, vtkVolume* vol, vtkOpenGLRenderWindow* window)
{
  vtkInternals& in = *this->Internals;

  // Where the tetrahedra come from.
  vtkGatunStreamingRayCasterFrame frame;
  if (!this->PrepareFrame(frame))
  {
    return;
  }

  // The camera, in the volume's own coordinates.
  int width = 0, height = 0, x0 = 0, y0 = 0;
  ren->GetTiledSizeAndOrigin(&width, &height, &x0, &y0);
  if (width <= 0 || height <= 0)
  {
    this->LastRenderSucceeded = 1;
    return;
  }
  vtkCamera* vcam = ren->GetActiveCamera();
  // (The window centre is taken: VTK renders images larger than the window in tiles that way.)
  if (!in.WarnedCamera &&
    (vcam->GetViewShear()[0] != 0 || vcam->GetViewShear()[1] != 0 ||
      vcam->GetUseOffAxisProjection()))
  {
    in.WarnedCamera = true;
    vtkWarningMacro("The camera's view shear and off-axis projection are not supported and are "
                    "ignored.");
  }
  // Fewer rays than pixels when asked (or when the renderer allows little time): the engine casts
  // a smaller image over the same view, drawn stretched over the viewport.
  const double sampleDistance = this->ChooseImageSampleDistance(vol);
  const int castWidth = std::max(1, static_cast<int>(std::lround(width / sampleDistance)));
  const int castHeight = std::max(1, static_cast<int>(std::lround(height / sampleDistance)));
  this->LastImageSampleDistance = sampleDistance;
  this->LastImageSize[0] = castWidth;
  this->LastImageSize[1] = castHeight;
  gatun::Camera cam;
  cam.width = castWidth;
  cam.height = castHeight;
  vcam->GetPosition(cam.position);
  vcam->GetFocalPoint(cam.focalPoint);
  vcam->GetViewUp(cam.viewUp);
  cam.parallel = vcam->GetParallelProjection() != 0;
  cam.parallelScale = vcam->GetParallelScale();
  cam.windowCenter[0] = vcam->GetWindowCenter()[0];
  cam.windowCenter[1] = vcam->GetWindowCenter()[1];
  const double aspect = double(width) / double(height);
  cam.viewAngle = vcam->GetViewAngle();
  if (vcam->GetUseHorizontalViewAngle())
  {
    const double half = vtkMath::RadiansFromDegrees(0.5 * cam.viewAngle);
    cam.viewAngle = vtkMath::DegreesFromRadians(2.0 * std::atan(std::tan(half) / aspect));
  }
  double range[2];
  vcam->GetClippingRange(range);
  cam.nearClip = range[0];
  cam.farClip = range[1];

  double toData[16];
  double scale = 1.0;
  vtkMatrix4x4::Identity(toData);
  vtkMatrix4x4* matrix = vol->GetMatrix();
  if (matrix && !matrix->IsIdentity())
  {
    if (!InvertSimilarity(matrix, toData, scale))
    {
      vtkErrorMacro("The volume's matrix must be a rotation, translation and uniform scaling.");
      return;
    }
    TransformPoint(toData, cam.position, cam.position);
    TransformPoint(toData, cam.focalPoint, cam.focalPoint);
    TransformVector(toData, cam.viewUp, cam.viewUp);
    Normalize(cam.viewUp);
    cam.nearClip /= scale;
    cam.farClip /= scale;
    cam.parallelScale /= scale;
  }

  // Transfer functions of component 0.
  vtkVolumeProperty* property = vol->GetProperty();
  gatun::TransferFunction tf = this->TransferFunctionOf(property);
  tf.unitDistance = property->GetScalarOpacityUnitDistance(0) / scale;
  if (!(tf.unitDistance > 0))
  {
    vtkErrorMacro("The scalar opacity unit distance must be positive.");
    return;
  }

  gatun::RenderOptions options;
  options.integrator =
    this->Integrator == SAMPLED ? gatun::Integrator::Sampled : gatun::Integrator::Exact;
  options.sampleDistance = this->SampleDistance / scale;
  options.threads = this->NumberOfThreads;
  options.maxWalkerBytes = static_cast<uint64_t>(this->MaximumRayMemory * 1048576.0);

  // Opaque geometry already drawn: each pixel's depth as a distance along its ray.
  if (this->UseDepthBuffer && ren->GetNumberOfPropsRendered() > 0)
  {
    std::vector<float> z(size_t(width) * size_t(height), 1.0f);
    if (window->GetZbufferData(x0, y0, x0 + width - 1, y0 + height - 1, z.data()) == VTK_OK)
    {
      double toWorld[16];
      vtkMatrix4x4::Invert(
        *vcam->GetCompositeProjectionTransformMatrix(ren->GetTiledAspectRatio(), -1, 1)
           ->Element,
        toWorld);
      options.depthLimit.assign(size_t(castWidth) * size_t(castHeight), FLT_MAX);
      const gatun::PixelRays rays(cam); // the camera's frame once, not once per covered pixel
      bool any = false;
      for (int j = 0; j < castHeight; ++j)
      {
        for (int i = 0; i < castWidth; ++i)
        {
          // The z-buffer pixel under this ray's pixel centre (the same pixel when 1:1).
          const int zi = std::min(width - 1, static_cast<int>((i + 0.5) * width / castWidth));
          const int zj = std::min(height - 1, static_cast<int>((j + 0.5) * height / castHeight));
          const float zp = z[size_t(zj) * size_t(width) + size_t(zi)];
          if (!(zp < 1.0f))
          {
            continue; // nothing drawn there
          }
          const double ndc[4] = { 2.0 * (i + 0.5) / castWidth - 1.0,
            2.0 * (j + 0.5) / castHeight - 1.0, 2.0 * zp - 1.0, 1.0 };
          double world[4];
          vtkMatrix4x4::MultiplyPoint(toWorld, ndc, world);
          if (world[3] == 0)
          {
            continue;
          }
          double point[3] = { world[0] / world[3], world[1] / world[3], world[2] / world[3] };
          TransformPoint(toData, point, point);
          const gatun::Ray ray = rays(i, j);
          const double t = (point[0] - ray.origin[0]) * ray.direction[0] +
            (point[1] - ray.origin[1]) * ray.direction[1] +
            (point[2] - ray.origin[2]) * ray.direction[2];
          options.depthLimit[size_t(j) * size_t(castWidth) + size_t(i)] =
            static_cast<float>(std::max(0.0, t));
          any = true;
        }
      }
      if (!any)
      {
        options.depthLimit.clear();
      }
    }
  }

  // The same inputs as the last image's: draw it again instead of casting. ParaView renders
  // twice when a representation is first shown, and again on events that change nothing the
  // volume shows; VTK's own ray caster casts every time.
  const int viewport[4] = { x0, y0, width, height };
  std::string key = this->ReuseImage
    ? FrameKeyOf(frame, this->NumberOfEncodes, this->NumberOfFileReads, cam, tf, options, viewport)
    : std::string();
  if (this->ReuseImage && !frame.Empty && !in.LastKey.empty() && key == in.LastKey)
  {
    this->DrawImage(window, in.LastImage.rgba.data(), castWidth, castHeight, x0, y0, width, height);
    this->SetCounters(in.LastCounters);
    ++this->NumberOfImageReuses;
    this->LastRenderReusedImage = 1;
    in.Reused = true;
    this->LastRenderSucceeded = 1;
    return;
  }
  in.LastKey.clear(); // a failed or aborted cast leaves nothing to reuse
  in.LastImage = gatun::Image();

  // Cast.
  bool aborted = false;
  vtkRenderWindow* renderWindow = ren->GetRenderWindow();
  options.progress = [this, renderWindow, &aborted](double fraction) {
    this->InvokeEvent(vtkCommand::VolumeMapperRenderProgressEvent, &fraction);
    if (renderWindow->CheckAbortStatus())
    {
      aborted = true;
      return false;
    }
    return true;
  };
  this->InvokeEvent(vtkCommand::VolumeMapperRenderStartEvent, nullptr);
  gatun::Image image;
  if (frame.Empty)
  {
    this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
    this->LastRenderSucceeded = 1;
    return;
  }
  double zero = 0.0;
  this->InvokeEvent(vtkCommand::VolumeMapperRenderProgressEvent, &zero);
  // Piece by piece for a multi-piece file, skipping the pieces outside the view.
  gatun::FileRenderOptions fileOptions;
  fileOptions.render = options;
  fileOptions.pieces = frame.Pieces;
  gatun::FileRenderCounters fileCounters;
  gatun::Status status = gatun::renderFile(frame.Data, frame.Size, frame.Stream, frame.Scalar,
    cam, tf, fileOptions, image, &fileCounters);
  this->SetCounters(fileCounters);
  if (!status)
  {
    this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
    const std::string what =
      frame.Path.empty() ? std::string("the input") : "'" + frame.Path + "'";
    vtkErrorMacro("Rendering " << what << " failed: " << status.message());
    return;
  }
  if (!aborted)
  {
    double one = 1.0;
    this->InvokeEvent(vtkCommand::VolumeMapperRenderProgressEvent, &one);
  }
  this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
  if (aborted)
  {
    return; // like VTK's mappers: an aborted frame is not shown
  }
  if (image.width != castWidth || image.height != castHeight ||
    image.rgba.size() != size_t(castWidth) * size_t(castHeight) * 4)
  {
    vtkErrorMacro("The engine returned a " << image.width << "x" << image.height
                                           << " image for a " << castWidth << "x" << castHeight
                                           << " cast.");
    return;
  }
  this->DrawImage(window, image.rgba.data(), castWidth, castHeight, x0, y0, width, height);
  this->LastRenderSucceeded = 1;
  if (this->ReuseImage)
  {
    in.LastKey = std::move(key);
    in.LastImage = std::move(image);
    in.LastCounters = fileCounters;
  }
}

//------------------------------------------------------------------------------
void vtkGatunStreamingRayCaster::SetCounters(const gatun::FileRenderCounters& c)
{
  const gatun::RenderCounters& t = c.total;
  this->PiecesInFrame = c.pieces;
  this->PiecesRendered = c.piecesRendered;
  this->PiecesCulled = c.piecesCulled;
  this->TetsDecoded = t.tetsDecoded;
  this->TetsTouched = t.tetsTouched;
  this->TetsSkipped = t.tetsSkipped;
  this->TetsFreedAtOnce = t.tetsFreedAtOnce;
  this->TetsForced = t.tetsForced;
  this->TetsTransparent = t.tetsTransparent;
  this->PeakLiveTets = t.peakLiveTets;
  this->PeakLiveFaces = t.peakLiveFaces;
  this->PeakRaysInFlight = t.peakRaysInFlight;
  this->PeakBytes = t.peakBytes;
  this->RaysDropped = t.raysDropped;
  this->RaysSpawned = t.raysSpawned;
  this->FirstPartialSeconds = t.firstPartialSeconds;
  this->TotalSeconds = t.totalSeconds;
}

//------------------------------------------------------------------------------
// The premultiplied image, rounded to 8 bits, over the viewport: texture coordinates 0..1 over
// a quad that covers the viewport. Cast 1:1 (a texture of exactly the viewport's size), nearest
// filtering, so every fragment centre samples its texel's centre; cast smaller (image sample
// distance > 1), linear filtering stretches it smoothly.
void vtkGatunStreamingRayCaster::DrawImage(vtkOpenGLRenderWindow* window, const float* rgba,
  int width, int height, int x0, int y0, int viewportWidth, int viewportHeight)
{
  vtkInternals& in = *this->Internals;
  const size_t n = size_t(width) * size_t(height) * 4;
  in.Pixels.resize(n);
  for (size_t k = 0; k < n; ++k)
  {
    in.Pixels[k] = gatun::toByte(rgba[k]);
  }
  // A texture of this frame only, released once drawn: one kept across frames can outlive what
  // it was made with, e.g. in ParaView's pvbatch, where the views share a context and deleting
  // one view releases resources this texture's quad still referred to (an OpenGL error and no
  // image on the next frame). Making it again costs a texture name and a four-vertex quad
  // (its shader program comes from the window's cache).
  vtkNew<vtkTextureObject> texture;
  texture->SetContext(window);
  const bool oneToOne = width == viewportWidth && height == viewportHeight;
  texture->SetMinificationFilter(oneToOne ? vtkTextureObject::Nearest : vtkTextureObject::Linear);
  texture->SetMagnificationFilter(oneToOne ? vtkTextureObject::Nearest : vtkTextureObject::Linear);
  texture->SetWrapS(vtkTextureObject::ClampToEdge);
  texture->SetWrapT(vtkTextureObject::ClampToEdge);
  if (!texture->Create2DFromRaw(static_cast<unsigned int>(width),
        static_cast<unsigned int>(height), 4, VTK_UNSIGNED_CHAR, in.Pixels.data()))
  {
    vtkErrorMacro("Cannot create a " << width << "x" << height << " texture for the image.");
    return;
  }
  vtkOpenGLState* state = window->GetState();
  vtkOpenGLState::ScopedglDepthMask depthMask(state);
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
  vtkOpenGLState::ScopedglViewport viewport(state);
  state->vtkglDepthMask(GL_FALSE);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglEnable(GL_BLEND);
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  state->vtkglViewport(x0, y0, viewportWidth, viewportHeight);
  float tcoords[8] = { 0.f, 0.f, 1.f, 0.f, 1.f, 1.f, 0.f, 1.f };
  float verts[12] = { -1.f, -1.f, 0.f, 1.f, -1.f, 0.f, 1.f, 1.f, 0.f, -1.f, 1.f, 0.f };
  texture->CopyToFrameBuffer(tcoords, verts, nullptr, nullptr);
  texture->ReleaseGraphicsResources(window);
}

//------------------------------------------------------------------------------
// As vtkUnstructuredGridVolumeRayCastMapper: scale the last frame's distance by the square root
// of (time it took / time now allocated), since the cost goes with the number of rays.
double vtkGatunStreamingRayCaster::ChooseImageSampleDistance(vtkVolume* vol) const
{
  if (!this->AutoAdjustSampleDistances)
  {
    return this->ImageSampleDistance;
  }
  const double lo = std::min(this->MinimumImageSampleDistance, this->MaximumImageSampleDistance);
  const double hi = std::max(this->MinimumImageSampleDistance, this->MaximumImageSampleDistance);
  double d = this->LastImageSampleDistance;
  const double allocated = vol->GetAllocatedRenderTime();
  if (this->TimeToDraw > 0 && allocated > 0)
  {
    d *= std::sqrt(this->TimeToDraw / allocated);
  }
  return std::min(hi, std::max(lo, d));
}

//------------------------------------------------------------------------------
int vtkGatunStreamingRayCaster::ComputeScalarRange(double range[2])
{
  range[0] = 0.0;
  range[1] = 1.0;
  std::string path = StreamFileName(this, this->FileName);
  if (path.empty())
  {
    if (!this->GetInputAlgorithm())
    {
      vtkErrorMacro("No input and no FileName.");
      return 0;
    }
    this->GetInputAlgorithm()->UpdateWholeExtent();
    path = StandInFileName(this);
  }
  if (path.empty())
  {
    int cellFlag = 0;
    vtkDataArray* scalars = this->GetInput()
      ? vtkAbstractMapper::GetScalars(this->GetInput(), this->ScalarMode, this->ArrayAccessMode,
          this->ArrayId, this->ArrayName, cellFlag)
      : nullptr;
    if (!scalars)
    {
      vtkErrorMacro("The input has no scalars.");
      return 0;
    }
    scalars->GetRange(range, 0);
    return 1;
  }
  vtkGatunStreamingRayCasterFrame frame;
  if (!this->PrepareFromFile(path, frame))
  {
    return 0;
  }
  // Over the whole file (every piece), so every process of a parallel render agrees.
  double found[2] = { VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  bool any = false;
  gatun::Status status = gatun::scalarRange(
    frame.Data, frame.Size, frame.Stream, frame.Scalar.cellData, {}, found, any);
  if (!status)
  {
    vtkErrorMacro("Cannot stream '" << path << "': " << status.message());
    return 0;
  }
  if (any)
  {
    range[0] = found[0];
    range[1] = found[1];
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkGatunStreamingRayCaster::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "Integrator: " << (this->Integrator == SAMPLED ? "Sampled" : "Exact") << "\n";
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "MaximumRayMemory: " << this->MaximumRayMemory << " MiB\n";
  os << indent << "UseDepthBuffer: " << (this->UseDepthBuffer ? "On" : "Off") << "\n";
  os << indent << "TetsDecoded: " << this->TetsDecoded << "\n";
  os << indent << "TetsTouched: " << this->TetsTouched << "\n";
  os << indent << "TetsSkipped: " << this->TetsSkipped << "\n";
  os << indent << "TetsFreedAtOnce: " << this->TetsFreedAtOnce << "\n";
  os << indent << "TetsForced: " << this->TetsForced << "\n";
  os << indent << "TetsTransparent: " << this->TetsTransparent << "\n";
  os << indent << "PeakLiveTets: " << this->PeakLiveTets << "\n";
  os << indent << "PeakLiveFaces: " << this->PeakLiveFaces << "\n";
  os << indent << "PeakRaysInFlight: " << this->PeakRaysInFlight << "\n";
  os << indent << "PeakBytes: " << this->PeakBytes << "\n";
  os << indent << "RaysDropped: " << this->RaysDropped << "\n";
  os << indent << "RaysSpawned: " << this->RaysSpawned << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "MinimumImageSampleDistance: " << this->MinimumImageSampleDistance << "\n";
  os << indent << "MaximumImageSampleDistance: " << this->MaximumImageSampleDistance << "\n";
  os << indent << "AutoAdjustSampleDistances: " << this->AutoAdjustSampleDistances << "\n";
  os << indent << "ReuseImage: " << this->ReuseImage << "\n";
  os << indent << "NumberOfImageReuses: " << this->NumberOfImageReuses << "\n";
  os << indent << "LastRenderReusedImage: " << this->LastRenderReusedImage << "\n";
  os << indent << "LastImageSampleDistance: " << this->LastImageSampleDistance << "\n";
  os << indent << "PiecesInFrame: " << this->PiecesInFrame << "\n";
  os << indent << "PiecesRendered: " << this->PiecesRendered << "\n";
  os << indent << "PiecesCulled: " << this->PiecesCulled << "\n";
  os << indent << "FirstPartialSeconds: " << this->FirstPartialSeconds << "\n";
  os << indent << "TotalSeconds: " << this->TotalSeconds << "\n";
  os << indent << "NumberOfEncodes: " << this->NumberOfEncodes << "\n";
  os << indent << "NumberOfFileReads: " << this->NumberOfFileReads << "\n";
  os << indent << "NumberOfTransferFunctionConversions: " << this->NumberOfTransferFunctionConversions
     << "\n";
  os << indent << "CompressedBytes: " << this->CompressedBytes << "\n";
  os << indent << "LastRenderFromFile: " << this->LastRenderFromFile << "\n";
  os << indent << "LastRenderSucceeded: " << this->LastRenderSucceeded << "\n";
}
