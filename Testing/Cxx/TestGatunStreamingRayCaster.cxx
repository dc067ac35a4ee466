// Gatun tests: vtkGatunStreamingRayCaster in a real vtkRenderWindow (run under Xvfb).
//
//   TestGatunStreamingRayCaster CHECK --temp DIR [--gatun PATH] [--save]
//
// CHECK is one of
//   image    the mapper draws a non-blank image of a small curvilinear tetrahedral grid; the
//            second frame re-streams the cached bytes (no second encode); counters are sane;
//            progress events arrive
//   engine   the mapper's image equals the same scene rendered by the core engine directly,
//            composited over the same background, within 1/255 (the mapper draws 1:1):
//            perspective from two sides, parallel, a viewport away from the window's origin,
//            a volume matrix (against the engine on the transformed grid), cell scalars
//   vtk      the same scene through vtkUnstructuredGridVolumeRayCastMapper (linear integrator):
//            prints max / RMS differences, asserts only a loose bound (VTK's known defects)
//   depth    an opaque sphere in front of the volume hides it; a sphere inside the volume
//            matches the engine with analytic per-pixel depth limits
//   file     streaming from a .gtn (SetFileName, and a vtkGatunReader as producer, which must
//            not decode) gives the same image as the unstructured-grid input, for point and
//            cell scalars
//   errors   a missing, corrupt or truncated file, a directory, a missing array, hexahedra,
//            no scalars: errors naming the problem, no crash, and rendering works afterwards
//   cli      `gatun render` writes PNGs of the requested size (read back with vtkPNGReader)
//            that are not blank; --alpha gives RGBA; a bad file gives exit status 2
// Exit status 0 pass, 1 fail.
#include "GatunTestDriverUtilities.h"
#include "MeshGenerators.h"

#include "vtkGatunReader.h"
#include "vtkGatunStreamingRayCaster.h"
#include "vtkGatunWriter.h"

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkDiscretizableColorTransferFunction.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMath.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTransform.h>
#include <vtkTransformFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridLinearRayIntegrator.h>
#include <vtkUnstructuredGridVolumeRayCastMapper.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWindowToImageFilter.h>

#include "gatun/Gatun.h"
#include "gatun/Render.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

using gatuntest::Check;
using gatuntest::CheckFailures;
using gatuntest::ErrorLog;

namespace
{
constexpr int kWidth = 240, kHeight = 180;
const double kBackground[3] = { 0.1, 0.2, 0.3 };

// ---- the scene -------------------------------------------------------------------------------
vtkSmartPointer<vtkUnstructuredGrid> TestGrid()
{
  // 12 x 10 x 8 points of a warped annular sector, 5 tetrahedra per hexahedron: 3465 tetrahedra.
  // Point scalars "density" (active); cell arrays "block" and "meandensity" (the mean density of
  // each tetrahedron's vertices, in the same range as density for the same transfer function).
  vtkSmartPointer<vtkUnstructuredGrid> grid = gatuntest::MakeCurvilinear(12, 10, 8, false);
  vtkDataArray* density = grid->GetPointData()->GetScalars();
  vtkNew<vtkFloatArray> mean;
  mean->SetName("meandensity");
  mean->SetNumberOfTuples(grid->GetNumberOfCells());
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    grid->GetCellPoints(c, n, ids);
    double sum = 0;
    for (vtkIdType k = 0; k < n; ++k)
    {
      sum += density->GetTuple1(ids[k]);
    }
    mean->SetValue(c, static_cast<float>(sum / n));
  }
  grid->GetCellData()->AddArray(mean);
  return grid;
}

// Colour and opacity nodes at the same scalars (VTK's integrators only split at colour nodes).
const double kNodes[4] = { 0.5, 1.2, 1.8, 2.4 };
const double kColors[4][3] = { { 0.1, 0.2, 0.9 }, { 0.2, 0.9, 0.3 }, { 1.0, 0.9, 0.1 },
  { 0.9, 0.1, 0.1 } };
const double kOpacities[4] = { 0.0, 0.5, 0.15, 0.9 };
const double kUnitDistance = 0.6;

void SetupProperty(vtkVolumeProperty* property)
{
  vtkNew<vtkColorTransferFunction> color;
  vtkNew<vtkPiecewiseFunction> opacity;
  for (int k = 0; k < 4; ++k)
  {
    color->AddRGBPoint(kNodes[k], kColors[k][0], kColors[k][1], kColors[k][2]);
    opacity->AddPoint(kNodes[k], kOpacities[k]);
  }
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(kUnitDistance);
  property->SetInterpolationTypeToLinear();
}

gatun::TransferFunction EngineTransferFunction()
{
  gatun::TransferFunction tf;
  for (int k = 0; k < 4; ++k)
  {
    tf.colorX.push_back(kNodes[k]);
    tf.colorRGB.push_back({ kColors[k][0], kColors[k][1], kColors[k][2] });
    tf.opacityX.push_back(kNodes[k]);
    tf.opacity.push_back(kOpacities[k]);
  }
  tf.unitDistance = kUnitDistance;
  return tf;
}

struct Scene
{
  vtkNew<vtkRenderWindow> Window;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkVolumeProperty> Property;

  explicit Scene(vtkAbstractVolumeMapper* mapper, int w = kWidth, int h = kHeight)
  {
    this->Window->SetOffScreenRendering(1);
    this->Window->SetMultiSamples(0);
    this->Window->SetSize(w, h);
    this->Window->AddRenderer(this->Renderer);
    this->Renderer->SetBackground(kBackground[0], kBackground[1], kBackground[2]);
    SetupProperty(this->Property);
    this->Volume->SetMapper(mapper);
    this->Volume->SetProperty(this->Property);
    this->Renderer->AddVolume(this->Volume);
  }
  // The oblique view every check uses (VTK's ray caster misbehaves on axis-aligned views).
  void ObliqueCamera()
  {
    this->Renderer->ResetCamera();
    vtkCamera* c = this->Renderer->GetActiveCamera();
    c->Azimuth(25);
    c->Elevation(35);
    c->OrthogonalizeViewUp();
    c->Zoom(1.3);
    this->Renderer->ResetCameraClippingRange();
  }
};

struct RGBImage
{
  int Width = 0, Height = 0;
  std::vector<unsigned char> Pixels; // RGB, bottom row first
  const unsigned char* At(int i, int j) const { return &Pixels[(size_t(j) * Width + i) * 3]; }
};

RGBImage Capture(vtkRenderWindow* window)
{
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->SetInputBufferTypeToRGB();
  grab->Update();
  vtkImageData* image = grab->GetOutput();
  RGBImage out;
  int dims[3];
  image->GetDimensions(dims);
  out.Width = dims[0];
  out.Height = dims[1];
  auto* scalars = vtkUnsignedCharArray::SafeDownCast(image->GetPointData()->GetScalars());
  out.Pixels.assign(scalars->GetPointer(0), scalars->GetPointer(0) + size_t(dims[0]) * dims[1] * 3);
  return out;
}

void SavePNG(const RGBImage& image, const std::string& path)
{
  vtkNew<vtkImageData> data;
  data->SetDimensions(image.Width, image.Height, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  std::copy(image.Pixels.begin(), image.Pixels.end(),
    static_cast<unsigned char*>(data->GetScalarPointer()));
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(data);
  writer->SetFileName(path.c_str());
  writer->Write();
}

// Pixels that differ from the background by more than `threshold` in some channel.
long CountNonBackground(const RGBImage& image, const RGBImage& background, int threshold = 2)
{
  long n = 0;
  for (size_t k = 0; k < image.Pixels.size(); k += 3)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (std::abs(int(image.Pixels[k + c]) - int(background.Pixels[k + c])) > threshold)
      {
        ++n;
        break;
      }
    }
  }
  return n;
}

struct Difference
{
  int Max = 0;
  double Rms = 0;
  long Over = 0; // channels differing by more than the tolerance given to Compare
};

Difference Compare(const RGBImage& a, const RGBImage& b, int tolerance,
  const std::vector<bool>* mask = nullptr)
{
  Difference d;
  double sum = 0;
  long count = 0;
  for (size_t k = 0; k < a.Pixels.size() && k < b.Pixels.size(); ++k)
  {
    if (mask && !(*mask)[k / 3])
    {
      continue;
    }
    const int e = std::abs(int(a.Pixels[k]) - int(b.Pixels[k]));
    d.Max = std::max(d.Max, e);
    d.Over += e > tolerance ? 1 : 0;
    sum += double(e) * e;
    ++count;
  }
  d.Rms = count ? std::sqrt(sum / count) / 255.0 : 0.0;
  return d;
}

// ---- the engine directly ---------------------------------------------------------------------
gatun::Camera EngineCamera(vtkRenderer* renderer)
{
  vtkCamera* c = renderer->GetActiveCamera();
  gatun::Camera cam;
  int* size = renderer->GetSize();
  cam.width = size[0];
  cam.height = size[1];
  c->GetPosition(cam.position);
  c->GetFocalPoint(cam.focalPoint);
  c->GetViewUp(cam.viewUp);
  cam.viewAngle = c->GetViewAngle();
  cam.parallel = c->GetParallelProjection() != 0;
  cam.parallelScale = c->GetParallelScale();
  cam.nearClip = c->GetClippingRange()[0];
  cam.farClip = c->GetClippingRange()[1];
  return cam;
}

bool EngineRender(const std::vector<uint8_t>& bytes, const gatun::Camera& cam,
  const std::vector<float>& depthLimit, gatun::Image& image, bool cellScalars = false)
{
  gatun::StreamOptions so;
  (cellScalars ? so.cellArrays : so.pointArrays) = { cellScalars ? "meandensity" : "density" };
  gatun::ScalarSelection selection;
  selection.cellData = cellScalars;
  gatun::TetStream stream;
  gatun::Status s = stream.open(bytes.data(), bytes.size(), so);
  gatun::RenderOptions options;
  options.depthLimit = depthLimit;
  gatun::RenderCounters counters;
  if (s)
  {
    s = gatun::renderStream(stream, selection, cam, EngineTransferFunction(), options, image,
      &counters);
  }
  if (!s)
  {
    std::cout << "  engine: " << s.message() << "\n";
  }
  return s.isOk();
}

// What the mapper should put on screen: the engine's premultiplied colour rounded to 8 bits,
// composited with (ONE, ONE_MINUS_SRC_ALPHA) over what was there.
RGBImage CompositeOver(const gatun::Image& engine, const RGBImage& under, int x0 = 0, int y0 = 0)
{
  RGBImage out = under;
  auto byte = [](float v) { return v > 0 ? (v >= 1 ? 255 : int(std::lround(v * 255.0f))) : 0; };
  for (int j = 0; j < engine.height; ++j)
  {
    for (int i = 0; i < engine.width; ++i)
    {
      const float* e = &engine.rgba[(size_t(j) * engine.width + i) * 4];
      const size_t q = (size_t(j + y0) * under.Width + size_t(i + x0)) * 3;
      const double a = byte(e[3]) / 255.0;
      for (int c = 0; c < 3; ++c)
      {
        const double v = byte(e[c]) / 255.0 + under.Pixels[q + c] / 255.0 * (1.0 - a);
        out.Pixels[q + c] = static_cast<unsigned char>(std::min(255L, std::lround(v * 255.0)));
      }
    }
  }
  return out;
}

bool WriteGtn(vtkUnstructuredGrid* grid, const std::string& path)
{
  vtkNew<vtkGatunWriter> writer;
  writer->SetInputData(grid);
  writer->SetFileName(path.c_str());
  return writer->Write() == 1;
}

std::vector<uint8_t> ReadBytes(const std::string& path)
{
  std::vector<uint8_t> bytes;
  gatun::readFile(path, bytes);
  return bytes;
}

RGBImage BackgroundOf(Scene& scene)
{
  scene.Volume->VisibilityOff();
  scene.Window->Render();
  RGBImage bg = Capture(scene.Window);
  scene.Volume->VisibilityOn();
  return bg;
}

std::string Temp;
bool SaveImages = false;
void MaybeSave(const RGBImage& image, const std::string& name)
{
  if (SaveImages)
  {
    SavePNG(image, Temp + "/" + name + ".png");
  }
}

// ---- checks ----------------------------------------------------------------------------------
int CheckImage()
{
  auto grid = TestGrid();
  vtkNew<vtkGatunStreamingRayCaster> mapper;
  mapper->SetInputData(grid);
  ErrorLog log;
  log.WatchWithWarnings(mapper);
  int progress = 0, starts = 0, ends = 0;
  double lastFraction = -1;
  bool monotone = true;
  vtkNew<vtkCallbackCommand> onProgress;
  struct Counts
  {
    int* progress;
    int* starts;
    int* ends;
    double* last;
    bool* monotone;
  } counts{ &progress, &starts, &ends, &lastFraction, &monotone };
  onProgress->SetClientData(&counts);
  onProgress->SetCallback([](vtkObject*, unsigned long event, void* cd, void* data) {
    auto* c = static_cast<Counts*>(cd);
    if (event == vtkCommand::VolumeMapperRenderProgressEvent)
    {
      const double f = *static_cast<double*>(data);
      *c->monotone = *c->monotone && f >= *c->last && f >= 0 && f <= 1;
      *c->last = f;
      ++*c->progress;
    }
    else if (event == vtkCommand::VolumeMapperRenderStartEvent)
    {
      ++*c->starts;
    }
    else
    {
      ++*c->ends;
    }
  });
  mapper->AddObserver(vtkCommand::VolumeMapperRenderProgressEvent, onProgress);
  mapper->AddObserver(vtkCommand::VolumeMapperRenderStartEvent, onProgress);
  mapper->AddObserver(vtkCommand::VolumeMapperRenderEndEvent, onProgress);
  Scene scene(mapper);
  scene.ObliqueCamera();
  const RGBImage background = BackgroundOf(scene);
  const auto t0 = std::chrono::steady_clock::now();
  scene.Window->Render();
  const double first = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const RGBImage image = Capture(scene.Window);
  MaybeSave(image, "image");
  const long covered = CountNonBackground(image, background);
  std::cout << "  frame 1: " << first << " s; engine " << mapper->GetTotalSeconds()
            << " s, first partial " << mapper->GetFirstPartialSeconds() << " s; "
            << mapper->GetTetsDecoded() << " decoded, " << mapper->GetTetsTouched()
            << " touched, " << mapper->GetTetsSkipped() << " skipped; peaks: "
            << mapper->GetPeakLiveTets() << " tets, " << mapper->GetPeakLiveFaces() << " faces, "
            << mapper->GetPeakRaysInFlight() << " rays, " << mapper->GetPeakBytes()
            << " bytes; " << mapper->GetCompressedBytes() << " compressed bytes; " << covered
            << " of " << kWidth * kHeight << " pixels covered\n";
  Check(log.Messages.empty(), "no errors or warnings (" + log.All() + ")");
  Check(mapper->GetLastRenderSucceeded() == 1, "the render succeeded");
  Check(covered > kWidth * kHeight / 20, "the image is not blank");
  Check(mapper->GetTetsDecoded() == static_cast<vtkTypeUInt64>(grid->GetNumberOfCells()),
    "every tetrahedron was decoded");
  Check(mapper->GetTetsTouched() > 0 &&
      mapper->GetTetsTouched() + mapper->GetTetsSkipped() <= mapper->GetTetsDecoded(),
    "touched + skipped <= decoded");
  Check(mapper->GetRaysDropped() == 0, "no rays dropped");
  Check(mapper->GetNumberOfEncodes() == 1 && mapper->GetLastRenderFromFile() == 0,
    "the input was encoded once");
  Check(starts == 1 && ends == 1 && progress >= 2 && monotone && lastFraction == 1.0,
    "start, end and monotone progress events up to 1 (" + std::to_string(progress) + ")");

  const auto t1 = std::chrono::steady_clock::now();
  scene.Window->Render();
  const double second = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  const RGBImage again = Capture(scene.Window);
  std::cout << "  frame 2: " << second << " s\n";
  Check(mapper->GetNumberOfEncodes() == 1, "the second frame re-streams the cached bytes");
  Check(Compare(image, again, 0).Max == 0, "the second frame is identical");

  // A change of the input's scalars invalidates the cache.
  grid->GetPointData()->GetScalars()->Modified();
  scene.Window->Render();
  Check(mapper->GetNumberOfEncodes() == 2, "modified scalars are encoded again");

  // Sampled integrator: close to the exact one.
  mapper->SetIntegratorToSampled();
  mapper->SetSampleDistance(0.01);
  scene.Window->Render();
  const RGBImage sampled = Capture(scene.Window);
  const Difference ds = Compare(image, sampled, 3);
  std::cout << "  sampled vs exact: max " << ds.Max << "/255, RMS " << ds.Rms * 255 << "/255\n";
  Check(mapper->GetLastRenderSucceeded() && ds.Rms < 2.0 / 255, "sampled is close to exact");
  return CheckFailures() ? 1 : 0;
}

// Transfer functions that VTK evaluates non-linearly between their nodes (diverging and HSV
// colour, opacity midpoints and sharpness) are sampled and thinned by the mapper. Each must give
// the image of the same functions sampled at 8192 points into plain linear ones, to an 8-bit
// rounding; and the thinned ones render faster (printed, not asserted: fewer nodes to split at).
int CheckColorMaps()
{
  auto grid = TestGrid();
  const double lo = kNodes[0], hi = kNodes[3];
  struct Case
  {
    const char* name;
    const char* tag;
    int space; // VTK_CTF_*
    bool curvedOpacity;
    int tableValues; // > 0: a vtkDiscretizableColorTransferFunction discretized to so many
  };
  const Case cases[] = { { "diverging (Cool to Warm)", "diverging", VTK_CTF_DIVERGING, false, 0 },
    { "HSV colour, opacity with midpoints and sharpness", "hsv", VTK_CTF_HSV, true, 0 },
    // ParaView's default: taken as the continuous map its 256 table values sample.
    { "diverging, discretized to 256 values (ParaView's default)", "table256", VTK_CTF_DIVERGING,
      false, 256 },
    // Coarser: its steps are kept.
    { "diverging, discretized to 8 values", "table8", VTK_CTF_DIVERGING, false, 8 } };
  std::map<std::string, RGBImage> thinned;
  for (const Case& c : cases)
  {
    vtkSmartPointer<vtkColorTransferFunction> color;
    if (c.tableValues > 0)
    {
      auto table = vtkSmartPointer<vtkDiscretizableColorTransferFunction>::New();
      table->DiscretizeOn();
      table->SetNumberOfValues(c.tableValues);
      color = table;
    }
    else
    {
      color = vtkSmartPointer<vtkColorTransferFunction>::New();
    }
    color->SetColorSpace(c.space);
    color->AddRGBPoint(lo, 0.231, 0.298, 0.753);
    color->AddRGBPoint(0.5 * (lo + hi), 0.865, 0.865, 0.865);
    color->AddRGBPoint(hi, 0.706, 0.016, 0.149);
    color->Build();
    // What the reference samples: the continuous map for a fine table, else the map itself.
    vtkNew<vtkColorTransferFunction> continuous;
    continuous->DeepCopy(color);
    vtkColorTransferFunction* truth = c.tableValues >= 256 ? continuous.Get() : color.Get();
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(lo, 0.0, c.curvedOpacity ? 0.3 : 0.5, c.curvedOpacity ? 0.6 : 0.0);
    opacity->AddPoint(0.5 * (lo + hi), 0.5, c.curvedOpacity ? 0.7 : 0.5, c.curvedOpacity ? 0.2 : 0.0);
    opacity->AddPoint(hi, 0.8);
    // The reference: both functions sampled densely into linear RGB and linear opacity.
    vtkNew<vtkColorTransferFunction> denseColor;
    vtkNew<vtkPiecewiseFunction> denseOpacity;
    const int n = 8192;
    for (int i = 0; i < n; ++i)
    {
      const double x = lo + (hi - lo) * i / (n - 1);
      double rgb[3];
      truth->GetColor(x, rgb);
      denseColor->AddRGBPoint(x, rgb[0], rgb[1], rgb[2]);
      denseOpacity->AddPoint(x, opacity->GetValue(x));
    }
    RGBImage images[2];
    double seconds[2];
    for (int k = 0; k < 2; ++k)
    {
      vtkNew<vtkGatunStreamingRayCaster> mapper;
      mapper->SetInputData(grid);
      Scene scene(mapper);
      scene.Property->SetColor(k == 0 ? color.Get() : denseColor.Get());
      scene.Property->SetScalarOpacity(k == 0 ? opacity.Get() : denseOpacity.Get());
      scene.ObliqueCamera();
      scene.Window->Render(); // encodes the input
      scene.Window->Render();
      seconds[k] = mapper->GetTotalSeconds();
      images[k] = Capture(scene.Window);
      Check(mapper->GetLastRenderSucceeded() == 1, std::string(c.name) + ": the render succeeded");
    }
    thinned[c.tag] = images[0];
    MaybeSave(images[0], std::string("colormap-") + c.tag + "-thinned");
    MaybeSave(images[1], std::string("colormap-") + c.tag + "-dense");
    const Difference d = Compare(images[0], images[1], 1);
    std::cout << "  " << c.name << ": thinned " << seconds[0] << " s, 8192 linear nodes "
              << seconds[1] << " s; max " << d.Max << "/255, RMS " << d.Rms * 255 << "/255\n";
    // The thinning moves a colour by at most a tenth of a level, which flips the rounding of a
    // few channels: 1 level, and 2 where the reference's own rounding went the other way (one
    // pixel of 43200 in the HSV image). Ten times the colour tolerance, or a hundred times the
    // opacity one, flips many: RMS 0.25-0.29.
    const long pixels = long(images[0].Width) * images[0].Height;
    Check(d.Max <= 2 && d.Over * 10000 <= pixels && d.Rms <= 0.15 / 255,
      std::string(c.name) + ": the thinned functions give the densely sampled ones' image");
  }
  const Difference fine = Compare(thinned["table256"], thinned["diverging"], 0);
  const Difference coarse = Compare(thinned["table8"], thinned["diverging"], 0);
  std::cout << "  against the continuous map: 256 table values max " << fine.Max << "/255, 8 values max "
            << coarse.Max << "/255\n";
  Check(fine.Max == 0, "a map discretized to 256 values renders as the continuous one");
  Check(coarse.Max > 10, "a map discretized to 8 values renders its steps");
  return CheckFailures() ? 1 : 0;
}

// The test grid through the mapper in the oblique scene, its errors and warnings watched.
struct MapperScene
{
  vtkSmartPointer<vtkUnstructuredGrid> Grid = TestGrid();
  vtkNew<vtkGatunStreamingRayCaster> Mapper;
  ErrorLog Log;
  Scene View{ Mapper };
  MapperScene()
  {
    this->Mapper->SetInputData(this->Grid);
    this->Log.WatchWithWarnings(this->Mapper);
    this->View.ObliqueCamera();
  }
};

// A render whose inputs all equal the last cast's draws its image again (ParaView renders twice
// on a first show); any change of what the image depends on casts again.
int CheckReuse()
{
  MapperScene fixture;
  vtkUnstructuredGrid* grid = fixture.Grid;
  vtkGatunStreamingRayCaster* mapper = fixture.Mapper;
  ErrorLog& log = fixture.Log;
  Scene& scene = fixture.View;
  int reuses = 0;
  // Renders once; true when that render drew the last image again, checking the bookkeeping.
  auto render = [&]() {
    scene.Window->Render();
    const bool reused = mapper->GetLastRenderReusedImage() != 0;
    reuses += reused ? 1 : 0;
    Check(mapper->GetLastRenderSucceeded() == 1 && mapper->GetNumberOfImageReuses() == reuses,
      "the render succeeded and the reuses are counted");
    return reused;
  };
  Check(!render(), "the first render casts");
  const RGBImage first = Capture(scene.Window);
  const vtkTypeUInt64 decoded = mapper->GetTetsDecoded();
  const double castTime = mapper->GetTimeToDraw();
  Check(render(), "an unchanged scene draws the last image again");
  Check(Compare(first, Capture(scene.Window), 0).Max == 0, "the same image");
  Check(mapper->GetTetsDecoded() == decoded && mapper->GetTimeToDraw() == castTime,
    "the counters and the time to draw are the last cast's");

  Check(mapper->GetNumberOfTransferFunctionConversions() == 1, "the transfer functions converted once");

  scene.Renderer->GetActiveCamera()->Azimuth(1);
  Check(!render(), "a moved camera casts again");
  Check(Compare(first, Capture(scene.Window), 0).Max > 0, "and the image changed");
  Check(render(), "then reuses again");
  Check(mapper->GetNumberOfTransferFunctionConversions() == 1,
    "the same transfer functions are not converted again for another view");

  scene.Property->GetScalarOpacity()->AddPoint(kNodes[1], 0.8);
  Check(!render(), "a changed transfer function casts again");
  Check(mapper->GetNumberOfTransferFunctionConversions() == 2, "a changed opacity is converted");
  scene.Property->GetRGBTransferFunction()->AddRGBPoint(kNodes[1], 0.9, 0.9, 0.1);
  Check(!render() && mapper->GetNumberOfTransferFunctionConversions() == 3,
    "a changed colour map casts again and is converted");
  scene.Property->SetScalarOpacityUnitDistance(2 * kUnitDistance);
  Check(!render(), "a changed unit distance casts again");
  Check(mapper->GetNumberOfTransferFunctionConversions() == 3,
    "a new unit distance needs no conversion");

  const int encodes = mapper->GetNumberOfEncodes();
  grid->GetPointData()->GetScalars()->Modified();
  Check(!render() && mapper->GetNumberOfEncodes() == encodes + 1, "modified scalars: encoded and cast again");

  vtkNew<vtkSphereSource> source;
  double c[3];
  grid->GetCenter(c);
  source->SetCenter(c);
  source->SetRadius(0.1 * grid->GetLength());
  vtkNew<vtkPolyDataMapper> sphereMapper;
  sphereMapper->SetInputConnection(source->GetOutputPort());
  vtkNew<vtkActor> sphere;
  sphere->SetMapper(sphereMapper);
  scene.Renderer->AddActor(sphere);
  Check(!render(), "opaque geometry in the volume casts again");
  Check(render(), "then reuses again");
  sphere->SetPosition(0.05 * grid->GetLength(), 0, 0);
  Check(!render(), "moved opaque geometry (other depths) casts again");

  scene.Window->SetSize(kWidth / 2, kHeight / 2);
  Check(!render(), "a resized window casts again");
  mapper->SetNumberOfThreads(1);
  Check(!render(), "other settings cast again");
  mapper->ReuseImageOff();
  Check(!render() && !render(), "with ReuseImage off every render casts");
  Check(log.Messages.empty(), "no errors or warnings (" + log.All() + ")");
  return CheckFailures() ? 1 : 0;
}

// Image sample distance: a smaller cast stretched over the viewport, and the automatic choice
// from the time the renderer allocates (interactive renders cast fewer rays, still ones 1:1).
int CheckSampling()
{
  MapperScene fixture;
  vtkGatunStreamingRayCaster* mapper = fixture.Mapper;
  ErrorLog& log = fixture.Log;
  Scene& scene = fixture.View;
  const RGBImage background = BackgroundOf(scene);
  scene.Window->Render();
  const RGBImage full = Capture(scene.Window);
  Check(mapper->GetLastImageSampleDistance() == 1.0 && mapper->GetLastImageSize()[0] == kWidth &&
      mapper->GetLastImageSize()[1] == kHeight,
    "a still render casts one ray per pixel (auto-adjust on by default)");

  mapper->AutoAdjustSampleDistancesOff();
  mapper->SetImageSampleDistance(2.0);
  scene.Window->Render();
  const RGBImage half = Capture(scene.Window);
  MaybeSave(half, "sample-distance-2");
  const Difference d = Compare(full, half, 24);
  const long coveredFull = CountNonBackground(full, background);
  const long coveredHalf = CountNonBackground(half, background);
  std::cout << "  distance 2: cast " << mapper->GetLastImageSize()[0] << "x"
            << mapper->GetLastImageSize()[1] << ", vs 1:1 max " << d.Max << "/255, RMS "
            << d.Rms * 255 << "/255; covered " << coveredHalf << " vs " << coveredFull << "\n";
  Check(mapper->GetLastImageSize()[0] == kWidth / 2 && mapper->GetLastImageSize()[1] == kHeight / 2,
    "distance 2 casts half the width and height");
  Check(mapper->GetLastRenderSucceeded() == 1 && d.Rms < 6.0 / 255,
    "the stretched half-size image is close to the 1:1 image");
  Check(std::abs(coveredHalf - coveredFull) < coveredFull / 10, "it covers the same region");

  // Automatic: a renderer that allows 1 ms gets a coarser cast; a still render is 1:1 again.
  mapper->AutoAdjustSampleDistancesOn();
  mapper->SetMaximumImageSampleDistance(6.0);
  scene.Window->SetDesiredUpdateRate(1000.0);
  scene.Window->Render();
  scene.Window->Render();
  const double coarse = mapper->GetLastImageSampleDistance();
  std::cout << "  interactive (1000 fps wanted): distance " << coarse << ", cast "
            << mapper->GetLastImageSize()[0] << "x" << mapper->GetLastImageSize()[1] << "\n";
  Check(coarse > 1.0 && coarse <= 6.0, "an interactive render casts fewer rays, at most the maximum");
  scene.Window->SetDesiredUpdateRate(0.0001);
  scene.Window->Render();
  const RGBImage still = Capture(scene.Window);
  Check(mapper->GetLastImageSampleDistance() == 1.0 && Compare(full, still, 0).Max == 0,
    "the next still render is 1:1 and identical to the first");

  // A ray-memory bound below what the image needs: rendered in slabs, the same image.
  const vtkTypeUInt64 rays = mapper->GetPeakRaysInFlight(), decoded = mapper->GetTetsDecoded();
  mapper->SetMaximumRayMemory(rays * 64.0 / 4 / 1048576.0);
  scene.Window->Render();
  const RGBImage slabs = Capture(scene.Window);
  const Difference ds = Compare(full, slabs, 1);
  std::cout << "  MaximumRayMemory " << mapper->GetMaximumRayMemory() << " MiB: peak rays "
            << mapper->GetPeakRaysInFlight() << " (of " << rays << "), " << mapper->GetTetsDecoded()
            << " tetrahedra decoded (of " << decoded << "), vs one pass max " << ds.Max << "/255\n";
  Check(mapper->GetPeakRaysInFlight() < rays / 2 && mapper->GetTetsDecoded() >= 3 * decoded,
    "a ray-memory bound renders in slabs, each a pass over the data");
  Check(ds.Max <= 1, "slabs give the same image (within 1/255)");
  mapper->SetMaximumRayMemory(64);
  Check(log.Messages.empty(), "no errors or warnings (" + log.All() + ")");
  return CheckFailures() ? 1 : 0;
}

int CheckEngine()
{
  auto grid = TestGrid();
  const std::string gtn = Temp + "/engine.gtn";
  if (!WriteGtn(grid, gtn))
  {
    Check(false, "write " + gtn);
    return 1;
  }
  vtkNew<vtkGatunStreamingRayCaster> mapper;
  mapper->SetInputData(grid);
  Scene scene(mapper);
  // The same grid moved by a similarity transform, for the volume-matrix view: the engine
  // renders the transformed points, the mapper the original ones under the volume's matrix.
  vtkNew<vtkTransform> motion;
  motion->Translate(0.4, -0.3, 0.2);
  motion->RotateWXYZ(35, 0.3, 0.5, 0.8);
  motion->Scale(1.3, 1.3, 1.3);
  vtkNew<vtkTransformFilter> moved;
  moved->SetInputData(grid);
  moved->SetTransform(motion);
  moved->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  moved->Update();
  const std::string movedGtn = Temp + "/engine_moved.gtn";
  WriteGtn(vtkUnstructuredGrid::SafeDownCast(moved->GetOutput()), movedGtn);
  const char* names[6] = { "perspective", "perspective, other side", "parallel",
    "perspective, viewport not at the origin", "volume matrix (rotation, translation, scale 1.3)",
    "cell scalars" };
  for (int view = 0; view < 6; ++view)
  {
    scene.ObliqueCamera();
    vtkCamera* c = scene.Renderer->GetActiveCamera();
    if (view == 1)
    {
      c->Azimuth(-60);
      c->Elevation(-20);
      c->OrthogonalizeViewUp();
      scene.Renderer->ResetCameraClippingRange();
    }
    if (view == 2)
    {
      c->ParallelProjectionOn();
      scene.Renderer->ResetCamera();
      c->Zoom(1.2);
      scene.Renderer->ResetCameraClippingRange();
    }
    if (view == 3)
    {
      c->ParallelProjectionOff();
      scene.Renderer->SetViewport(0.3, 0.15, 0.95, 0.9);
      scene.Renderer->ResetCamera();
      scene.Renderer->ResetCameraClippingRange();
    }
    if (view == 4)
    {
      scene.Renderer->SetViewport(0, 0, 1, 1);
      scene.Volume->SetUserTransform(motion);
      scene.Renderer->ResetCamera();
      c->Azimuth(20);
      c->Elevation(10);
      c->OrthogonalizeViewUp();
      scene.Renderer->ResetCameraClippingRange();
    }
    if (view == 5)
    {
      scene.Volume->SetUserTransform(nullptr);
      mapper->SetScalarModeToUseCellFieldData();
      mapper->SelectScalarArray("meandensity");
      scene.ObliqueCamera();
    }
    const RGBImage background = BackgroundOf(scene);
    scene.Window->Render();
    const RGBImage shown = Capture(scene.Window);
    gatun::Image engine;
    if (!EngineRender(ReadBytes(view == 4 ? movedGtn : gtn), EngineCamera(scene.Renderer), {},
          engine, view == 5))
    {
      Check(false, "engine render");
      return 1;
    }
    int origin[2] = { 0, 0 }, size[2];
    scene.Renderer->GetTiledSizeAndOrigin(&size[0], &size[1], &origin[0], &origin[1]);
    const RGBImage expected = CompositeOver(engine, background, origin[0], origin[1]);
    MaybeSave(shown, "engine_mapper_" + std::to_string(view));
    MaybeSave(expected, "engine_direct_" + std::to_string(view));
    const Difference d = Compare(shown, expected, 1);
    std::cout << "  " << names[view] << ": mapper vs engine max " << d.Max << "/255, RMS "
              << d.Rms * 255 << "/255, " << d.Over << " channels off by more than 1; "
              << CountNonBackground(shown, background) << " pixels covered\n";
    Check(d.Max <= 1 && CountNonBackground(shown, background) > 1000,
      std::string(names[view]) + ": the mapper's pixels are the engine's within 1/255");
  }
  return CheckFailures() ? 1 : 0;
}

int CheckVTK()
{
  auto grid = TestGrid();
  vtkNew<vtkGatunStreamingRayCaster> mapper;
  mapper->SetInputData(grid);
  Scene ours(mapper);
  ours.ObliqueCamera();
  const RGBImage background = BackgroundOf(ours);
  ours.Window->Render();
  const RGBImage a = Capture(ours.Window);

  vtkNew<vtkUnstructuredGridVolumeRayCastMapper> vtkMapper;
  vtkMapper->SetInputData(grid);
  vtkMapper->SetImageSampleDistance(1.0);
  vtkMapper->SetAutoAdjustSampleDistances(0);
  vtkNew<vtkUnstructuredGridLinearRayIntegrator> integrator;
  vtkMapper->SetRayIntegrator(integrator);
  Scene theirs(vtkMapper);
  theirs.Renderer->SetActiveCamera(ours.Renderer->GetActiveCamera());
  theirs.Window->Render();
  const RGBImage b = Capture(theirs.Window);
  MaybeSave(a, "vtk_ours");
  MaybeSave(b, "vtk_theirs");
  const Difference d = Compare(a, b, 8);
  std::cout << "  vs vtkUnstructuredGridVolumeRayCastMapper (linear integrator): max " << d.Max
            << "/255, RMS " << d.Rms * 255 << "/255, " << d.Over
            << " channels off by more than 8; covered " << CountNonBackground(a, background)
            << " (ours) / " << CountNonBackground(b, background) << " (VTK)\n";
  Check(CountNonBackground(b, background) > 1000, "VTK's mapper drew something");
  Check(d.Rms < 12.0 / 255, "RMS difference below 12/255 (VTK stretches, truncates and "
                            "mishandles edge-on faces; see the notes)");

  // Cell scalars: VTK's homogeneous integrator (its default for cell data) against ours.
  mapper->SetScalarModeToUseCellFieldData();
  mapper->SelectScalarArray("meandensity");
  vtkMapper->SetScalarModeToUseCellFieldData();
  vtkMapper->SelectScalarArray("meandensity");
  vtkMapper->SetRayIntegrator(nullptr);
  ours.Window->Render();
  theirs.Window->Render();
  const RGBImage ac = Capture(ours.Window), bc = Capture(theirs.Window);
  MaybeSave(ac, "vtk_ours_cells");
  MaybeSave(bc, "vtk_theirs_cells");
  const Difference dc = Compare(ac, bc, 8);
  std::cout << "  cell scalars vs VTK (homogeneous integrator): max " << dc.Max << "/255, RMS "
            << dc.Rms * 255 << "/255, " << dc.Over << " channels off by more than 8\n";
  Check(CountNonBackground(bc, background) > 1000 && dc.Rms < 12.0 / 255,
    "cell scalars: RMS difference below 12/255");
  return CheckFailures() ? 1 : 0;
}

// Pixels of the sphere (differing from the background) whose 8 neighbours are too: away from
// its silhouette, where the tessellated and the true sphere may differ.
std::vector<bool> InteriorMask(const RGBImage& withSphere, const RGBImage& background)
{
  const int w = withSphere.Width, h = withSphere.Height;
  std::vector<bool> on(size_t(w) * h, false), inner(size_t(w) * h, false);
  for (int p = 0; p < w * h; ++p)
  {
    for (int c = 0; c < 3; ++c)
    {
      on[p] = on[p] || withSphere.Pixels[size_t(p) * 3 + c] != background.Pixels[size_t(p) * 3 + c];
    }
  }
  for (int j = 1; j + 1 < h; ++j)
  {
    for (int i = 1; i + 1 < w; ++i)
    {
      bool all = true;
      for (int dj = -1; dj <= 1; ++dj)
      {
        for (int di = -1; di <= 1; ++di)
        {
          all = all && on[size_t(j + dj) * w + (i + di)];
        }
      }
      inner[size_t(j) * w + i] = all;
    }
  }
  return inner;
}

long CountMask(const std::vector<bool>& mask)
{
  return static_cast<long>(std::count(mask.begin(), mask.end(), true));
}

int CheckDepth()
{
  auto grid = TestGrid();
  const std::string gtn = Temp + "/depth.gtn";
  if (!WriteGtn(grid, gtn))
  {
    Check(false, "write " + gtn);
    return 1;
  }
  vtkNew<vtkGatunStreamingRayCaster> mapper;
  mapper->SetInputData(grid);
  Scene scene(mapper);
  scene.ObliqueCamera();
  vtkCamera* camera = scene.Renderer->GetActiveCamera();
  double fp[3], pos[3];
  camera->GetFocalPoint(fp);
  camera->GetPosition(pos);
  double b[6];
  grid->GetBounds(b);
  const double diag = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
    (b[5] - b[4]) * (b[5] - b[4]));
  double dir[3] = { fp[0] - pos[0], fp[1] - pos[1], fp[2] - pos[2] };
  const double dist = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  for (double& x : dir)
  {
    x /= dist;
  }
  const RGBImage background = BackgroundOf(scene);
  scene.Window->Render();
  const RGBImage volumeOnly = Capture(scene.Window);

  vtkNew<vtkSphereSource> source;
  source->SetThetaResolution(128);
  source->SetPhiResolution(128);
  vtkNew<vtkPolyDataMapper> sphereMapper;
  sphereMapper->SetInputConnection(source->GetOutputPort());
  vtkNew<vtkActor> sphere;
  sphere->SetMapper(sphereMapper);
  sphere->GetProperty()->SetColor(0.85, 0.85, 0.8);
  scene.Renderer->AddActor(sphere);

  // 1. A sphere between the camera and the volume's bounding sphere hides the volume.
  {
    const double at = 0.5 * (dist - 0.5 * diag);
    source->SetRadius(0.3 * at * std::tan(vtkMath::RadiansFromDegrees(15.0)));
    source->SetCenter(pos[0] + at * dir[0], pos[1] + at * dir[1], pos[2] + at * dir[2]);
    scene.Renderer->ResetCameraClippingRange();
    scene.Volume->VisibilityOff();
    scene.Window->Render();
    const RGBImage sphereOnly = Capture(scene.Window);
    scene.Volume->VisibilityOn();
    scene.Window->Render();
    const RGBImage both = Capture(scene.Window);
    mapper->UseDepthBufferOff();
    scene.Window->Render();
    const RGBImage ignoring = Capture(scene.Window);
    mapper->UseDepthBufferOn();
    MaybeSave(both, "depth_front");
    MaybeSave(ignoring, "depth_front_ignored");
    const std::vector<bool> mask = InteriorMask(sphereOnly, background);
    // Of those, the ones where the volume alone shows something.
    std::vector<bool> behind = mask;
    for (size_t p = 0; p < behind.size(); ++p)
    {
      bool shows = false;
      for (int c = 0; c < 3; ++c)
      {
        shows = shows || std::abs(int(volumeOnly.Pixels[p * 3 + c]) - int(background.Pixels[p * 3 + c])) > 4;
      }
      behind[p] = behind[p] && shows;
    }
    const Difference hidden = Compare(both, sphereOnly, 1, &behind);
    const Difference shown = Compare(ignoring, sphereOnly, 1, &behind);
    std::cout << "  sphere in front: " << CountMask(mask) << " sphere pixels, " << CountMask(behind)
              << " with volume behind; with the depth buffer max " << hidden.Max
              << "/255, without it max " << shown.Max << "/255\n";
    Check(CountMask(behind) > 200, "the sphere covers part of the volume");
    Check(hidden.Max <= 1, "the sphere hides the volume behind it");
    Check(shown.Max > 10, "without UseDepthBuffer the volume would show through (control)");
  }

  // 2. A sphere inside the volume: the volume in front of it shows, behind it not; the mapper's
  // z-buffer-derived limits match analytic ray-sphere distances given to the engine directly.
  {
    const double center[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) + 0.3 * (b[5] - b[4]) };
    const double radius = 0.18 * diag;
    source->SetRadius(radius);
    source->SetCenter(center[0], center[1], center[2]);
    scene.Renderer->ResetCameraClippingRange();
    scene.Volume->VisibilityOff();
    scene.Window->Render();
    const RGBImage sphereOnly = Capture(scene.Window);
    scene.Volume->VisibilityOn();
    scene.Window->Render();
    const RGBImage both = Capture(scene.Window);
    MaybeSave(both, "depth_inside");
    const gatun::Camera cam = EngineCamera(scene.Renderer);
    std::vector<float> limit(size_t(cam.width) * cam.height, 3.0e38f);
    for (int j = 0; j < cam.height; ++j)
    {
      for (int i = 0; i < cam.width; ++i)
      {
        const gatun::Ray ray = gatun::rayForPixel(cam, i, j);
        double oc[3];
        for (int q = 0; q < 3; ++q)
        {
          oc[q] = ray.origin[q] - center[q];
        }
        const double bb = oc[0] * ray.direction[0] + oc[1] * ray.direction[1] + oc[2] * ray.direction[2];
        const double cc = oc[0] * oc[0] + oc[1] * oc[1] + oc[2] * oc[2] - radius * radius;
        const double disc = bb * bb - cc;
        if (disc >= 0)
        {
          const double t = -bb - std::sqrt(disc);
          if (t >= 0)
          {
            limit[size_t(j) * cam.width + i] = static_cast<float>(t);
          }
        }
      }
    }
    gatun::Image engine;
    if (!EngineRender(ReadBytes(gtn), cam, limit, engine))
    {
      Check(false, "engine render with depth limits");
      return 1;
    }
    const RGBImage expected = CompositeOver(engine, sphereOnly);
    MaybeSave(expected, "depth_inside_expected");
    const std::vector<bool> mask = InteriorMask(sphereOnly, background);
    const Difference d = Compare(both, expected, 1, &mask);
    const Difference inFront = Compare(both, sphereOnly, 4, &mask);
    std::cout << "  sphere inside: " << CountMask(mask) << " sphere pixels; mapper vs engine with "
              << "analytic depth max " << d.Max << "/255, RMS " << d.Rms * 255 << "/255; "
              << inFront.Over << " channels where volume in front of the sphere shows\n";
    Check(CountMask(mask) > 500, "the sphere is in view");
    Check(inFront.Over > 100, "the volume in front of the sphere shows (control)");
    Check(d.Max <= 2, "depth from the z-buffer matches analytic depth within 2/255");
  }
  return CheckFailures() ? 1 : 0;
}

int CheckFile()
{
  auto grid = TestGrid();
  const std::string gtn = Temp + "/file.gtn";
  if (!WriteGtn(grid, gtn))
  {
    Check(false, "write " + gtn);
    return 1;
  }
  // The reference: the unstructured grid as input.
  vtkNew<vtkGatunStreamingRayCaster> fromGrid;
  fromGrid->SetInputData(grid);
  Scene scene(fromGrid);
  scene.ObliqueCamera();
  const RGBImage background = BackgroundOf(scene);
  scene.Window->Render();
  const RGBImage reference = Capture(scene.Window);

  // SetFileName: no input at all.
  vtkNew<vtkGatunStreamingRayCaster> fromFile;
  fromFile->SetFileName(gtn.c_str());
  ErrorLog log;
  log.WatchWithWarnings(fromFile);
  double bounds[6], expected[6];
  fromFile->GetBounds(bounds);
  grid->GetBounds(expected);
  bool same = true;
  for (int k = 0; k < 6; ++k)
  {
    same = same && std::abs(bounds[k] - expected[k]) <= 1e-6 * (1 + std::abs(expected[k]));
  }
  Check(same, "GetBounds from the file's header equals the grid's bounds");
  scene.Volume->SetMapper(fromFile);
  scene.Window->Render();
  const RGBImage file = Capture(scene.Window);
  scene.Window->Render();
  MaybeSave(file, "file");
  const Difference d = Compare(reference, file, 1);
  std::cout << "  SetFileName vs grid input: max " << d.Max << "/255, " << d.Over
            << " channels off by more than 1; " << fromFile->GetCompressedBytes()
            << " bytes streamed\n";
  Check(log.Messages.empty(), "no errors (" + log.All() + ")");
  Check(fromFile->GetLastRenderSucceeded() && fromFile->GetLastRenderFromFile() == 1,
    "rendered from the file");
  Check(fromFile->GetNumberOfFileReads() == 1 && fromFile->GetNumberOfEncodes() == 0,
    "the file was read once over two frames and nothing was encoded");
  Check(d.Max <= 1 && CountNonBackground(file, background) > 1000,
    "the same image as the unstructured-grid input (within 1/255)");

  // A vtkGatunReader as producer: its FileName is streamed, the reader never decodes.
  vtkNew<vtkGatunReader> reader;
  reader->SetFileName(gtn.c_str());
  vtkNew<vtkGatunStreamingRayCaster> fromReader;
  fromReader->SetInputConnection(reader->GetOutputPort());
  scene.Volume->SetMapper(fromReader);
  scene.Renderer->ResetCameraClippingRange();
  scene.Window->Render();
  const RGBImage viaReader = Capture(scene.Window);
  const Difference dr = Compare(reference, viaReader, 1);
  std::cout << "  reader as producer vs grid input: max " << dr.Max << "/255; reader decoded "
            << reader->GetLastNumberOfTetrahedra() << " tetrahedra\n";
  Check(fromReader->GetLastRenderFromFile() == 1 && dr.Max <= 1,
    "a vtkGatunReader input streams its file: same image");
  Check(reader->GetLastNumberOfTetrahedra() == 0, "the reader did not decode the mesh");

  // A cell array by name, from the file and from the grid: the same image.
  fromFile->SetScalarModeToUseCellFieldData();
  fromFile->SelectScalarArray("meandensity");
  double cellRange[2] = { 0, 0 };
  Check(fromFile->ComputeScalarRange(cellRange) == 1 && cellRange[1] > cellRange[0],
    "ComputeScalarRange streams the cell array 'meandensity'");
  fromGrid->SetScalarModeToUseCellFieldData();
  fromGrid->SelectScalarArray("meandensity");
  scene.Volume->SetMapper(fromGrid);
  scene.Window->Render();
  const RGBImage cellReference = Capture(scene.Window);
  scene.Volume->SetMapper(fromFile);
  log.Messages.clear();
  scene.Window->Render();
  const RGBImage cellFile = Capture(scene.Window);
  const Difference dc = Compare(cellReference, cellFile, 1);
  std::cout << "  cell scalars, SetFileName vs grid input: max " << dc.Max << "/255\n";
  Check(fromFile->GetLastRenderSucceeded() == 1 && fromGrid->GetNumberOfEncodes() == 2 &&
      log.Messages.empty() && dc.Max <= 1 && CountNonBackground(cellFile, background) > 1000,
    "cell scalars stream from the file like from the grid (" + log.All() + ")");
  double pointRange[2] = { 0, 0 };
  fromFile->SetScalarModeToDefault();
  Check(fromFile->ComputeScalarRange(pointRange) == 1 && std::abs(pointRange[0] - grid->GetPointData()->GetScalars()->GetRange()[0]) < 1e-6 &&
      std::abs(pointRange[1] - grid->GetPointData()->GetScalars()->GetRange()[1]) < 1e-6,
    "ComputeScalarRange of the default point array equals the grid's range");

  // The file rewritten in place between two frames, with the point scalars reversed over their
  // range: the next frame streams the new file, not the arrays the mapper kept decompressed
  // from the old one (gatun::SectionCache).
  scene.Window->Render();
  const RGBImage before = Capture(scene.Window);
  vtkNew<vtkUnstructuredGrid> other;
  other->DeepCopy(grid);
  vtkDataArray* reversed = other->GetPointData()->GetScalars();
  const double lo = reversed->GetRange()[0], hi = reversed->GetRange()[1];
  for (vtkIdType i = 0; i < reversed->GetNumberOfTuples(); ++i)
  {
    reversed->SetTuple1(i, lo + hi - reversed->GetTuple1(i));
  }
  reversed->Modified();
  Check(WriteGtn(other, gtn), "rewrite " + gtn);
  gatun::FileInfo info;
  const std::vector<uint8_t> rewritten = ReadBytes(gtn);
  Check(gatun::readInfo(rewritten.data(), rewritten.size(), info).isOk(), "read the rewritten header");
  bool whole = false; // the scalars decompressed whole at open: what the mapper keeps
  for (const gatun::SectionSize& section : info.sections)
  {
    const bool generic = section.method.find("lzma") != std::string::npos ||
      section.method.find("zstd") != std::string::npos;
    whole = whole || (generic && section.name == std::string("point:") + reversed->GetName());
  }
  Check(whole, "the rewritten scalars are stored with lzma or zstd (else the check tests nothing)");
  const int reads = fromFile->GetNumberOfFileReads();
  scene.Window->Render();
  const RGBImage after = Capture(scene.Window);
  vtkNew<vtkGatunStreamingRayCaster> fromOther;
  fromOther->SetInputData(other);
  scene.Volume->SetMapper(fromOther);
  scene.Window->Render();
  const RGBImage otherReference = Capture(scene.Window);
  scene.Volume->SetMapper(fromFile);
  const Difference dn = Compare(otherReference, after, 1), changed = Compare(before, after, 1);
  std::cout << "  file rewritten between frames: max " << dn.Max << "/255 against the new grid, "
            << changed.Over << " channels changed\n";
  Check(fromFile->GetNumberOfFileReads() == reads + 1, "the rewritten file was read again");
  Check(changed.Over > 1000, "the rewritten file's image differs from the old one's");
  Check(dn.Max <= 1, "the frame after the rewrite shows the new file (within 1/255 of its grid)");
  return CheckFailures() ? 1 : 0;
}

int CheckErrors()
{
  vtkNew<vtkGatunStreamingRayCaster> mapper;
  ErrorLog log;
  log.WatchWithWarnings(mapper);
  Scene scene(mapper);
  scene.Renderer->GetActiveCamera()->SetPosition(0, 0, 10);
  auto renderWith = [&](const std::string& what) {
    log.Messages.clear();
    scene.Window->Render();
    std::cout << "  " << what << ": " << log.All() << "\n";
    return log.All();
  };
  mapper->SetFileName((Temp + "/does-not-exist.gtn").c_str());
  std::string e = renderWith("missing file");
  Check(!mapper->GetLastRenderSucceeded() && e.find("does-not-exist.gtn") != std::string::npos &&
      e.find("no such file") != std::string::npos,
    "a missing file is an error naming it");

  const std::string corrupt = Temp + "/corrupt.gtn";
  {
    std::ofstream out(corrupt, std::ios::binary);
    out << "this is not a gatun file, just some bytes that are long enough to be read";
  }
  mapper->SetFileName(corrupt.c_str());
  e = renderWith("corrupt file");
  Check(!mapper->GetLastRenderSucceeded() && e.find("corrupt.gtn") != std::string::npos,
    "a corrupt file is an error naming it");

  // A truncated real file.
  auto grid = TestGrid();
  const std::string good = Temp + "/good.gtn";
  WriteGtn(grid, good);
  std::vector<uint8_t> bytes = ReadBytes(good);
  bytes.resize(bytes.size() * 2 / 3);
  const std::string truncated = Temp + "/truncated.gtn";
  gatun::writeFile(truncated, bytes);
  mapper->SetFileName(truncated.c_str());
  e = renderWith("truncated file");
  Check(!mapper->GetLastRenderSucceeded() && !e.empty(), "a truncated file is an error");

  mapper->SetFileName(Temp.c_str());
  e = renderWith("a directory");
  Check(!mapper->GetLastRenderSucceeded() && e.find("not a regular file") != std::string::npos,
    "a directory is an error");

  mapper->SetFileName(good.c_str());
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectScalarArray("no-such-array");
  e = renderWith("missing array");
  Check(!mapper->GetLastRenderSucceeded() && e.find("no-such-array") != std::string::npos,
    "a missing array is an error naming it");
  mapper->SetScalarModeToDefault();

  mapper->SetFileName(nullptr);
  mapper->SetInputData(gatuntest::MakeHexahedra(4, 3, 3));
  e = renderWith("hexahedra");
  Check(!mapper->GetLastRenderSucceeded() && e.find("vtkHexahedron") != std::string::npos,
    "hexahedra are refused naming the cell type");

  vtkNew<vtkUnstructuredGrid> noScalars;
  noScalars->ShallowCopy(grid);
  noScalars->GetPointData()->Initialize();
  noScalars->GetCellData()->Initialize();
  mapper->SetInputData(noScalars);
  e = renderWith("no scalars");
  Check(!mapper->GetLastRenderSucceeded() && e.find("no scalars") != std::string::npos,
    "an input without scalars is an error");

  // And it still renders afterwards.
  mapper->SetInputData(grid);
  scene.Renderer->ResetCamera();
  e = renderWith("good input again");
  Check(mapper->GetLastRenderSucceeded() && e.empty(), "a good input renders after the errors");
  return CheckFailures() ? 1 : 0;
}

int RunCommand(const std::string& command)
{
  std::cout << "  $ " << command << "\n" << std::flush;
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

vtkSmartPointer<vtkImageData> ReadPNG(const std::string& path)
{
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile(path.c_str()))
  {
    return nullptr;
  }
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader->GetOutput();
}

int CheckCLI(const std::string& gatun)
{
  auto grid = TestGrid();
  const std::string gtn = Temp + "/cli.gtn";
  if (gatun.empty() || !WriteGtn(grid, gtn))
  {
    Check(false, "need --gatun and a .gtn");
    return 1;
  }
  const std::string png = Temp + "/cli.png", rgba = Temp + "/cli_rgba.png", exr = Temp + "/cli.exr";
  std::filesystem::remove(png);
  std::filesystem::remove(rgba);
  const int rc = RunCommand("'" + gatun + "' render '" + gtn + "' '" + png +
    "' --size 160 96 --azimuth 30 --elevation 20 --array density");
  Check(rc == 0, "gatun render exits 0");
  vtkSmartPointer<vtkImageData> image = ReadPNG(png);
  int dims[3] = { 0, 0, 0 };
  if (image)
  {
    image->GetDimensions(dims);
  }
  Check(image && dims[0] == 160 && dims[1] == 96 && image->GetNumberOfScalarComponents() == 3,
    "an RGB PNG of the requested size 160x96");
  long lit = 0;
  if (image)
  {
    auto* s = vtkUnsignedCharArray::SafeDownCast(image->GetPointData()->GetScalars());
    for (vtkIdType p = 0; s && p < s->GetNumberOfTuples(); ++p)
    {
      lit += (s->GetValue(3 * p) + s->GetValue(3 * p + 1) + s->GetValue(3 * p + 2)) > 6 ? 1 : 0;
    }
  }
  std::cout << "  " << lit << " of " << 160 * 96 << " pixels lit\n";
  Check(lit > 160 * 96 / 20, "the PNG is not blank");

  Check(RunCommand("'" + gatun + "' render '" + gtn + "' '" + rgba +
          "' --size 64 80 --alpha --integrator sampled --step 0.02") == 0,
    "gatun render --alpha --integrator sampled exits 0");
  image = ReadPNG(rgba);
  if (image)
  {
    image->GetDimensions(dims);
  }
  Check(image && dims[0] == 64 && dims[1] == 80 && image->GetNumberOfScalarComponents() == 4,
    "--alpha gives a 64x80 RGBA PNG");
  const std::string cells = Temp + "/cli_cells.png";
  Check(RunCommand("'" + gatun + "' render '" + gtn + "' '" + cells +
          "' --size 96 64 --array meandensity --elevation -30") == 0,
    "gatun render of a cell array exits 0");
  image = ReadPNG(cells);
  long cellLit = 0;
  if (image)
  {
    image->GetDimensions(dims);
    auto* s = vtkUnsignedCharArray::SafeDownCast(image->GetPointData()->GetScalars());
    for (vtkIdType p = 0; s && p < s->GetNumberOfTuples(); ++p)
    {
      cellLit += (s->GetValue(3 * p) + s->GetValue(3 * p + 1) + s->GetValue(3 * p + 2)) > 6 ? 1 : 0;
    }
  }
  Check(image && dims[0] == 96 && dims[1] == 64 && cellLit > 96 * 64 / 20,
    "the cell-array PNG is 96x64 and not blank");
  Check(RunCommand("'" + gatun + "' render '" + gtn + "' '" + exr + "' --size 32 32") == 0 &&
      std::filesystem::file_size(exr) > 100,
    ".exr output");
  Check(RunCommand("'" + gatun + "' render '" + Temp + "/missing.gtn' '" + png + "' 2>/dev/null") == 2,
    "a missing input exits 2");
  Check(RunCommand("'" + gatun + "' render '" + gtn + "' '" + png + "' --array nope 2>/dev/null") == 2,
    "an unknown array exits 2");
  Check(RunCommand("'" + gatun + "' render '" + gtn + "' '" + png + "' --size 0 5 2>/dev/null") == 2,
    "a bad size exits 2");
  return CheckFailures() ? 1 : 0;
}
} // namespace

int main(int argc, char* argv[])
{
  gatuntest::PrintEveryCheck();
  std::string check, gatun;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--temp" && i + 1 < argc)
    {
      Temp = argv[++i];
    }
    else if (a == "--gatun" && i + 1 < argc)
    {
      gatun = argv[++i];
    }
    else if (a == "--save")
    {
      SaveImages = true;
    }
    else
    {
      check = a;
    }
  }
  if (Temp.empty())
  {
    std::cerr << "usage: TestGatunStreamingRayCaster image|engine|vtk|depth|sampling|colormaps|reuse|file|errors|cli "
                 "--temp DIR [--gatun PATH] [--save]\n";
    return 1;
  }
  std::filesystem::create_directories(Temp);
  std::cout << "check " << check << "\n";
  int rc = 1;
  if (check == "image")
    rc = CheckImage();
  else if (check == "engine")
    rc = CheckEngine();
  else if (check == "vtk")
    rc = CheckVTK();
  else if (check == "depth")
    rc = CheckDepth();
  else if (check == "sampling")
    rc = CheckSampling();
  else if (check == "colormaps")
    rc = CheckColorMaps();
  else if (check == "reuse")
    rc = CheckReuse();
  else if (check == "file")
    rc = CheckFile();
  else if (check == "errors")
    rc = CheckErrors();
  else if (check == "cli")
    rc = CheckCLI(gatun);
  else
    std::cerr << "unknown check '" << check << "'\n";
  std::cout << (rc == 0 && CheckFailures() == 0 ? "PASS" : "FAIL") << "\n";
  return rc == 0 && CheckFailures() == 0 ? 0 : 1;
}
