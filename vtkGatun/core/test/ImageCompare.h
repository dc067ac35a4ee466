// Image error figures for the renderer tests, and PPM / PFM writers for looking at failures.
#pragma once
#include "gatun/Render.h"

#include <string>
#include <vector>

namespace gatun {
namespace testing {

struct ImageErrors {
  double maxAbs[4] = {0, 0, 0, 0}; // per channel (r, g, b, a); +inf if a value is NaN / Inf
  double maxAbsAll = 0;            // max over channels
  double rms = 0;                  // over every finite channel value of every pixel
  double psnr = 0;                 // 20 log10(1 / rms), +inf when rms == 0
  double shareOff = 0;             // share of pixels with some channel off by more than `threshold`
  double threshold = 1.0 / 255;
  uint64_t nonFinite = 0;          // NaN / Inf values in the image under test
  uint64_t pixels = 0;
  int worstI = -1, worstJ = -1;    // pixel of maxAbsAll
  bool sizeMismatch = false;
  /// One line: "max 0.0012 (r .. g .. b .. a ..) rms .. psnr .. dB off>1/255 0.1% nan/inf 0 worst (i,j)".
  std::string str() const;
  /// The same figures in levels of 1/255.
  std::string levels() const;
};

/// `test` against `ref` (both premultiplied RGBA of the same size).
ImageErrors compareImages(const Image& test, const Image& ref, double threshold = 1.0 / 255);
/// `test` against float64 reference values (4 per pixel).
ImageErrors compareImages(const Image& test, const std::vector<double>& ref, double threshold = 1.0 / 255);
/// `test` against a per-value admissible range [lo, hi]: the error is the distance to the range.
ImageErrors compareToRange(const Image& test, const std::vector<double>& lo, const std::vector<double>& hi,
                           double threshold = 1.0 / 255);

uint64_t countNonFinite(const Image& im);

/// Binary PPM (P6), 8 bit, the premultiplied colour over black times `gain`, top row first.
bool writePPM(const std::string& path, const Image& im, double gain = 1.0);
/// Little-endian PFM: colour ("PF", 3 channels) or alpha only ("Pf"), bottom row first as PFM wants.
bool writePFM(const std::string& path, const Image& im, bool alphaOnly = false);
/// |a - b| per channel (alpha = max over channels), for writing out.
Image differenceImage(const Image& a, const Image& b);

} // namespace testing
} // namespace gatun
