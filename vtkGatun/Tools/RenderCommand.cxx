// gatun render: volume-render a .gtn file with the core engine, straight from the compressed
// bytes (no VTK pipeline, no render window, so no X server is needed).
//
//   gatun render IN.gtn OUT.png|OUT.exr [--size W H] [--azimuth A] [--elevation E]
//                [--array NAME] [--integrator exact|sampled] [--step S] [--alpha]
//                [--range LO HI] [--unit-distance U] [--threads N] [--max-ray-memory MIB]
//
// Camera: fitted to the file's bounds like vtkRenderer::ResetCamera (view angle 30 degrees,
// focal point at the centre of the bounds, looking down -z with +y up, at the distance where
// the bounding sphere fits the view), then rotated like vtkCamera::Azimuth(A) and
// Elevation(E) (the view up follows the elevation, as after OrthogonalizeViewUp).
// Transfer function: the array's range is not in the file's header, so the array is streamed
// once to find it (every tetrahedron's vertices or cells; NaNs ignored); --range skips that.
// A cool-to-warm colour ramp and an opacity rising linearly from 0 to 1 over the range, with a
// unit distance of the bounding-box diagonal / 50 (--unit-distance).
// Output: .png 8 bits, composited over black (RGB), or with --alpha RGBA with straight alpha;
// .exr float RGBA, premultiplied (OpenEXR's convention). Colours are rounded, not truncated.
#include "gatun/Gatun.h"
#include "gatun/Render.h"

#ifdef GATUN_HAVE_OPENIMAGEIO
#include <OpenImageIO/imageio.h>
#endif

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace
{
constexpr int RenderOk = 0;
constexpr int RenderError = 2;

int RenderFail(const std::string& file, const std::string& problem)
{
  std::cerr << "gatun: " << file << ": " << problem << "\n";
  return RenderError;
}

// Prints a usage problem; false, for the argument parser to return.
bool UsageFail(const std::string& problem)
{
  std::cerr << "gatun: render: " << problem << " (see gatun --help)\n";
  return false;
}

std::string LowerExtension(const std::string& path)
{
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool ParseDouble(const char* text, double& value)
{
  char* end = nullptr;
  value = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(value);
}

bool ParseInt(const char* text, int& value)
{
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || v < std::numeric_limits<int>::min() ||
    v > std::numeric_limits<int>::max())
  {
    return false;
  }
  value = static_cast<int>(v);
  return true;
}

struct RenderArguments
{
  std::string in, out, array;
  int width = 512, height = 512, threads = 2;
  double azimuth = 0, elevation = 0, step = 0, unitDistance = 0, maxRayMiB = 64;
  bool sampled = false, alpha = false, haveRange = false;
  double range[2] = { 0, 0 };
};

bool ParseRenderArguments(int argc, char** argv, RenderArguments& a)
{
  std::vector<std::string> files;
  for (int i = 2; i < argc; ++i)
  {
    const std::string opt = argv[i];
    auto need = [&](int n) {
      if (i + n >= argc)
      {
        UsageFail(opt + " needs " + std::to_string(n) + (n > 1 ? " values" : " value"));
        return false;
      }
      return true;
    };
    auto number = [&](int k, double& v) {
      if (!ParseDouble(argv[i + k], v))
      {
        UsageFail(opt + ": '" + argv[i + k] + "' is not a number");
        return false;
      }
      return true;
    };
    if (opt == "--size")
    {
      if (!need(2) || !ParseInt(argv[i + 1], a.width) || !ParseInt(argv[i + 2], a.height) ||
        a.width < 1 || a.height < 1 || a.width > 16384 || a.height > 16384)
      {
        if (i + 2 < argc)
        {
          UsageFail("--size needs two integers between 1 and 16384");
        }
        return false;
      }
      i += 2;
    }
    else if (opt == "--max-ray-memory")
    {
      if (!need(1) || !number(1, a.maxRayMiB))
      {
        return false;
      }
      if (!(a.maxRayMiB >= 0))
      {
        return UsageFail("--max-ray-memory must be 0 (no bound) or a number of MiB");
      }
      ++i;
    }
    else if (opt == "--azimuth" || opt == "--elevation" || opt == "--step" ||
      opt == "--unit-distance")
    {
      double v = 0;
      if (!need(1) || !number(1, v))
      {
        return false;
      }
      (opt == "--azimuth" ? a.azimuth
        : opt == "--elevation" ? a.elevation
        : opt == "--step" ? a.step
        : a.unitDistance) = v;
      if ((opt == "--step" || opt == "--unit-distance") && !(v > 0))
      {
        return UsageFail(opt + " must be positive");
      }
      i += 1;
    }
    else if (opt == "--range")
    {
      if (!need(2) || !number(1, a.range[0]) || !number(2, a.range[1]))
      {
        return false;
      }
      if (!(a.range[1] > a.range[0]))
      {
        return UsageFail("--range LO HI needs LO < HI");
      }
      a.haveRange = true;
      i += 2;
    }
    else if (opt == "--array")
    {
      if (!need(1))
      {
        return false;
      }
      a.array = argv[++i];
    }
    else if (opt == "--integrator")
    {
      if (!need(1))
      {
        return false;
      }
      const std::string v = argv[++i];
      if (v != "exact" && v != "sampled")
      {
        return UsageFail("--integrator must be exact or sampled, not '" + v + "'");
      }
      a.sampled = v == "sampled";
    }
    else if (opt == "--threads")
    {
      if (!need(1) || !ParseInt(argv[i + 1], a.threads) || a.threads < 1 || a.threads > 64)
      {
        if (i + 1 < argc)
        {
          UsageFail("--threads needs an integer between 1 and 64");
        }
        return false;
      }
      ++i;
    }
    else if (opt == "--alpha")
    {
      a.alpha = true;
    }
    else if (opt.rfind("--", 0) == 0)
    {
      return UsageFail("unknown option '" + opt + "'");
    }
    else
    {
      files.push_back(opt);
    }
  }
  if (files.size() != 2)
  {
    return UsageFail("expected IN.gtn and OUT.png or OUT.exr, got " +
             std::to_string(files.size()) + " file name" + (files.size() == 1 ? "" : "s"));
  }
  a.in = files[0];
  a.out = files[1];
  if (a.step > 0 && !a.sampled)
  {
    std::cerr << "gatun: render: warning: --step only matters with --integrator sampled\n";
  }
  return true;
}

// ---- camera, like vtkRenderer::ResetCamera + vtkCamera::Azimuth / Elevation -----------------
void Rotate(double v[3], const double axis[3], double degrees)
{
  const double t = degrees * M_PI / 180.0, c = std::cos(t), s = std::sin(t);
  const double k[3] = { axis[0], axis[1], axis[2] };
  const double kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
  const double kx[3] = { k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2],
    k[0] * v[1] - k[1] * v[0] };
  for (int q = 0; q < 3; ++q)
  {
    v[q] = v[q] * c + kx[q] * s + k[q] * kv * (1 - c);
  }
}

void Unit(double v[3])
{
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int q = 0; q < 3 && n > 0; ++q)
  {
    v[q] /= n;
  }
}

gatun::Camera FitCamera(const double b[6], int width, int height, double azimuth,
  double elevation)
{
  gatun::Camera cam;
  cam.width = width;
  cam.height = height;
  cam.viewAngle = 30.0;
  const double center[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const double w[3] = { b[1] - b[0], b[3] - b[2], b[5] - b[4] };
  double radius = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  radius = radius == 0 ? 1.0 : std::sqrt(radius) * 0.5;
  // ResetCamera: a portrait viewport narrows the angle so the sphere fits horizontally.
  double angle = cam.viewAngle * M_PI / 180.0;
  const double aspect = double(width) / double(height);
  if (aspect < 1.0)
  {
    angle = 2.0 * std::atan(std::tan(angle * 0.5) * aspect);
  }
  const double distance = radius / std::sin(angle * 0.5);
  double offset[3] = { 0, 0, distance }; // position - focal point
  double up[3] = { 0, 1, 0 };
  // Azimuth: about the view up, centred at the focal point.
  Rotate(offset, up, azimuth);
  // Elevation: about -(direction of projection x view up), centred at the focal point; the
  // view up turns with it (OrthogonalizeViewUp).
  double dop[3] = { -offset[0], -offset[1], -offset[2] };
  Unit(dop);
  double right[3] = { dop[1] * up[2] - dop[2] * up[1], dop[2] * up[0] - dop[0] * up[2],
    dop[0] * up[1] - dop[1] * up[0] };
  Unit(right);
  const double axis[3] = { -right[0], -right[1], -right[2] };
  Rotate(offset, axis, elevation);
  Rotate(up, axis, elevation);
  for (int q = 0; q < 3; ++q)
  {
    cam.focalPoint[q] = center[q];
    cam.position[q] = center[q] + offset[q];
    cam.viewUp[q] = up[q];
  }
  cam.parallelScale = radius;
  // ResetCameraClippingRange: the corners' depths, with VTK's breathing room.
  double dir[3] = { -offset[0], -offset[1], -offset[2] };
  Unit(dir);
  double dmin = std::numeric_limits<double>::max(), dmax = -dmin;
  for (int corner = 0; corner < 8; ++corner)
  {
    const double p[3] = { b[corner & 1 ? 1 : 0], b[corner & 2 ? 3 : 2], b[corner & 4 ? 5 : 4] };
    const double d = (p[0] - cam.position[0]) * dir[0] + (p[1] - cam.position[1]) * dir[1] +
      (p[2] - cam.position[2]) * dir[2];
    dmin = std::min(dmin, d);
    dmax = std::max(dmax, d);
  }
  const double spread = dmax - dmin;
  cam.farClip = 1.01 * dmax + 0.5 * spread;
  cam.nearClip = std::max(0.99 * dmin - 0.5 * spread, 0.001 * cam.farClip);
  return cam;
}

// ---- the array and its range -----------------------------------------------------------------
bool ChooseArray(const gatun::FileInfo& info, const std::string& name, bool& cell,
  std::string& chosen, std::string& problem)
{
  auto find = [&](const std::vector<gatun::ArrayInfo>& list) {
    return std::find_if(list.begin(), list.end(),
             [&](const gatun::ArrayInfo& a) { return a.name == name; }) != list.end();
  };
  if (name.empty())
  {
    const std::vector<gatun::ArrayInfo>& list =
      info.pointArrays.empty() ? info.cellArrays : info.pointArrays;
    for (const gatun::ArrayInfo& a : list)
    {
      if (!a.name.empty())
      {
        cell = info.pointArrays.empty();
        chosen = a.name;
        return true;
      }
    }
    problem = "no named point or cell array to render (the file has none)";
    return false;
  }
  if (find(info.pointArrays))
  {
    cell = false;
  }
  else if (find(info.cellArrays))
  {
    cell = true;
  }
  else
  {
    std::ostringstream s;
    s << "no point or cell array named '" << name << "' (arrays:";
    for (const auto* list : { &info.pointArrays, &info.cellArrays })
    {
      for (const gatun::ArrayInfo& a : *list)
      {
        s << " " << (list == &info.pointArrays ? "point:" : "cell:")
          << (a.name.empty() ? "(unnamed)" : a.name);
      }
    }
    if (info.pointArrays.empty() && info.cellArrays.empty())
    {
      s << " none";
    }
    s << ")";
    problem = s.str();
    return false;
  }
  chosen = name;
  return true;
}

gatun::Status ScanRange(const std::vector<uint8_t>& bytes, const gatun::StreamOptions& options,
  bool cell, double range[2])
{
  bool found = false;
  gatun::Status status =
    gatun::scalarRange(bytes.data(), bytes.size(), options, cell, {}, range, found);
  if (!status)
  {
    return status;
  }
  double lo = found ? range[0] : 0.0, hi = found ? range[1] : -1.0;
  if (!(lo <= hi))
  {
    lo = 0;
    hi = 1; // no values (or all NaN)
  }
  if (lo == hi)
  {
    const double pad = std::max(std::abs(lo) * 1e-6, 0.5);
    lo -= pad;
    hi += pad;
  }
  range[0] = lo;
  range[1] = hi;
  return gatun::Status::ok();
}

gatun::TransferFunction DefaultTransferFunction(const double range[2], double unitDistance)
{
  // Moreland's cool to warm, at 5 nodes.
  static const double ramp[5][3] = { { 0.230, 0.299, 0.754 }, { 0.552, 0.690, 0.996 },
    { 0.866, 0.866, 0.866 }, { 0.956, 0.604, 0.486 }, { 0.706, 0.016, 0.150 } };
  gatun::TransferFunction tf;
  for (int k = 0; k < 5; ++k)
  {
    tf.colorX.push_back(range[0] + (range[1] - range[0]) * k / 4.0);
    tf.colorRGB.push_back({ ramp[k][0], ramp[k][1], ramp[k][2] });
  }
  tf.opacityX = { range[0], range[1] };
  tf.opacity = { 0.0, 1.0 };
  tf.unitDistance = unitDistance;
  return tf;
}

// ---- output ------------------------------------------------------------------------------
std::string WriteImage(const std::string& path, const gatun::Image& image, bool alpha)
{
#ifdef GATUN_HAVE_OPENIMAGEIO
  const std::string ext = LowerExtension(path);
  const int w = image.width, h = image.height;
  auto out = OIIO::ImageOutput::create(path);
  if (!out)
  {
    return "cannot write images of type '" + ext + "': " + OIIO::geterror();
  }
  if (ext == ".exr")
  {
    // Float RGBA, premultiplied, top row first.
    std::vector<float> pixels(size_t(w) * h * 4);
    for (int j = 0; j < h; ++j)
    {
      std::copy_n(&image.rgba[size_t(h - 1 - j) * w * 4], size_t(w) * 4, &pixels[size_t(j) * w * 4]);
    }
    OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::FLOAT);
    if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()) ||
      !out->close())
    {
      return out->geterror();
    }
    return std::string();
  }
  const int channels = alpha ? 4 : 3;
  std::vector<unsigned char> pixels(size_t(w) * h * channels);
  for (int j = 0; j < h; ++j)
  {
    for (int i = 0; i < w; ++i)
    {
      const float* p = &image.rgba[(size_t(h - 1 - j) * w + i) * 4];
      unsigned char* q = &pixels[(size_t(j) * w + i) * channels];
      if (alpha)
      {
        // Straight alpha, as PNG stores it.
        const double a = p[3];
        for (int c = 0; c < 3; ++c)
        {
          q[c] = a > 0 ? gatun::toByte(p[c] / a) : 0;
        }
        q[3] = gatun::toByte(a);
      }
      else
      {
        for (int c = 0; c < 3; ++c)
        {
          q[c] = gatun::toByte(p[c]); // premultiplied over black
        }
      }
    }
  }
  OIIO::ImageSpec spec(w, h, channels, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:UnassociatedAlpha", 1);
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, pixels.data()) ||
    !out->close())
  {
    return out->geterror();
  }
  return std::string();
#else
  (void)image;
  (void)alpha;
  return "this gatun was built without OpenImageIO and cannot write '" + LowerExtension(path) +
    "' images";
#endif
}
} // namespace

int gatunRender(int argc, char** argv)
{
  RenderArguments a;
  if (!ParseRenderArguments(argc, argv, a))
  {
    return RenderError;
  }
  const std::string ext = LowerExtension(a.out);
  if (ext != ".png" && ext != ".exr")
  {
    return RenderFail(a.out, "the output must be a .png or an .exr file");
  }
  if (a.alpha && ext == ".exr")
  {
    std::cerr << "gatun: render: warning: --alpha is implied for .exr (float RGBA)\n";
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(a.in, ec))
  {
    return RenderFail(a.in, std::filesystem::exists(a.in, ec) ? "not a regular file" : "no such file");
  }
  std::vector<uint8_t> bytes;
  gatun::FileInfo info;
  gatun::Status status = gatun::readFile(a.in, bytes);
  status = status ? gatun::readInfo(bytes.data(), bytes.size(), info) : status;
  if (!status)
  {
    return RenderFail(a.in, status.message());
  }
  bool cell = false;
  std::string name, problem;
  if (!ChooseArray(info, a.array, cell, name, problem))
  {
    return RenderFail(a.in, problem);
  }
  gatun::StreamOptions streamOptions;
  (cell ? streamOptions.cellArrays : streamOptions.pointArrays).push_back(name);
  // The range scan and the render both stream the file: the second takes the sections the
  // first decompressed whole.
  gatun::SectionCache sections;
  streamOptions.sections = &sections;
  double range[2] = { a.range[0], a.range[1] };
  if (!a.haveRange)
  {
    status = ScanRange(bytes, streamOptions, cell, range);
    if (!status)
    {
      return RenderFail(a.in, status.message());
    }
  }
  const double* b = info.bounds;
  double diagonal = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
    (b[5] - b[4]) * (b[5] - b[4]));
  diagonal = diagonal > 0 ? diagonal : 1.0;
  const gatun::TransferFunction tf =
    DefaultTransferFunction(range, a.unitDistance > 0 ? a.unitDistance : diagonal / 50.0);
  const gatun::Camera cam = FitCamera(b, a.width, a.height, a.azimuth, a.elevation);

  gatun::FileRenderOptions options;
  options.render.integrator = a.sampled ? gatun::Integrator::Sampled : gatun::Integrator::Exact;
  options.render.sampleDistance = a.step;
  options.render.threads = a.threads;
  options.render.maxWalkerBytes = static_cast<uint64_t>(a.maxRayMiB * 1048576.0);
  gatun::Image image;
  gatun::FileRenderCounters fileCounters;
  // Piece by piece for a multi-piece file (pieces outside the view are not decoded).
  status = gatun::renderFile(bytes.data(), bytes.size(), streamOptions,
    gatun::ScalarSelection{ cell, 0, 0 }, cam, tf, options, image, &fileCounters);
  const gatun::RenderCounters& counters = fileCounters.total;
  if (!status)
  {
    return RenderFail(a.in, "rendering failed: " + status.message());
  }
  if (image.width != a.width || image.height != a.height)
  {
    return RenderFail(a.in, "the engine returned an image of the wrong size");
  }
  problem = WriteImage(a.out, image, a.alpha);
  if (!problem.empty())
  {
    std::filesystem::remove(a.out, ec);
    return RenderFail(a.out, problem);
  }
  std::cout << a.in << " -> " << a.out << ": " << a.width << "x" << a.height << ", "
            << (cell ? "cell" : "point") << " array '" << name << "' over [" << range[0] << ", "
            << range[1] << "], " << counters.tetsDecoded << " tetrahedra decoded ("
            << counters.tetsTouched << " touched), " << counters.peakRaysInFlight
            << " rays in flight at most, " << std::fixed << std::setprecision(3)
            << counters.totalSeconds << " s";
  if (fileCounters.pieces > 1)
  {
    std::cout << ", " << fileCounters.piecesRendered << " of " << fileCounters.pieces
              << " pieces rendered (" << fileCounters.piecesCulled << " outside the view)";
  }
  std::cout << "\n";
  if (counters.raysDropped)
  {
    std::cerr << "gatun: render: warning: the engine dropped " << counters.raysDropped
              << " ray pieces\n";
  }
  return RenderOk;
}
