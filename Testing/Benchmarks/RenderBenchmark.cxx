// gatun_render_benchmark: the paper's Figures 8 and 9 (rendering while decoding) against VTK, in
// one run, plus the speed-versus-error chart of the integrators.
//
//   gatun_render_benchmark [--combustor DIR] [--mesh NAME]... [--sizes 128,256,512,1024]
//                          [--configs vtk,mapper,stream] [--samples N] [--temp DIR]
//                          [--vtk-limit SECONDS] [--repeat N] [--chart OUT.png] [--chart-mesh NAME]
//                          [--chart-size N] [--rounds N] [--rounds-size N] [--quick] [--check]
//                          [--save-images PREFIX]
//
// Meshes: the NASA combustor (215,040 tetrahedra; default directory set at configure time) and
// curv_large_f32 (1,080,000 tetrahedra, generated). --quick: curv_small_f32 at 128^2 only (the
// ctest smoke run, with --check: fail unless every figure is there and sane). Each mesh is written
// once as a .gtn holding only the rendered point scalar, so all three paths read the same bytes.
// Configurations, each in a fresh child process (posix_spawn + exec of this program) so that its
// peak resident set (VmHWM) is its own:
//   (i)   vtk     vtkGatunReader decodes the whole file, then VTK's
//                 vtkUnstructuredGridVolumeRayCastMapper (Bunyk) with 2 threads and the
//                 integrator VTK picks itself (printed; vtkUnstructuredGridPreIntegration for
//                 point scalars in VTK 9.1), image sample distance 1, no auto-adjust;
//   (ii)  mapper  the same full decode, then vtkGatunStreamingRayCaster on the grid (which
//                 encodes the grid in memory on the first frame and re-streams it later);
//   (iii) stream  vtkGatunStreamingRayCaster streaming the .gtn file (no grid at all).
// Per configuration: the first frame (wall time from nothing to the image on screen, reading and
// decoding included), steady frames of the same view (best of --repeat, default 3), the first
// partial image (the first
// progress callback after the first ray was finished; (i) has none before its first frame), the
// child's VmHWM beside a baseline child that renders an empty window of the same size, and the
// engine's counters. Error: the window's 8-bit pixels (black background, so premultiplied RGB)
// against the float64 reference renderer (vtkGatun/core/test/ReferenceRenderer.h) rounded to 8
// bits, on a fixed lattice of about N sample pixels, counted over those the mesh covers.
// --chart: time versus error of the integrators on one mesh and size, as a PNG (log-log).
// --rounds N: after the tables, N rounds of (i) then (iii) per mesh at --rounds-size (512), and
// the median ratio of their steady frames (the machine's speed drifts between table rows).
// Nothing here asserts anything about speed: the targets are printed beside the figures.
#include "ChildProcess.h"
#include "GatunTestUtilities.h"
#include "MeshGenerators.h"
#include "ReferenceRenderer.h"

#include "gatun/Gatun.h"
#include "gatun/Render.h"

#include "vtkGatunReader.h"
#include "vtkGatunStreamingRayCaster.h"
#include "vtkGatunWriter.h"

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridLinearRayIntegrator.h>
#include <vtkUnstructuredGridPartialPreIntegration.h>
#include <vtkUnstructuredGridPreIntegration.h>
#include <vtkUnstructuredGridVolumeRayCastMapper.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWindowToImageFilter.h>

#ifdef GATUN_HAVE_OPENIMAGEIO
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#endif

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <thread>
#include <time.h>
#include <unistd.h>
#include <vector>

using Clock = std::chrono::steady_clock;
using gatuntest::ChildRun;
using gatuntest::HighWaterKiB;
using gatuntest::RunChild;
using gatuntest::SelfPath;

namespace
{
double Since(Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string Fmt(double v, int precision = 2)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

// ------------------------------------------------------------------ what every child renders
/// One render job, passed to a child on its command line as key=value words.
struct Job
{
  std::string Mode = "stream"; // baseline, vtk, mapper, stream
  std::string Gtn, Array, Samples, Integrator = "default", Save;
  int Size = 128, Repeat = 3;
  double Position[3] = { 0, 0, 1 }, Focal[3] = { 0, 0, 0 }, Up[3] = { 0, 1, 0 };
  double ViewAngle = 30, Near = 0.1, Far = 10;
  double Range[2] = { 0, 1 }, UnitDistance = 1;

  std::vector<std::string> Words() const
  {
    auto v3 = [](const double* v)
    { return Fmt(v[0], 17) + "," + Fmt(v[1], 17) + "," + Fmt(v[2], 17); };
    return { "mode=" + Mode, "gtn=" + Gtn, "array=" + Array, "samples=" + Samples,
      "integrator=" + Integrator, "save=" + Save, "size=" + std::to_string(Size),
      "repeat=" + std::to_string(Repeat), "position=" + v3(Position), "focal=" + v3(Focal),
      "up=" + v3(Up), "angle=" + Fmt(ViewAngle, 17), "clip=" + Fmt(Near, 17) + "," + Fmt(Far, 17),
      "range=" + Fmt(Range[0], 17) + "," + Fmt(Range[1], 17), "unit=" + Fmt(UnitDistance, 17) };
  }
  bool Parse(const std::string& w)
  {
    const size_t eq = w.find('=');
    if (eq == std::string::npos)
    {
      return false;
    }
    const std::string k = w.substr(0, eq), v = w.substr(eq + 1);
    auto nums = [&](double* out, int n)
    {
      std::istringstream in(v);
      char comma;
      for (int i = 0; i < n; ++i)
      {
        in >> out[i];
        if (i + 1 < n)
        {
          in >> comma;
        }
      }
    };
    if (k == "mode")
      Mode = v;
    else if (k == "gtn")
      Gtn = v;
    else if (k == "array")
      Array = v;
    else if (k == "samples")
      Samples = v;
    else if (k == "integrator")
      Integrator = v;
    else if (k == "save")
      Save = v;
    else if (k == "size")
      Size = std::atoi(v.c_str());
    else if (k == "repeat")
      Repeat = std::atoi(v.c_str());
    else if (k == "position")
      nums(Position, 3);
    else if (k == "focal")
      nums(Focal, 3);
    else if (k == "up")
      nums(Up, 3);
    else if (k == "angle")
      nums(&ViewAngle, 1);
    else if (k == "clip")
    {
      double c[2];
      nums(c, 2);
      Near = c[0];
      Far = c[1];
    }
    else if (k == "range")
      nums(Range, 2);
    else if (k == "unit")
      nums(&UnitDistance, 1);
    else
      return false;
    return true;
  }
};

// Moreland's cool-to-warm at five nodes; opacity zero over the lowest quarter of the range, so
// part of the mesh is fully transparent. Colour and opacity nodes coincide: VTK's integrators
// split pieces only at colour nodes, and the comparison should measure them, not that defect.
const double kRamp[5][3] = { { 0.230, 0.299, 0.754 }, { 0.552, 0.690, 0.996 },
  { 0.866, 0.866, 0.866 }, { 0.956, 0.604, 0.486 }, { 0.706, 0.016, 0.150 } };
const double kOpacity[5] = { 0.0, 0.0, 0.3, 0.6, 1.0 };

double NodeAt(const Job& job, int k)
{
  return job.Range[0] + (job.Range[1] - job.Range[0]) * k / 4.0;
}

gatun::TransferFunction EngineTransferFunction(const Job& job)
{
  gatun::TransferFunction tf;
  for (int k = 0; k < 5; ++k)
  {
    tf.colorX.push_back(NodeAt(job, k));
    tf.colorRGB.push_back({ kRamp[k][0], kRamp[k][1], kRamp[k][2] });
    tf.opacityX.push_back(NodeAt(job, k));
    tf.opacity.push_back(kOpacity[k]);
  }
  tf.unitDistance = job.UnitDistance;
  return tf;
}

void SetupProperty(const Job& job, vtkVolumeProperty* property)
{
  vtkNew<vtkColorTransferFunction> color;
  vtkNew<vtkPiecewiseFunction> opacity;
  for (int k = 0; k < 5; ++k)
  {
    color->AddRGBPoint(NodeAt(job, k), kRamp[k][0], kRamp[k][1], kRamp[k][2]);
    opacity->AddPoint(NodeAt(job, k), kOpacity[k]);
  }
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(job.UnitDistance);
  property->SetInterpolationTypeToLinear();
}

gatun::Camera EngineCamera(const Job& job)
{
  gatun::Camera c;
  for (int k = 0; k < 3; ++k)
  {
    c.position[k] = job.Position[k];
    c.focalPoint[k] = job.Focal[k];
    c.viewUp[k] = job.Up[k];
  }
  c.viewAngle = job.ViewAngle;
  c.nearClip = job.Near;
  c.farClip = job.Far;
  c.width = c.height = job.Size;
  return c;
}

/// The fixed sample: a lattice of about n pixel centres, the same for every configuration.
std::vector<uint32_t> SamplePixels(int size, int n)
{
  const int stride = std::max(1, int(std::lround(std::sqrt(double(size) * size / std::max(1, n)))));
  std::vector<uint32_t> pixels;
  for (int j = stride / 2; j < size; j += stride)
  {
    for (int i = stride / 2; i < size; i += stride)
    {
      pixels.push_back(uint32_t(j) * uint32_t(size) + uint32_t(i));
    }
  }
  return pixels;
}

// ------------------------------------------------------------------ the child side
/// The mapper VTK's baseline uses, only to name the integrator it picked for itself.
class BenchRayCastMapper : public vtkUnstructuredGridVolumeRayCastMapper
{
public:
  static BenchRayCastMapper* New()
  {
    auto* m = new BenchRayCastMapper;
    m->InitializeObjectBase();
    return m;
  }
  const char* IntegratorInUse() const
  {
    return this->RealRayIntegrator ? this->RealRayIntegrator->GetClassName() : "none";
  }
};

struct ChildTimes
{
  double Start = -1;            // the mapper's start event, from the frame's start
  std::vector<double> Progress; // progress callbacks, from the frame's start
  Clock::time_point T0;
};

void Observe(vtkObject* mapper, ChildTimes* times, vtkCallbackCommand* command)
{
  command->SetClientData(times);
  command->SetCallback(
    [](vtkObject*, unsigned long event, void* cd, void*)
    {
      auto* t = static_cast<ChildTimes*>(cd);
      if (event == vtkCommand::VolumeMapperRenderStartEvent)
      {
        t->Start = Since(t->T0);
      }
      else
      {
        t->Progress.push_back(Since(t->T0));
      }
    });
  mapper->AddObserver(vtkCommand::VolumeMapperRenderStartEvent, command);
  mapper->AddObserver(vtkCommand::VolumeMapperRenderProgressEvent, command);
}

std::vector<unsigned char> Capture(vtkRenderWindow* window)
{
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->SetInputBufferTypeToRGB();
  grab->Update();
  auto* scalars =
    vtkUnsignedCharArray::SafeDownCast(grab->GetOutput()->GetPointData()->GetScalars());
  return std::vector<unsigned char>(
    scalars->GetPointer(0), scalars->GetPointer(0) + scalars->GetNumberOfValues());
}

vtkSmartPointer<vtkUnstructuredGrid> ReadAll(const Job& job)
{
  vtkNew<vtkGatunReader> reader;
  reader->SetFileName(job.Gtn.c_str());
  reader->Update();
  vtkSmartPointer<vtkUnstructuredGrid> grid = reader->GetOutput();
  grid->GetPointData()->SetActiveScalars(job.Array.c_str());
  return grid;
}

/// The mapper of a configuration; `what` gets the integrator's name (VTK's after the render).
vtkSmartPointer<vtkAbstractVolumeMapper> MakeMapper(const Job& job, vtkUnstructuredGrid* grid)
{
  if (job.Mode == "vtk")
  {
    vtkNew<BenchRayCastMapper> m;
    m->SetInputData(grid);
    m->SetNumberOfThreads(2);
    m->AutoAdjustSampleDistancesOff(); // one ray per pixel, as ours
    m->SetImageSampleDistance(1.0f);
    if (job.Integrator == "linear")
      m->SetRayIntegrator(vtkNew<vtkUnstructuredGridLinearRayIntegrator>());
    else if (job.Integrator == "partial")
      m->SetRayIntegrator(vtkNew<vtkUnstructuredGridPartialPreIntegration>());
    else if (job.Integrator == "preint")
      m->SetRayIntegrator(vtkNew<vtkUnstructuredGridPreIntegration>());
    return vtkSmartPointer<vtkAbstractVolumeMapper>(m.GetPointer());
  }
  vtkNew<vtkGatunStreamingRayCaster> m;
  m->SetNumberOfThreads(2);
  // A steady frame casts again, as VTK's ray caster does every render: the mapper would
  // otherwise draw its last image again for an unchanged scene.
  m->ReuseImageOff();
  if (job.Integrator.rfind("sampled", 0) == 0)
  {
    m->SetIntegratorToSampled();
    m->SetSampleDistance(std::atof(job.Integrator.c_str() + 7)); // "sampled<step>"
  }
  else if (job.Integrator == "exact")
  {
    m->SetIntegratorToExact();
  }
  if (grid)
  {
    m->SetInputData(grid);
  }
  else
  {
    m->SetFileName(job.Gtn.c_str());
  }
  return vtkSmartPointer<vtkAbstractVolumeMapper>(m.GetPointer());
}

void SetupWindow(const Job& job, vtkRenderWindow* window, vtkRenderer* renderer, vtkCamera* camera)
{
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  window->SetSize(job.Size, job.Size);
  window->AddRenderer(renderer);
  renderer->SetBackground(0, 0, 0);
  camera->SetPosition(job.Position);
  camera->SetFocalPoint(job.Focal);
  camera->SetViewUp(job.Up);
  camera->SetViewAngle(job.ViewAngle);
  camera->SetClippingRange(job.Near, job.Far);
  renderer->SetActiveCamera(camera); // never reset by the renderer
}

void PrintCounters(vtkGatunStreamingRayCaster* m)
{
  std::cout << " decoded=" << m->GetTetsDecoded() << " touched=" << m->GetTetsTouched()
            << " skipped=" << m->GetTetsSkipped() << " freed=" << m->GetTetsFreedAtOnce()
            << " forced=" << m->GetTetsForced() << " transparent=" << m->GetTetsTransparent()
            << " live=" << m->GetPeakLiveTets() << " rays=" << m->GetPeakRaysInFlight()
            << " bytes=" << m->GetPeakBytes() << " dropped=" << m->GetRaysDropped()
            << " engine_first=" << m->GetFirstPartialSeconds()
            << " engine_total=" << m->GetTotalSeconds();
}

void WriteSamples(const Job& job, const std::vector<unsigned char>& rgb)
{
  std::ifstream in(job.Samples + ".idx", std::ios::binary);
  std::vector<uint32_t> idx;
  uint32_t p;
  while (in.read(reinterpret_cast<char*>(&p), sizeof p))
  {
    idx.push_back(p);
  }
  std::ofstream out(job.Samples, std::ios::binary);
  for (uint32_t q : idx)
  {
    out.write(reinterpret_cast<const char*>(&rgb[size_t(q) * 3]), 3);
  }
}

void SaveImage(const std::vector<unsigned char>& rgb, int size, const std::string& path)
{
#ifdef GATUN_HAVE_OPENIMAGEIO
  std::vector<unsigned char> top(rgb.size());
  for (int j = 0; j < size; ++j) // the window's rows start at the bottom
  {
    std::copy_n(
      &rgb[size_t(size - 1 - j) * size * 3], size_t(size) * 3, &top[size_t(j) * size * 3]);
  }
  OIIO::ImageBuf buf(OIIO::ImageSpec(size, size, 3, OIIO::TypeDesc::UINT8), top.data());
  buf.write(path);
#else
  (void)rgb, (void)size, (void)path;
#endif
}

int Child(const Job& job)
{
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkCamera> camera;
  SetupWindow(job, window, renderer, camera);
  if (job.Mode == "baseline")
  {
    window->Render();
    std::cout << "hwm_kib=" << HighWaterKiB() << "\n";
    return 0;
  }
  vtkNew<vtkVolumeProperty> property;
  SetupProperty(job, property);
  ChildTimes times;
  times.T0 = Clock::now();
  vtkSmartPointer<vtkUnstructuredGrid> grid = job.Mode == "stream" ? nullptr : ReadAll(job);
  const double read = Since(times.T0);
  vtkSmartPointer<vtkAbstractVolumeMapper> mapper = MakeMapper(job, grid);
  vtkNew<vtkCallbackCommand> observer;
  Observe(mapper, &times, observer);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  renderer->AddVolume(volume);
  window->Render();
  const double first = Since(times.T0);
  const std::vector<unsigned char> image = Capture(window);
  auto* ours = vtkGatunStreamingRayCaster::SafeDownCast(mapper);
  // The first partial image: the first progress callback after the first finished ray.
  double partial = first;
  if (ours)
  {
    const double ray = times.Start + ours->GetFirstPartialSeconds();
    for (double t : times.Progress)
    {
      if (t >= ray)
      {
        partial = t;
        break;
      }
    }
  }
  std::ostringstream counters;
  if (ours)
  {
    auto* old = std::cout.rdbuf(counters.rdbuf());
    PrintCounters(ours);
    std::cout.rdbuf(old);
  }
  // Steady frames: the best of job.Repeat (the machine is shared; the best is the least disturbed).
  double second = 1e300;
  for (int k = 0; k < std::max(1, job.Repeat); ++k)
  {
    const auto t1 = Clock::now();
    window->Render();
    second = std::min(second, Since(t1));
  }
  WriteSamples(job, image);
  if (!job.Save.empty())
  {
    SaveImage(image, job.Size, job.Save + "_" + job.Mode + "_" + std::to_string(job.Size) + ".png");
  }
  auto* theirs = dynamic_cast<BenchRayCastMapper*>(mapper.GetPointer());
  std::cout << "read=" << read << " first=" << first << " second=" << second
            << " partial=" << partial << " hwm_kib=" << HighWaterKiB() << " integrator="
            << (theirs
                   ? theirs->IntegratorInUse()
                   : (ours->GetIntegrator() == vtkGatunStreamingRayCaster::SAMPLED ? "gatun-Sampled"
                                                                                   : "gatun-Exact"))
            << counters.str() << "\n";
  return 0;
}

// ------------------------------------------------------------------ the parent side
struct Result
{
  bool Ok = false;
  std::map<std::string, std::string> Values;
  std::vector<unsigned char> Rgb; // the sample pixels
  std::string Error;
  double Num(const std::string& k, double fallback = 0) const
  {
    auto it = Values.find(k);
    return it == Values.end() ? fallback : std::atof(it->second.c_str());
  }
};

Result Spawn(const Job& job)
{
  Result r;
  std::vector<std::string> words = job.Words();
  words.insert(words.begin(), { SelfPath(), "--child" });
  const ChildRun run = RunChild(words);
  if (!run.Started)
  {
    r.Error = run.Error;
    return r;
  }
  const std::string& out = run.Output;
  std::istringstream in(out);
  std::string word;
  while (in >> word)
  {
    const size_t eq = word.find('=');
    if (eq != std::string::npos)
    {
      r.Values[word.substr(0, eq)] = word.substr(eq + 1);
    }
  }
  r.Ok = run.ExitedZero && r.Values.count("hwm_kib");
  if (!r.Ok)
  {
    r.Error = "child failed (status " + std::to_string(run.Status) + "): " + out;
  }
  if (r.Ok && job.Mode != "baseline")
  {
    std::ifstream s(job.Samples, std::ios::binary);
    r.Rgb.assign(std::istreambuf_iterator<char>(s), std::istreambuf_iterator<char>());
  }
  return r;
}

/// A mesh ready to benchmark: the .gtn, the reference scene, the view.
struct Subject
{
  std::string Name, Gtn, Array;
  long long Tets = 0, Points = 0;
  double Bounds[6];
  double Range[2];
  std::unique_ptr<gatun::testing::ReferenceScene> Reference;
};

gatun::Mesh ToMesh(vtkUnstructuredGrid* grid)
{
  gatun::Mesh m;
  m.points.type = gatun::ScalarType::Float64;
  m.points.components = 3;
  m.points.bytes.resize(size_t(grid->GetNumberOfPoints()) * 3 * sizeof(double));
  double* xyz = m.points.data<double>();
  for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p)
  {
    grid->GetPoint(p, xyz + 3 * p);
  }
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* ids;
    grid->GetCells()->GetCellAtId(c, n, ids);
    for (int k = 0; k < 4; ++k)
    {
      m.tets.push_back(uint32_t(ids[k]));
    }
  }
  return m;
}

/// The grid with only its active point scalars, written as .gtn (original order kept).
bool Prepare(
  const std::string& name, vtkUnstructuredGrid* grid, const std::string& temp, Subject& s)
{
  vtkDataArray* scalars = grid->GetPointData()->GetScalars();
  if (!scalars || !scalars->GetName())
  {
    std::cerr << name << ": no named point scalars\n";
    return false;
  }
  vtkNew<vtkUnstructuredGrid> lean;
  lean->SetPoints(grid->GetPoints());
  lean->SetCells(grid->GetCellTypesArray(), grid->GetCells());
  lean->GetPointData()->SetScalars(scalars);
  s.Name = name;
  s.Array = scalars->GetName();
  s.Gtn = temp + "/render_" + name + ".gtn";
  vtkNew<vtkGatunWriter> writer;
  writer->SetInputData(lean);
  writer->SetFileName(s.Gtn.c_str());
  if (writer->Write() != 1)
  {
    std::cerr << name << ": cannot write " << s.Gtn << "\n";
    return false;
  }
  s.Tets = grid->GetNumberOfCells();
  s.Points = grid->GetNumberOfPoints();
  grid->GetBounds(s.Bounds);
  scalars->GetRange(s.Range);
  std::vector<double> values(size_t(s.Points));
  for (vtkIdType p = 0; p < s.Points; ++p)
  {
    values[size_t(p)] = scalars->GetComponent(p, 0);
  }
  s.Reference = std::make_unique<gatun::testing::ReferenceScene>(
    ToMesh(grid), values, gatun::testing::ScalarLocation::Points);
  return true;
}

/// The oblique view of the tests (VTK's caster misbehaves on axis-aligned views): azimuth 25,
/// elevation 35 degrees, the bounding sphere filling most of a 30-degree view.
Job ViewOf(const Subject& s, int size)
{
  Job job;
  job.Gtn = s.Gtn;
  job.Array = s.Array;
  job.Size = size;
  double c[3], r2 = 0;
  for (int k = 0; k < 3; ++k)
  {
    c[k] = 0.5 * (s.Bounds[2 * k] + s.Bounds[2 * k + 1]);
    r2 += 0.25 * std::pow(s.Bounds[2 * k + 1] - s.Bounds[2 * k], 2);
  }
  const double radius = std::sqrt(r2), az = 25 * M_PI / 180, el = 35 * M_PI / 180;
  const double dist = radius / std::sin(15 * M_PI / 180) / 1.3;
  const double dir[3] = { std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el) };
  const double up[3] = { -std::sin(el) * std::sin(az), std::cos(el), -std::sin(el) * std::cos(az) };
  for (int k = 0; k < 3; ++k)
  {
    job.Focal[k] = c[k];
    job.Position[k] = c[k] + dist * dir[k];
    job.Up[k] = up[k];
  }
  job.Near = std::max(1e-3 * radius, dist - 1.01 * radius);
  job.Far = dist + 1.01 * radius;
  job.Range[0] = s.Range[0];
  job.Range[1] = s.Range[1];
  job.UnitDistance = 2 * radius / 40; // a diagonal is 40 unit distances
  return job;
}

/// The reference at the sample pixels, premultiplied RGBA (4 per sample).
std::vector<double> ReferenceAt(
  const Subject& s, const Job& job, const std::vector<uint32_t>& samples)
{
  const gatun::Camera cam = EngineCamera(job);
  const gatun::TransferFunction tf = EngineTransferFunction(job);
  const auto& scene = *s.Reference;
  // Bin: each tetrahedron goes to the sample pixels its screen box (plus a pixel) covers.
  std::map<uint32_t, size_t> slot;
  for (size_t k = 0; k < samples.size(); ++k)
  {
    slot[samples[k]] = k;
  }
  const int stride = samples.size() > 1 ? int(samples[1] - samples[0]) : 1;
  const int first = int(samples.empty() ? 0 : samples[0] % uint32_t(job.Size));
  std::vector<std::vector<uint32_t>> bins(samples.size());
  double f[3], rr[3], u[3];
  gatun::testing::cameraFrame(cam, f, rr, u);
  const double tanHalf = std::tan(0.5 * cam.viewAngle * M_PI / 180);
  const double* o = scene.localOrigin();
  for (uint32_t t = 0; t < scene.tetCount(); ++t)
  {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    bool behind = false;
    for (int k = 0; k < 4; ++k)
    {
      const auto& v = scene.vertex(t, k);
      double rel[3];
      for (int q = 0; q < 3; ++q)
      {
        rel[q] = v[q] + o[q] - cam.position[q];
      }
      const double depth = rel[0] * f[0] + rel[1] * f[1] + rel[2] * f[2];
      behind |= !(depth > 0);
      const double x = (rel[0] * rr[0] + rel[1] * rr[1] + rel[2] * rr[2]) / (depth * tanHalf);
      const double y = (rel[0] * u[0] + rel[1] * u[1] + rel[2] * u[2]) / (depth * tanHalf);
      x0 = std::min(x0, (x + 1) * 0.5 * job.Size - 1);
      x1 = std::max(x1, (x + 1) * 0.5 * job.Size + 1);
      y0 = std::min(y0, (y + 1) * 0.5 * job.Size - 1);
      y1 = std::max(y1, (y + 1) * 0.5 * job.Size + 1);
    }
    if (behind)
    {
      x0 = y0 = 0;
      x1 = y1 = job.Size;
    }
    const int i0 = std::max(0, int(std::ceil((x0 - 0.5 - first) / stride)));
    const int j0 = std::max(0, int(std::ceil((y0 - 0.5 - first) / stride)));
    for (int j = j0; first + j * stride <= std::min(y1, double(job.Size - 1)); ++j)
    {
      for (int i = i0; first + i * stride <= std::min(x1, double(job.Size - 1)); ++i)
      {
        auto it = slot.find(
          uint32_t(first + j * stride) * uint32_t(job.Size) + uint32_t(first + i * stride));
        if (it != slot.end())
        {
          bins[it->second].push_back(t);
        }
      }
    }
  }
  std::vector<double> out(samples.size() * 4, 0.0);
  std::atomic<size_t> next{ 0 };
  auto worker = [&]
  {
    for (size_t k = next++; k < samples.size(); k = next++)
    {
      const int i = int(samples[k] % uint32_t(job.Size)), j = int(samples[k] / uint32_t(job.Size));
      const auto pieces =
        scene.pieces(gatun::rayForPixel(cam, i, j), bins[k].data(), bins[k].size());
      const gatun::testing::RefRgba c = gatun::testing::integratePieces(tf, pieces);
      out[4 * k] = double(c.r);
      out[4 * k + 1] = double(c.g);
      out[4 * k + 2] = double(c.b);
      out[4 * k + 3] = double(c.a);
    }
  };
  std::thread helper(worker);
  worker();
  helper.join();
  return out;
}

struct Error
{
  double Max = 0, Rms = 0; // in levels of 1/255, over the covered samples' RGB channels
  long Covered = 0;
  bool NaN = false;
};

/// 8-bit pixels against the reference rounded to 8 bits (what a perfect renderer would show).
Error Compare8(const std::vector<unsigned char>& rgb, const std::vector<double>& ref)
{
  Error e;
  double sum = 0;
  for (size_t k = 0; k * 4 < ref.size() && k * 3 + 2 < rgb.size(); ++k)
  {
    if (!(ref[4 * k + 3] > 0.5 / 255))
    {
      continue;
    }
    ++e.Covered;
    for (int c = 0; c < 3; ++c)
    {
      const double d = std::abs(double(rgb[3 * k + c]) - double(gatun::toByte(ref[4 * k + c])));
      e.Max = std::max(e.Max, d);
      sum += d * d;
    }
  }
  e.Rms = e.Covered ? std::sqrt(sum / (3.0 * e.Covered)) : 0;
  return e;
}

/// A float engine image against the float reference, in levels of 1/255 (the chart).
Error CompareFloat(
  const gatun::Image& image, const std::vector<uint32_t>& samples, const std::vector<double>& ref)
{
  Error e;
  double sum = 0;
  for (size_t k = 0; k < samples.size(); ++k)
  {
    if (!(ref[4 * k + 3] > 0.5 / 255))
    {
      continue;
    }
    ++e.Covered;
    for (int c = 0; c < 3; ++c)
    {
      const double v = image.rgba[size_t(samples[k]) * 4 + c];
      e.NaN |= std::isnan(v);
      const double d = 255.0 * std::abs(v - ref[4 * k + c]);
      e.Max = std::max(e.Max, d);
      sum += d * d;
    }
  }
  e.Rms = e.Covered ? std::sqrt(sum / (3.0 * e.Covered)) : 0;
  return e;
}

// ------------------------------------------------------------------ the tables
struct Row
{
  int Size = 0;
  std::string Config;
  Result R;
  Error E;
  bool Skipped = false;
  std::string Note;
};

const char* kConfigNames[][2] = { { "vtk", "(i) decode+VTK" }, { "mapper", "(ii) decode+ours" },
  { "stream", "(iii) stream .gtn" } };

std::string ConfigLabel(const std::string& c)
{
  for (const auto& n : kConfigNames)
  {
    if (c == n[0])
    {
      return n[1];
    }
  }
  return c;
}

std::string Ratio(double ours, double base)
{
  return base > 0 && ours > 0 ? Fmt(base / ours, 2) + "x" : "-";
}

void PrintHeader()
{
  std::cout << std::left << std::setw(6) << "size" << std::setw(19) << "configuration" << std::right
            << std::setw(9) << "frame1 s" << std::setw(9) << "steady s" << std::setw(10)
            << "partial s" << std::setw(10) << "peak MiB" << std::setw(8) << "B/tet"
            << std::setw(13) << "err max/RMS" << std::setw(8) << "live %" << std::setw(10)
            << "skipped %" << std::setw(9) << "freed %" << std::setw(9) << "transp %"
            << std::setw(10) << "peak rays" << std::setw(11) << "engine MiB"
            << "  "
            << "vs (i): steady / 1st / mem"
            << "\n";
}

void PrintRow(const Subject& s, const Row& row, const Row* base, double baselineMiB)
{
  std::cout << std::left << std::setw(6) << (std::to_string(row.Size) + "^2") << std::setw(19)
            << ConfigLabel(row.Config) << std::right;
  if (row.Skipped || !row.R.Ok)
  {
    std::cout << "  " << (row.Skipped ? row.Note : "failed: " + row.R.Error) << "\n";
    return;
  }
  const Result& r = row.R;
  const double peak = r.Num("hwm_kib") / 1024.0 - baselineMiB;
  const double T = double(s.Tets);
  const bool ours = row.Config != "vtk";
  auto pct = [&](const std::string& k) { return ours ? Fmt(100.0 * r.Num(k) / T, 1) : "-"; };
  std::cout << std::setw(9) << Fmt(r.Num("first"), 3) << std::setw(9) << Fmt(r.Num("second"), 3)
            << std::setw(10) << Fmt(r.Num("partial"), 3) << std::setw(10) << Fmt(peak, 1)
            << std::setw(8) << Fmt(peak * 1048576.0 / T, 0) << std::setw(13)
            << (Fmt(row.E.Max, 0) + "/" + Fmt(row.E.Rms, 2)) << std::setw(8) << pct("live")
            << std::setw(10) << pct("skipped") << std::setw(9) << pct("freed") << std::setw(9)
            << pct("transparent") << std::setw(10)
            << (ours ? std::to_string((long long)r.Num("rays")) : "-") << std::setw(11)
            << (ours ? Fmt(r.Num("bytes") / 1048576.0, 1) : "-");
  if (base && base != &row && base->R.Ok)
  {
    const double basePeak = base->R.Num("hwm_kib") / 1024.0 - baselineMiB;
    std::cout << "  "
              << (Ratio(r.Num("second"), base->R.Num("second")) + " / " +
                   Ratio(r.Num("partial"), base->R.Num("first")) + " / " +
                   Fmt(basePeak > 0 ? peak / basePeak : 0, 2));
  }
  std::cout << "\n";
}

struct Settings
{
  // Temp: the meshes, .gtn files and the reference samples cache (default: a directory under
  // /tmp, never the working directory, which may be a checkout).
  std::string Combustor, Temp = "/tmp/gatun-render-benchmark", Chart, ChartMesh;
  std::vector<std::string> Meshes;
  std::vector<int> Sizes = { 128, 256, 512, 1024 };
  std::vector<std::string> Configs = { "vtk", "mapper", "stream" };
  int Samples = 2500, ChartSize = 256, Repeat = 3;
  int Rounds = 0, RoundsSize = 512; // --rounds: alternating (i) / (iii) at one size
  int EngineFrames = 0; // --engine-frames: only that many core-engine frames (for profilers)
  int EngineThreads = 2; // --engine-threads: their threads
  double VtkLimit = 60; // seconds per VTK frame beyond which larger sizes are skipped
  bool Check = false;   // the smoke run: fail on insane figures
  std::string Save;     // prefix for PNGs of every configuration's first frame (debugging)
};

const Row* Find(const std::vector<Row>& rows, int size, const std::string& config)
{
  for (const Row& r : rows)
  {
    if (r.Size == size && r.Config == config && r.R.Ok)
    {
      return &r;
    }
  }
  return nullptr;
}

void PrintTargets(const Subject& s, const std::vector<Row>& rows, double baselineMiB)
{
  const Row* vtk = Find(rows, 512, "vtk");
  const Row* stream = Find(rows, 512, "stream");
  if (!vtk || !stream)
  {
    return;
  }
  const double vPeak = vtk->R.Num("hwm_kib") / 1024.0 - baselineMiB;
  const double sPeak = stream->R.Num("hwm_kib") / 1024.0 - baselineMiB;
  std::cout << "targets at 512^2 (" << s.Name
            << "): steady frame >= 2x (i): " << Ratio(stream->R.Num("second"), vtk->R.Num("second"))
            << "; first image sooner than (i)'s read + first frame: "
            << Fmt(stream->R.Num("partial"), 3) << " s vs " << Fmt(vtk->R.Num("first"), 3)
            << " s; peak memory <= 1/3 of (i): " << Fmt(vPeak > 0 ? sPeak / vPeak : 0, 2)
            << "; error max <= 1/255, RMS <= 0.25/255: " << Fmt(stream->E.Max, 0) << "/"
            << Fmt(stream->E.Rms, 2) << "; peak live tetrahedra "
            << Fmt(100.0 * stream->R.Num("live") / double(s.Tets), 1) << "% of all\n";
}

/// Writes the sample pixel indices next to the sample file the children fill.
std::string SampleFile(const Settings& set, const std::vector<uint32_t>& samples)
{
  const std::string path = set.Temp + "/render_samples.rgb";
  std::ofstream out(path + ".idx", std::ios::binary);
  out.write(reinterpret_cast<const char*>(samples.data()), std::streamsize(samples.size() * 4));
  return path;
}

std::vector<Row> BenchmarkSubject(
  const Settings& set, const Subject& s, std::map<int, double>& baselines)
{
  std::vector<Row> rows;
  double vtkFrame = 0;
  for (int size : set.Sizes)
  {
    Job job = ViewOf(s, size);
    job.Repeat = set.Repeat;
    job.Save = set.Save.empty() ? "" : set.Save + "_" + s.Name;
    const std::vector<uint32_t> samples = SamplePixels(size, set.Samples);
    job.Samples = SampleFile(set, samples);
    const auto t0 = Clock::now();
    const std::vector<double> ref = ReferenceAt(s, job, samples);
    std::cout << "  " << s.Name << " " << size << "^2: reference at " << samples.size()
              << " sample pixels in " << Fmt(Since(t0), 1) << " s" << std::endl;
    if (!baselines.count(size))
    {
      Job b = job;
      b.Mode = "baseline";
      const Result br = Spawn(b);
      baselines[size] = br.Ok ? br.Num("hwm_kib") / 1024.0 : 0;
    }
    for (const std::string& config : set.Configs)
    {
      Row row;
      row.Size = size;
      row.Config = config;
      // VTK's frames grow with the pixels: predict from the last size and skip beyond the limit.
      if (config == "vtk" && vtkFrame * 4 > set.VtkLimit)
      {
        row.Skipped = true;
        row.Note = "skipped: predicted " + Fmt(vtkFrame * 4, 0) + " s/frame > " +
          Fmt(set.VtkLimit, 0) + " s";
        rows.push_back(row);
        continue;
      }
      job.Mode = config;
      row.R = Spawn(job);
      row.E = Compare8(row.R.Rgb, ref);
      if (config == "vtk" && row.R.Ok)
      {
        vtkFrame = row.R.Num("second");
      }
      std::cout << "    " << ConfigLabel(config) << ": "
                << (row.R.Ok ? "frame 1 " + Fmt(row.R.Num("first"), 3) + " s, steady " +
                         Fmt(row.R.Num("second"), 3) + " s, " + row.R.Values["integrator"]
                             : row.R.Error)
                << std::endl;
      rows.push_back(row);
    }
  }
  return rows;
}

void PrintSubject(const Subject& s, const std::vector<Row>& rows, std::map<int, double>& baselines)
{
  std::cout << "\n"
            << s.Name << ": " << s.Tets << " tetrahedra, " << s.Points << " points, point scalar '"
            << s.Array << "'";
  struct stat st;
  if (::stat(s.Gtn.c_str(), &st) == 0)
  {
    std::cout << ", .gtn " << st.st_size << " bytes";
  }
  std::cout << "\n";
  PrintHeader();
  for (const Row& row : rows)
  {
    const Row* base = nullptr;
    for (const Row& b : rows)
    {
      if (b.Size == row.Size && b.Config == "vtk")
      {
        base = &b;
      }
    }
    PrintRow(s, row, base, baselines[row.Size]);
  }
  for (const Row& row : rows)
  {
    if (row.Config == "vtk" && row.R.Ok)
    {
      std::cout << "(i) integrator: " << row.R.Values.at("integrator")
                << " (VTK's own choice for point scalars), 2 threads\n";
      break;
    }
  }
  for (const Row& row : rows)
  {
    if (row.Config != "vtk" && row.R.Ok && row.R.Num("dropped") != 0)
    {
      std::cout << "WARNING: " << row.R.Num("dropped") << " rays dropped at " << row.Size << "^2 ("
                << row.Config << ")\n";
    }
  }
  PrintTargets(s, rows, baselines[512]);
}

// ------------------------------------------------------------------ speed versus error
struct ChartPoint
{
  std::string Series, Label;
  double Seconds = 0;
  Error E;
  ChartPoint(const std::string& series, const std::string& label)
    : Series(series)
    , Label(label)
  {
  }
};

/// One frame of the core engine streaming the .gtn bytes (what the mapper runs, without the
/// window); the stream is opened again each time, as the mapper does every frame, taking the
/// sections decompressed whole at open from `sections` (the mapper keeps one per file).
gatun::Status EngineRender(const Subject& s, const Job& job, const gatun::RenderOptions& options,
  const std::vector<uint8_t>& bytes, gatun::SectionCache& sections, gatun::Image& image,
  gatun::RenderCounters* counters = nullptr)
{
  gatun::StreamOptions so;
  so.pointArrays = { s.Array };
  so.vertexOrder = false; // as renderFile, which the mapper calls, opens it: the shape only
  so.sections = &sections;
  gatun::TetStream stream;
  gatun::Status st = stream.open(bytes.data(), bytes.size(), so);
  if (st)
  {
    st = gatun::renderStream(stream, gatun::ScalarSelection{}, EngineCamera(job),
      EngineTransferFunction(job), options, image, counters);
  }
  if (!st)
  {
    std::cerr << "engine: " << st.message() << "\n";
  }
  return st;
}

/// The best of three engine frames with this integrator, 2 threads.
bool EngineFrame(const Subject& s, const Job& job, gatun::Integrator integrator, double step,
  const std::vector<uint8_t>& bytes, gatun::Image& image, double& seconds)
{
  gatun::RenderOptions options;
  options.integrator = integrator;
  options.sampleDistance = step;
  options.threads = 2;
  seconds = 1e300;
  gatun::SectionCache sections;
  for (int repeat = 0; repeat < 3; ++repeat) // best of three: the machine is shared
  {
    const auto t0 = Clock::now();
    if (!EngineRender(s, job, options, bytes, sections, image))
    {
      return false;
    }
    seconds = std::min(seconds, Since(t0));
  }
  return true;
}

std::vector<ChartPoint> ChartPoints(const Settings& set, const Subject& s)
{
  Job job = ViewOf(s, set.ChartSize);
  const std::vector<uint32_t> samples = SamplePixels(set.ChartSize, set.Samples);
  job.Samples = SampleFile(set, samples);
  const std::vector<double> ref = ReferenceAt(s, job, samples);
  std::vector<uint8_t> bytes;
  gatun::readFile(s.Gtn, bytes);
  std::vector<ChartPoint> points;
  gatun::Image image;
  ChartPoint exact("Exact", "exact");
  if (EngineFrame(s, job, gatun::Integrator::Exact, 0, bytes, image, exact.Seconds))
  {
    exact.E = CompareFloat(image, samples, ref);
    points.push_back(exact);
  }
  for (double f : { 2.0, 1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125 })
  {
    ChartPoint p("Sampled", "step " + Fmt(f, f < 0.1 ? 3 : 2) + "u");
    if (EngineFrame(
          s, job, gatun::Integrator::Sampled, f * job.UnitDistance, bytes, image, p.Seconds))
    {
      p.E = CompareFloat(image, samples, ref);
      points.push_back(p);
    }
  }
  // VTK's integrators on the same view (steady frame; 8-bit error: VTK has no float output).
  for (const char* integrator : { "preint", "linear", "partial" })
  {
    job.Mode = "vtk";
    job.Integrator = integrator;
    const Result r = Spawn(job);
    if (r.Ok)
    {
      ChartPoint p("VTK", std::string("VTK ") + integrator);
      p.Seconds = r.Num("second");
      p.E = Compare8(r.Rgb, ref);
      points.push_back(p);
    }
  }
  return points;
}

void PrintChart(const std::vector<ChartPoint>& points, const Subject& s, int size)
{
  std::cout << "\nSpeed versus error, " << s.Name << " at " << size << "^2 (u = unit distance; "
            << "error vs the float64 reference over covered sample pixels, levels of 1/255; "
               "engine: float image, one frame, 2 threads, best of 3; VTK: 8-bit window, steady "
               "frame, 2 threads)\n";
  std::cout << std::left << std::setw(20) << "integrator" << std::right << std::setw(10)
            << "seconds" << std::setw(12) << "max err" << std::setw(12) << "RMS err"
            << "\n";
  for (const ChartPoint& p : points)
  {
    std::cout << std::left << std::setw(20) << p.Label << std::right << std::setw(10)
              << Fmt(p.Seconds, 3) << std::setw(12) << Fmt(p.E.Max, 3) << std::setw(12)
              << Fmt(p.E.Rms, 4) << (p.E.NaN ? "  NaN!" : "") << "\n";
  }
  // The better default: the faster of Exact and the cheapest sampled step that meets the
  // accuracy targets (max <= 1/255, RMS <= 0.25/255).
  const ChartPoint* exact = nullptr;
  const ChartPoint* sampled = nullptr;
  for (const ChartPoint& p : points)
  {
    if (p.Series == "Exact")
      exact = &p;
    else if (p.Series == "Sampled" && p.E.Max <= 1 && p.E.Rms <= 0.25 &&
      (!sampled || p.Seconds < sampled->Seconds))
      sampled = &p;
  }
  if (exact)
  {
    std::cout << "default integrator: "
              << (sampled && sampled->Seconds < exact->Seconds
                     ? "Sampled (" + sampled->Label + ") meets the targets faster than Exact"
                     : std::string("Exact: no sampled step meets the accuracy targets faster (") +
                       (sampled ? "cheapest that does: " + sampled->Label + ", " +
                             Fmt(sampled->Seconds, 3) + " s"
                                : "none does") +
                       ")")
              << "\n";
  }
}

#ifdef GATUN_HAVE_OPENIMAGEIO
/// Log-log chart: x = RMS error (levels of 1/255; below 1e-4 drawn at 1e-4), y = seconds per
/// frame, ticks at 1, 2 and 5 of each decade (more when the times span less than one).
bool WriteChart(
  const std::vector<ChartPoint>& points, const std::string& title, const std::string& path)
{
  constexpr int W = 900, H = 640, L = 90, R = 200, T = 70, B = 70;
  constexpr double kFloor = 1e-4;
  OIIO::ImageBuf buf(OIIO::ImageSpec(W, H, 3, OIIO::TypeDesc::UINT8));
  const float white[3] = { 1, 1, 1 }, black[3] = { 0, 0, 0 }, grey[3] = { 0.85f, 0.85f, 0.85f };
  OIIO::ImageBufAlgo::fill(buf, white);
  double ex0 = 1e300, ex1 = -1e300, ey0 = 1e300, ey1 = -1e300;
  for (const ChartPoint& p : points)
  {
    const double e = std::log10(std::max(p.E.Rms, kFloor));
    ex0 = std::min(ex0, std::floor(e));
    ex1 = std::max(ex1, std::ceil(e + 1e-9));
    ey0 = std::min(ey0, std::log10(p.Seconds) - 0.05);
    ey1 = std::max(ey1, std::log10(p.Seconds) + 0.05);
  }
  auto X = [&](double e)
  { return L + int((std::log10(std::max(e, kFloor)) - ex0) / (ex1 - ex0) * (W - L - R)); };
  auto Y = [&](double s) { return H - B - int((std::log10(s) - ey0) / (ey1 - ey0) * (H - T - B)); };
  const std::string font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  const std::string f = ::access(font.c_str(), R_OK) == 0 ? font : "";
  auto text = [&](int x, int y, const std::string& s, int size = 15)
  { OIIO::ImageBufAlgo::render_text(buf, x, y, s, size, f, black); };
  for (double d = ex0; d <= ex1 + 1e-9; d += 1)
  {
    OIIO::ImageBufAlgo::render_line(buf, X(std::pow(10, d)), T, X(std::pow(10, d)), H - B, grey);
    text(X(std::pow(10, d)) - 18, H - B + 22, (d == ex0 ? "<=1e" : "1e") + std::to_string(int(d)));
  }
  // Less than a decade of times (the usual case): finer ticks, so that some are drawn.
  const std::vector<double> marks =
    ey1 - ey0 < 1 ? std::vector<double>{ 1, 1.2, 1.5, 2, 3, 5, 7 } : std::vector<double>{ 1, 2, 5 };
  for (int d = int(std::floor(ey0)); d <= int(std::ceil(ey1)); ++d)
  {
    for (double m : marks)
    {
      const double v = m * std::pow(10.0, d);
      if (std::log10(v) < ey0 || std::log10(v) > ey1)
      {
        continue;
      }
      OIIO::ImageBufAlgo::render_line(buf, L, Y(v), W - R, Y(v), grey);
      std::ostringstream label;
      label << v;
      text(L - 60, Y(v) + 5, label.str() + " s");
    }
  }
  OIIO::ImageBufAlgo::render_box(buf, L, T, W - R, H - B, black);
  text(L, 28, title, 17);
  text(L, 55, "seconds per frame (log)");
  text((L + W - R) / 2 - 200, H - 20, "RMS error vs the float64 reference, levels of 1/255 (log)");
  const std::map<std::string, std::array<float, 3>> colours = { { "Exact", { 0.8f, 0.1f, 0.1f } },
    { "Sampled", { 0.1f, 0.3f, 0.8f } }, { "VTK", { 0.1f, 0.6f, 0.2f } } };
  int legend = T + 10;
  for (const auto& c : colours)
  {
    OIIO::ImageBufAlgo::render_box(
      buf, W - R + 15, legend, W - R + 25, legend + 10, c.second, true);
    text(W - R + 32, legend + 10, c.first);
    legend += 22;
  }
  for (const ChartPoint& p : points)
  {
    const int x = X(p.E.Rms), y = Y(p.Seconds);
    OIIO::ImageBufAlgo::render_box(buf, x - 4, y - 4, x + 4, y + 4, colours.at(p.Series), true);
    text(x + 7, y - 6, p.Label, 12);
  }
  return buf.write(path);
}
#endif

/// The smoke run's checks: every figure is there and sane (nothing about speed).
int SanityProblems(const Subject& s, const std::vector<Row>& rows, std::map<int, double>& baselines)
{
  int problems = 0;
  auto check = [&](bool ok, const std::string& what)
  {
    if (!ok)
    {
      std::cout << "SANITY: " << s.Name << ": " << what << "\n";
      ++problems;
    }
  };
  for (const Row& row : rows)
  {
    if (row.Skipped)
      continue;
    const std::string where = std::to_string(row.Size) + "^2 " + row.Config;
    const Result& r = row.R;
    check(r.Ok, where + " ran");
    check(r.Num("first") > 0 && r.Num("second") > 0 && r.Num("partial") > 0 &&
        r.Num("partial") <= r.Num("first"),
      where + " times are positive, partial <= frame 1");
    check(r.Num("hwm_kib") / 1024.0 > baselines[row.Size], where + " peak above the baseline");
    check(row.E.Covered > 0, where + " the mesh covers sample pixels");
    if (row.Config == "vtk")
      continue;
    check(r.Num("decoded") == double(s.Tets), where + " every tetrahedron decoded");
    check(r.Num("touched") + r.Num("skipped") == r.Num("decoded"),
      where + " touched + skipped = decoded");
    check(r.Num("live") > 0 && r.Num("live") <= double(s.Tets),
      where + " peak live tetrahedra in (0, all]");
    check(r.Num("dropped", -1) == 0, where + " no rays dropped");
    check(row.E.Max <= 1, where + " within 1/255 of the reference");
  }
  return problems;
}

// ------------------------------------------------------------------ main
/// --rounds: (i) then (iii) in turn, each in its own child, `Rounds` times at one size, and the
/// median of the rounds' ratios. The machine's speed drifts over minutes (a virtual machine):
/// one table's ratio can be off by a third, while a round's two figures are seconds apart.
void PrintRounds(const Settings& set, const Subject& s)
{
  Job job = ViewOf(s, set.RoundsSize);
  job.Repeat = set.Repeat;
  job.Samples = SampleFile(set, SamplePixels(set.RoundsSize, set.Samples));
  std::cout << "\n" << s.Name << ", " << set.RoundsSize << "^2: " << set.Rounds
            << " rounds of (i) then (iii), steady frame (best of " << set.Repeat << ") each\n"
            << "round   (i) VTK s  (iii) ours s   ratio\n";
  std::cout << std::right;
  std::vector<double> ratios;
  for (int r = 1; r <= set.Rounds; ++r)
  {
    job.Mode = "vtk";
    const Result v = Spawn(job);
    job.Mode = "stream";
    const Result o = Spawn(job);
    if (!v.Ok || !o.Ok)
    {
      std::cout << std::setw(5) << r << "   failed: " << (v.Ok ? o.Error : v.Error) << "\n";
      continue;
    }
    const double a = v.Num("second"), b = o.Num("second");
    ratios.push_back(b > 0 ? a / b : 0);
    std::cout << std::setw(5) << r << std::setw(12) << Fmt(a, 3) << std::setw(14) << Fmt(b, 3)
              << std::setw(9) << Fmt(ratios.back(), 2) << "x\n";
  }
  if (ratios.empty())
    return;
  std::sort(ratios.begin(), ratios.end());
  const size_t n = ratios.size();
  const double median = n % 2 ? ratios[n / 2] : 0.5 * (ratios[n / 2 - 1] + ratios[n / 2]);
  std::cout << "steady frame, (i) / (iii): median " << Fmt(median, 2) << "x of " << n
            << " rounds (" << Fmt(ratios.front(), 2) << "x to " << Fmt(ratios.back(), 2)
            << "x); the issue's target, at 512^2 on 1M tetrahedra: >= 2x\n";
}

double ProcessCpuSeconds()
{
  timespec t{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

/// --engine-frames N: N frames of the core engine streaming the .gtn at --rounds-size, on
/// --engine-threads threads (2), in this process and with no window, each frame's time and
/// counters printed: what a profiler (perf record) should watch, without VTK's start-up or the
/// child processes. False when a frame failed.
bool PrintEngineFrames(const Settings& set, const Subject& s)
{
  const Job job = ViewOf(s, set.RoundsSize);
  std::vector<uint8_t> bytes;
  gatun::readFile(s.Gtn, bytes);
  // The sequential floor of a frame: decoding the stream alone, reading what the casters
  // copy of every tetrahedron (its positions and scalars), on one thread; best of 3.
  gatun::StreamOptions so;
  so.pointArrays = { s.Array };
  so.vertexOrder = false; // what a frame decodes
  double decodeSeconds = 1e300, sum = 0;
  for (int k = 0; k < 3; ++k)
  {
    gatun::TetStream stream;
    gatun::StreamTet t;
    const auto t0 = Clock::now();
    if (stream.open(bytes.data(), bytes.size(), so))
      while (stream.next(t))
        for (int q = 0; q < 4; ++q)
        {
          double p[3];
          stream.position(t.v[q], p);
          sum += p[0] + stream.pointValue(0, t.v[q]);
        }
    decodeSeconds = std::min(decodeSeconds, Since(t0));
  }
  std::cout << s.Name << ": decoding alone " << Fmt(decodeSeconds, 3) << " s (1 thread, best of 3"
            << (std::isfinite(sum) ? "" : ", non-finite") << ")\n";
  std::cout << s.Name << ", " << set.RoundsSize << "^2, engine frames (" << set.EngineThreads
            << " threads):\n";
  gatun::RenderOptions options;
  options.threads = set.EngineThreads;
  gatun::SectionCache sections; // (frame 1 fills it, as the mapper's first frame does)
  for (int f = 0; f < set.EngineFrames; ++f)
  {
    gatun::Image image;
    gatun::RenderCounters c;
    const auto t0 = Clock::now();
    const double cpu0 = ProcessCpuSeconds();
    if (!EngineRender(s, job, options, bytes, sections, image, &c))
    {
      return false;
    }
    const double wall = Since(t0), cpu = ProcessCpuSeconds() - cpu0;
    std::cout << "  frame " << f + 1 << ": " << Fmt(wall, 3) << " s, CPU " << Fmt(cpu, 3)
              << " s (" << Fmt(cpu / wall, 2) << " cores busy), " << c.pieces
              << " pieces, " << c.segments << " segments, " << c.tetsTouched << " tetrahedra touched\n";
  }
  return true;
}

bool ParseArgs(int argc, char* argv[], Settings& set, bool& quick)
{
  auto list = [](const std::string& v)
  {
    std::vector<std::string> out;
    std::stringstream in(v);
    std::string item;
    while (std::getline(in, item, ','))
    {
      out.push_back(item);
    }
    return out;
  };
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "--combustor" && more)
      set.Combustor = argv[++i];
    else if (a == "--mesh" && more)
      set.Meshes.push_back(argv[++i]);
    else if (a == "--sizes" && more)
    {
      set.Sizes.clear();
      for (const std::string& v : list(argv[++i]))
        set.Sizes.push_back(std::atoi(v.c_str()));
    }
    else if (a == "--configs" && more)
      set.Configs = list(argv[++i]);
    else if (a == "--samples" && more)
      set.Samples = std::max(1, std::atoi(argv[++i]));
    else if (a == "--temp" && more)
      set.Temp = argv[++i];
    else if (a == "--repeat" && more)
      set.Repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--vtk-limit" && more)
      set.VtkLimit = std::atof(argv[++i]);
    else if (a == "--chart" && more)
      set.Chart = argv[++i];
    else if (a == "--chart-mesh" && more)
      set.ChartMesh = argv[++i];
    else if (a == "--chart-size" && more)
      set.ChartSize = std::atoi(argv[++i]);
    else if (a == "--rounds" && more)
      set.Rounds = std::max(0, std::atoi(argv[++i]));
    else if (a == "--rounds-size" && more)
      set.RoundsSize = std::atoi(argv[++i]);
    else if (a == "--engine-frames" && more)
      set.EngineFrames = std::max(1, std::atoi(argv[++i]));
    else if (a == "--engine-threads" && more)
      set.EngineThreads = std::max(1, std::atoi(argv[++i]));
    else if (a == "--quick")
      quick = true;
    else if (a == "--save-images" && more)
      set.Save = argv[++i];
    else if (a == "--check")
      set.Check = true;
    else
      return false;
  }
  return true;
}

bool LoadSubject(const std::string& name, const Settings& set, Subject& s)
{
  std::string error;
  bool missing = false;
  vtkSmartPointer<vtkUnstructuredGrid> grid = name == "combustor"
    ? gatuntest::LoadCombustor(set.Combustor, &missing, &error)
    : gatuntest::MakeMesh(name, set.Temp, &error);
  if (!grid)
  {
    std::cout << "(" << name << " left out: " << (missing ? "files missing" : error) << ")\n";
    return false;
  }
  return Prepare(name, grid, set.Temp, s);
}

std::string LoadAverage()
{
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

} // namespace

int main(int argc, char* argv[])
{
  if (argc >= 2 && std::string(argv[1]) == "--child")
  {
    Job job;
    for (int i = 2; i < argc; ++i)
    {
      if (!job.Parse(argv[i]))
      {
        std::cout << "error=bad-argument\n";
        return 2;
      }
    }
    return Child(job);
  }
  Settings set;
  bool quick = false;
  if (!ParseArgs(argc, argv, set, quick))
  {
    std::cerr
      << "usage: gatun_render_benchmark [--combustor DIR] [--mesh NAME]... [--sizes "
         "128,256,512,1024] [--configs vtk,mapper,stream] [--samples N] [--temp DIR] "
         "[--vtk-limit S] [--chart OUT.png] [--chart-mesh NAME] [--chart-size N] [--rounds N] "
         "[--rounds-size N] [--engine-frames N [--engine-threads N]] [--quick]\n";
    return 2;
  }
  if (quick)
  {
    set.Sizes = { 128 };
    set.Repeat = 1;
    if (set.Meshes.empty())
      set.Meshes = { "curv_small_f32" };
  }
  else if (set.Meshes.empty())
  {
    set.Meshes = { "curv_large_f32" };
    if (set.Combustor.empty())
      set.Combustor = GATUN_DEFAULT_COMBUSTOR_DIR;
  }
  if (!set.Combustor.empty())
    set.Meshes.insert(set.Meshes.begin(), "combustor");
  ::mkdir(set.Temp.c_str(), 0755);
  std::cout << "gatun_render_benchmark: " << std::thread::hardware_concurrency()
            << " hardware threads, load average " << LoadAverage() << std::endl;
  std::map<int, double> baselines;
  std::vector<std::pair<std::unique_ptr<Subject>, std::vector<Row>>> results;
  int problems = 0;
  for (const std::string& name : set.Meshes)
  {
    auto s = std::make_unique<Subject>();
    if (!LoadSubject(name, set, *s))
    {
      problems += name == "combustor" ? 0 : 1;
      continue;
    }
    if (set.EngineFrames > 0)
    {
      problems += PrintEngineFrames(set, *s) ? 0 : 1;
      std::remove(s->Gtn.c_str());
      continue;
    }
    std::vector<Row> rows = BenchmarkSubject(set, *s, baselines);
    for (const Row& r : rows)
      problems += !r.Skipped && !r.R.Ok ? 1 : 0;
    results.emplace_back(std::move(s), std::move(rows));
  }
  if (set.EngineFrames > 0)
  {
    return problems ? 1 : 0; // only the engine frames: no table
  }
  std::cout << "\nRendering benchmark (one child process per cell; wall-clock times: frame 1 "
               "once, steady the best of "
            << set.Repeat
            << "; "
               "peak MiB: VmHWM minus a child rendering an empty window of the same size";
  for (const auto& b : baselines)
    std::cout << ", " << b.first << "^2 " << Fmt(b.second, 0) << " MiB";
  std::cout << "; load average now " << LoadAverage() << ")\n";
  for (auto& r : results)
  {
    PrintSubject(*r.first, r.second, baselines);
    problems += set.Check ? SanityProblems(*r.first, r.second, baselines) : 0;
  }
  std::cout << "\nframe1: from nothing to the first image (read + decode for (i), (ii); (ii) "
               "also encodes the grid in memory); steady: later frames of the same view (best of "
               "--repeat); partial: first progress callback after a finished ray ((i): its first "
               "frame); err: 8-bit window vs the reference rounded to 8 bits, levels of 1/255, "
               "over covered sample pixels; live/skipped/freed/transp: % of all tetrahedra (peak "
               "alive at once; no ray walked through them; of those, freed right after their "
               "classification; zero opacity over their scalar range, never kept; summed over "
               "the passes when the image is rendered in slabs, so above 100% there); vs (i): (i)'s time / ours, (i)'s first frame / our first partial, "
               "our peak / (i)'s peak.\n";
  if (set.Rounds > 0)
  {
    for (auto& r : results)
      PrintRounds(set, *r.first);
  }
  if (!set.Chart.empty())
  {
    for (auto& r : results)
    {
      if (!set.ChartMesh.empty() ? r.first->Name == set.ChartMesh : &r == &results.front())
      {
        const std::vector<ChartPoint> points = ChartPoints(set, *r.first);
        PrintChart(points, *r.first, set.ChartSize);
#ifdef GATUN_HAVE_OPENIMAGEIO
        const bool ok = WriteChart(points,
          "Speed vs error: " + r.first->Name + ", " + std::to_string(set.ChartSize) +
            "^2, 2 threads",
          set.Chart);
        std::cout << (ok ? "chart written to " : "could not write the chart ") << set.Chart << "\n";
        problems += ok ? 0 : 1;
#else
        std::cout << "chart not written: built without OpenImageIO\n";
#endif
      }
    }
  }
  for (auto& r : results)
    std::remove(r.first->Gtn.c_str());
  return problems ? 1 : 0;
}
