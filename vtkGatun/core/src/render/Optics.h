// Emission-absorption integration of one ray piece (VTK's unstructured model, see Render.h).
// The scalar is linear along the piece; the piece is split at every colour and opacity node, so
// colour and attenuation are linear on each sub-piece, where the integral is exact:
//   C = c_f (1 - Psi) + c_b (Psi - zeta),  A = 1 - zeta,  zeta = exp(-L (tau_f + tau_b) / 2),
// Psi the mean transmittance, in closed form through erfcx / Dawson's function with a series
// where front and back attenuation nearly match (where the closed form cancels).
#pragma once
#include "gatun/Render.h"

#include <array>
#include <vector>

namespace gatun {

/// Premultiplied RGBA accumulated front to back.
struct Rgba {
  double r = 0, g = 0, b = 0, a = 0;
  /// this = this over (back): this is in front.
  void over(const Rgba& back) {
    const double t = 1.0 - a;
    r += t * back.r; g += t * back.g; b += t * back.b; a += t * back.a;
  }
  /// this = (front) over this: front is in front of what was accumulated.
  void under(const Rgba& front) {
    const double t = 1.0 - front.a;
    r = front.r + t * r; g = front.g + t * g; b = front.b + t * b; a = front.a + t * a;
  }
};

/// Mean transmittance over a piece with optical depths D = L tau_f and E = L tau_b at its ends.
double meanTransmittance(double D, double E);

/// The transfer functions as linear pieces between the union of their nodes: a ray piece then
/// finds its interval once instead of searching each function at each end and for nodes between.
class LinearTransferFunction {
public:
  explicit LinearTransferFunction(const TransferFunction& tf);
  /// 0 for s <= the first node (and NaN), n for s >= the last of the n nodes, else the k with
  /// node[k - 1] <= s < node[k].
  int interval(double s) const;
  /// Exact piece from sf (front) to sb (back), length L, both scalars in interval k.
  Rgba piece(int k, double sf, double sb, double L) const;
  const std::vector<double>& nodes() const { return Nodes; }

private:
  struct Linear {
    double x;              // where the values below are taken
    double rgb[3], dRgb[3]; // colour and its slope
    double tau, dTau;       // attenuation (opacity / unit distance) and its slope
  };
  std::vector<double> Nodes;
  std::vector<Linear> Pieces; // one per interval
};

/// Exact piece from s0 (at the front) to s1 (at the back), length L.
Rgba integrateExact(const LinearTransferFunction& tf, double s0, double s1, double L);
Rgba integrateExact(const TransferFunction& tf, double s0, double s1, double L);

/// Unit-distance sampling: samples at ray parameters k * step inside [t0, t1), scalar linear from
/// s0 at t0 to s1 at t1; each sample has opacity 1 - exp(-tau step) and colour rgb x that.
Rgba integrateSampled(const TransferFunction& tf, double s0, double s1, double t0, double t1, double step);

} // namespace gatun
