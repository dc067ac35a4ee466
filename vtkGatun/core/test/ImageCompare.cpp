#include "ImageCompare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace gatun {
namespace testing {

namespace {

ImageErrors compareCore(const Image& test, const double* lo, const double* hi, size_t n, double threshold) {
  ImageErrors e;
  e.threshold = threshold;
  if (test.rgba.size() != n || size_t(test.width) * size_t(test.height) * 4 != n) {
    e.sizeMismatch = true;
    for (double& m : e.maxAbs) m = INFINITY;
    e.maxAbsAll = e.rms = INFINITY;
    return e;
  }
  e.pixels = n / 4;
  long double sumSq = 0;
  uint64_t finite = 0, off = 0;
  for (size_t p = 0; p < e.pixels; ++p) {
    bool pixelOff = false;
    for (int c = 0; c < 4; ++c) {
      const size_t k = 4 * p + size_t(c);
      const double v = test.rgba[k];
      double err;
      if (!std::isfinite(v)) {
        ++e.nonFinite;
        err = INFINITY;
      } else {
        err = v < lo[k] ? lo[k] - v : v > hi[k] ? v - hi[k] : 0.0;
        sumSq += (long double)err * err;
        ++finite;
      }
      if (err > threshold) pixelOff = true;
      e.maxAbs[c] = std::max(e.maxAbs[c], err);
      if (err > e.maxAbsAll || e.worstI < 0) {
        if (err > e.maxAbsAll) e.maxAbsAll = err;
        e.worstI = int(p % size_t(test.width));
        e.worstJ = int(p / size_t(test.width));
      }
    }
    if (pixelOff) ++off;
  }
  e.rms = finite ? double(std::sqrt(sumSq / finite)) : 0.0;
  e.psnr = e.rms > 0 ? 20 * std::log10(1.0 / e.rms) : INFINITY;
  e.shareOff = e.pixels ? double(off) / double(e.pixels) : 0.0;
  return e;
}

} // namespace

std::string ImageErrors::str() const {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "max %.3g (r %.3g g %.3g b %.3g a %.3g) rms %.3g psnr %.1f dB off>%.3g %.2f%% nan/inf %llu worst (%d,%d)%s",
                maxAbsAll, maxAbs[0], maxAbs[1], maxAbs[2], maxAbs[3], rms, psnr, threshold, 100 * shareOff,
                (unsigned long long)nonFinite, worstI, worstJ, sizeMismatch ? " SIZE MISMATCH" : "");
  return buf;
}

std::string ImageErrors::levels() const {
  char buf[200];
  std::snprintf(buf, sizeof buf, "max %.4f/255 rms %.4f/255 psnr %.1f dB off %.2f%% nan/inf %llu", 255 * maxAbsAll,
                255 * rms, psnr, 100 * shareOff, (unsigned long long)nonFinite);
  return buf;
}

ImageErrors compareImages(const Image& test, const Image& ref, double threshold) {
  if (ref.width != test.width || ref.height != test.height) {
    ImageErrors e;
    e.sizeMismatch = true;
    for (double& m : e.maxAbs) m = INFINITY;
    e.maxAbsAll = e.rms = INFINITY;
    return e;
  }
  std::vector<double> r(ref.rgba.begin(), ref.rgba.end());
  return compareCore(test, r.data(), r.data(), r.size(), threshold);
}

ImageErrors compareImages(const Image& test, const std::vector<double>& ref, double threshold) {
  return compareCore(test, ref.data(), ref.data(), ref.size(), threshold);
}

ImageErrors compareToRange(const Image& test, const std::vector<double>& lo, const std::vector<double>& hi,
                           double threshold) {
  if (lo.size() != hi.size()) {
    ImageErrors e;
    e.sizeMismatch = true;
    return e;
  }
  return compareCore(test, lo.data(), hi.data(), lo.size(), threshold);
}

uint64_t countNonFinite(const Image& im) {
  uint64_t n = 0;
  for (float v : im.rgba)
    if (!std::isfinite(v)) ++n;
  return n;
}

bool writePPM(const std::string& path, const Image& im, double gain) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  std::fprintf(f, "P6\n%d %d\n255\n", im.width, im.height);
  std::vector<unsigned char> row(size_t(im.width) * 3);
  for (int j = im.height - 1; j >= 0; --j) {
    for (int i = 0; i < im.width; ++i)
      for (int c = 0; c < 3; ++c) {
        double v = im.rgba[(size_t(j) * im.width + i) * 4 + c] * gain;
        if (!std::isfinite(v)) v = 1; // NaN / Inf show white
        row[size_t(i) * 3 + c] = (unsigned char)std::lround(std::min(1.0, std::max(0.0, v)) * 255);
      }
    std::fwrite(row.data(), 1, row.size(), f);
  }
  return std::fclose(f) == 0;
}

bool writePFM(const std::string& path, const Image& im, bool alphaOnly) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  std::fprintf(f, "%s\n%d %d\n-1.0\n", alphaOnly ? "Pf" : "PF", im.width, im.height);
  for (int j = 0; j < im.height; ++j) // PFM stores the bottom row first, as Image does
    for (int i = 0; i < im.width; ++i) {
      const float* p = &im.rgba[(size_t(j) * im.width + i) * 4];
      if (alphaOnly) std::fwrite(p + 3, sizeof(float), 1, f);
      else std::fwrite(p, sizeof(float), 3, f);
    }
  return std::fclose(f) == 0;
}

Image differenceImage(const Image& a, const Image& b) {
  Image d;
  d.width = std::min(a.width, b.width);
  d.height = std::min(a.height, b.height);
  d.rgba.assign(size_t(d.width) * d.height * 4, 0.f);
  for (int j = 0; j < d.height; ++j)
    for (int i = 0; i < d.width; ++i) {
      float m = 0;
      for (int c = 0; c < 4; ++c) {
        const float x = std::abs(a.rgba[(size_t(j) * a.width + i) * 4 + c] - b.rgba[(size_t(j) * b.width + i) * 4 + c]);
        if (c < 3) d.rgba[(size_t(j) * d.width + i) * 4 + c] = x;
        m = std::max(m, x);
      }
      d.rgba[(size_t(j) * d.width + i) * 4 + 3] = m;
    }
  return d;
}

} // namespace testing
} // namespace gatun
