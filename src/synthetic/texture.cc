#include "synthetic/texture.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

// Every texture below is written as a modulation m(u, v) with zero mean over a
// large area and a typical magnitude of about 1; Albedo() maps it to
// albedo + contrast * 2 a (1 - a) * m, so that dark and bright materials keep
// their variation inside [0, 1] (soft-clamped at the rare extremes).
//
// Band-limiting, used everywhere:
// - noise octaves of lattice period P get the weight Fade(P): 1 above four
//   footprints, 0 below two, smooth in between (finer octaves are skipped);
// - shapes (lines, rectangles, discs, thresholded noise) are filtered
//   analytically with a tent of half-width one footprint, which turns a sharp
//   edge into a smooth ramp about one footprint wide and a thin line into a
//   fainter, wider one of the same integral; a periodic shape of period P is
//   further faded towards its area mean with Fade(P), and per-cell shades of
//   cell size P with Fade(P).
namespace pdlvo::synthetic {
namespace {

// Smallest footprint used: edges at full detail are 0.5 mm ramps and the
// finest octave has a period of 1 mm.
constexpr double kMinFootprint = 0.0005;

// Scales raw 2-D gradient noise (below) to unit standard deviation.
constexpr double kNoiseScale = 1.0 / 0.2158;
// Mean |gradient| of unit-variance noise per lattice unit (measured): a value
// difference dn near a level set is a distance of about dn / kNoiseGradient
// lattice units.
constexpr double kNoiseGradient = 3.79;

// ---------------------------------------------------------------- hashing ---

inline uint32_t Mix(uint32_t h) {
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return h;
}

// Hash of a lattice row (y, seed), then of a column within a hashed row.
inline uint32_t RowHash(int32_t y, uint32_t seed) { return Mix(static_cast<uint32_t>(y) * 0x85ebca77u + seed); }
inline uint32_t ColHash(int32_t x, uint32_t row) { return Mix(static_cast<uint32_t>(x) * 0x9e3779b1u + row); }
inline uint32_t Hash(int32_t x, int32_t y, uint32_t seed) { return ColHash(x, RowHash(y, seed)); }

// Uniform in [0, 1) and in [-1, 1) from a hash.
inline double U01(uint32_t h) { return (h >> 8) * (1.0 / 16777216.0); }
inline double Sym(uint32_t h) { return U01(h) * 2.0 - 1.0; }

// Uniform in [lo, hi) drawn from the seed and a salt naming the parameter.
inline double Param(uint32_t seed, uint32_t salt, double lo, double hi) {
  return lo + (hi - lo) * U01(Mix(seed ^ Mix(salt)));
}

// floor() for |x| < 2^31, without a libm call.
inline int FloorInt(double x) {
  const int i = static_cast<int>(x);
  return i - (x < i);
}

inline double Clamp01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }
// Identity on [k, 1 - k], rational knees below and above (value and slope
// continuous) that approach 0 and 1 without reaching them.
inline double SoftClamp01(double x) {
  constexpr double k = 0.03;
  if (x < k) return k * k / (2.0 * k - x);
  if (x > 1.0 - k) return 1.0 - k * k / (2.0 * k - (1.0 - x));
  return x;
}
inline double SmoothStep01(double t) {
  t = Clamp01(t);
  return t * t * (3.0 - 2.0 * t);
}

// ------------------------------------------------------------------ noise ---

// 16 unit gradient directions, offset by half a step so that none is axial.
constexpr double kGradX[16] = {0.98079, 0.83147, 0.55557, 0.19509, -0.19509, -0.55557, -0.83147, -0.98079,
                               -0.98079, -0.83147, -0.55557, -0.19509, 0.19509, 0.55557, 0.83147, 0.98079};
constexpr double kGradY[16] = {0.19509, 0.55557, 0.83147, 0.98079, 0.98079, 0.83147, 0.55557, 0.19509,
                               -0.19509, -0.55557, -0.83147, -0.98079, -0.98079, -0.83147, -0.55557, -0.19509};

// Gradient noise on the unit lattice: zero mean, unit standard deviation,
// nearly Gaussian (|n| < 3.3), quintic interpolation (C2).
double Noise(double x, double y, uint32_t seed) {
  const int ix = FloorInt(x), iy = FloorInt(y);
  const double fx = x - ix, fy = y - iy;
  // Gradient indices: the top 4 bits of a lighter column mix of the row hash
  // (one multiply spreads the low bits up into them).
  const uint32_t r0 = RowHash(iy, seed), r1 = RowHash(iy + 1, seed);
  auto index = [ix](int dx, uint32_t row) {
    uint32_t h = static_cast<uint32_t>(ix + dx) * 0x9e3779b1u ^ row;
    h ^= h >> 15;
    return (h * 0x2c1b3c6du) >> 28;
  };
  const uint32_t h00 = index(0, r0), h10 = index(1, r0), h01 = index(0, r1), h11 = index(1, r1);
  const double n00 = kGradX[h00] * fx + kGradY[h00] * fy;
  const double n10 = kGradX[h10] * (fx - 1.0) + kGradY[h10] * fy;
  const double n01 = kGradX[h01] * fx + kGradY[h01] * (fy - 1.0);
  const double n11 = kGradX[h11] * (fx - 1.0) + kGradY[h11] * (fy - 1.0);
  const double wx = fx * fx * fx * (fx * (fx * 6.0 - 15.0) + 10.0);
  const double wy = fy * fy * fy * (fy * (fy * 6.0 - 15.0) + 10.0);
  const double a = n00 + wx * (n10 - n00);
  const double b = n01 + wx * (n11 - n01);
  return kNoiseScale * (a + wy * (b - a));
}

// Per-call evaluation context: the footprint and the surface's seed.
struct Ctx {
  double fp;      // footprint, metres (>= kMinFootprint)
  double inv_fp;  // 1 / fp
  uint32_t seed;

  // Weight of a component of period P: 0 below 2 footprints, 1 above 4.
  double Fade(double period) const {
    const double t = period * inv_fp;
    return t >= 4.0 ? 1.0 : (t <= 2.0 ? 0.0 : SmoothStep01(0.5 * (t - 2.0)));
  }
  // Indicator of x > 0 filtered with the tent of half-width one footprint
  // (the tent's CDF): a smooth ramp about one footprint wide.
  double Step(double x) const {
    const double t = x * inv_fp;
    if (t <= -1.0) return 0.0;
    if (t >= 1.0) return 1.0;
    return t < 0.0 ? 0.5 * (t + 1.0) * (t + 1.0) : 1.0 - 0.5 * (1.0 - t) * (1.0 - t);
  }
  // Tent-filtered indicator of a <= x <= b (a < b); a line thinner than the
  // footprint becomes fainter and wider with the same integral.
  double Box(double x, double a, double b) const { return Step(x - a) - Step(x - b); }
  // Tent-filtered indicator of lines of width w centred on multiples of the
  // period, faded to their area fraction w / period below two footprints.
  double Lines(double x, double period, double w) const {
    const double f = Fade(period);
    const double mean = w / period;
    if (f == 0.0) return mean;
    // Second integral from 0 to t >= 0 of the indicator of lines occupying
    // [k P, k P + w]: k whole periods, then the part of period k.
    const double inv_period = 1.0 / period;
    auto integral2 = [period, inv_period, w](double t) {
      const int k = FloorInt(t * inv_period);
      const double r = t - k * period;
      const double whole = w * period * 0.5 * k * (k - 1) + k * (w * period - 0.5 * w * w);
      return whole + k * w * r + (r < w ? 0.5 * r * r : w * (r - 0.5 * w));
    };
    // Tent filter = second difference of the second integral over one
    // footprint. Shifting t by whole periods only adds a linear term, which the
    // second difference ignores: keep t in [P, 2P) (and fp <= P / 2 here).
    double t = x + 0.5 * w;
    t -= period * (FloorInt(t * inv_period) - 1);
    const double tent = (integral2(t + fp) - 2.0 * integral2(t) + integral2(t - fp)) * (inv_fp * inv_fp);
    return mean + f * (tent - mean);
  }
  // Filtered indicator of {n > threshold} for unit-variance noise n of
  // lattice period `cell` m, faded to its area fraction `frac` at large
  // footprints. The distance to the level set is estimated from the mean
  // noise gradient.
  double Mask(double n, double threshold, double frac, double cell) const {
    const double f = Fade(cell);
    if (f == 0.0) return frac;
    const double cov = Step((n - threshold) * (cell / kNoiseGradient));
    return frac + f * (cov - frac);
  }
  // Fractal sum of `octaves` noise octaves, the first with lattice periods
  // (cu, cv) metres along (x, y), each next one half the period, amplitude
  // times `gain`. Unit variance at full detail; octaves whose smaller period is
  // under the footprint fade out.
  double Fbm(double x, double y, double cu, double cv, int octaves, double gain, uint32_t salt) const {
    double sum = 0.0, norm2 = 0.0, amp = 1.0, period = std::min(cu, cv);
    x *= 1.0 / cu;
    y *= 1.0 / cv;
    uint32_t s = Mix(seed ^ salt);
    for (int k = 0; k < octaves; ++k, amp *= gain, period *= 0.5) {
      norm2 += amp * amp;
      const double w = Fade(period);
      if (w == 0.0) continue;  // finer octaves are zero too, only their norm is needed
      sum += amp * w * Noise(x, y, s);
      // Next octave: scale 2 with a 36.87 degree rotation and a shift, so the
      // lattices of different octaves never line up.
      const double nx = 1.6 * x + 1.2 * y + 17.3, ny = -1.2 * x + 1.6 * y + 41.9;
      x = nx;
      y = ny;
      s += 0x9e3779b9u;
    }
    return sum / std::sqrt(norm2);
  }
  // One octave of lattice period `cell` metres, faded like an Fbm octave.
  double Noise1(double x, double y, double cell, uint32_t salt) const {
    const double w = Fade(cell);
    return w == 0.0 ? 0.0 : w * Noise(x * (1.0 / cell), y * (1.0 / cell), Mix(seed ^ salt));
  }
  double Param(uint32_t salt, double lo, double hi) const { return synthetic::Param(seed, salt, lo, hi); }
  uint32_t CellHash(int i, int j, uint32_t salt) const { return Hash(i, j, Mix(seed ^ salt)); }
};

// Area fractions of {n > t} for unit normal n (the noise is close to it).
constexpr double kAbove0p8 = 0.212, kAbove1p2 = 0.115, kAbove1p5 = 0.070, kAbove2p0 = 0.021;

// ---------------------------------------------------------------- textures ---

// Dark grain with bright aggregate stones, darker repair patches and cracks.
double Asphalt(const Ctx& c, double u, double v) {
  double m = 0.4 * c.Fbm(u, v, 0.08, 0.08, 6, 0.85, 1);
  m += 1.0 * (c.Mask(c.Noise1(u, v, 0.01, 2), 0.8, kAbove0p8, 0.01) - kAbove0p8);
  const double large = c.Fbm(u, v, 7.0, 7.0, 2, 0.5, 3);
  m += 0.1 * large - 0.25 * (c.Mask(large, 0.8, kAbove0p8, 7.0) - kAbove0p8);
  // Cracks: thin dark lines along the zero set of a noise, in cracked zones.
  const double zone = SmoothStep01(2.0 * c.Noise1(u, v, 9.0, 4) - 0.5);
  if (zone > 0.0 && c.Fade(1.5) > 0.0) {
    const double n = c.Fbm(u, v, 1.5, 1.5, 2, 0.5, 5);
    const double dist = std::fabs(n) * (1.5 / kNoiseGradient);
    m -= 1.5 * zone * c.Fade(1.5) * c.Box(dist, -0.002, 0.002);
  }
  return m + 0.005;  // the cracks' mean (length density ~1 m/m^2 x 4 mm x zone fraction)
}

// Road paint (the caller puts it only where paint is): fine grain, wear
// streaks along the driving direction, spots worn down to the asphalt.
double RoadMarking(const Ctx& c, double u, double v) {
  double paint = 0.25 * c.Fbm(u, v, 0.1, 0.1, 5, 0.75, 11);
  paint += 0.3 * c.Fbm(u, v, 2.0, 0.06, 3, 0.6, 12) + 0.15 * c.Fbm(u, v, 4.0, 0.6, 2, 0.5, 15);
  const double worn = c.Mask(c.Fbm(u, v, 0.15, 0.08, 4, 0.7, 13), 1.5, kAbove1p5, 0.08);
  if (worn == 0.0) return paint + 1.0 * kAbove1p5;
  const double asphalt = -1.0 + 0.3 * c.Fbm(u, v, 0.03, 0.03, 4, 0.8, 14);
  return paint + worn * (asphalt - paint) + 1.0 * kAbove1p5;
}

// Mottled blades with dark gaps and bright tips, clumps, bare patches.
double Grass(const Ctx& c, double u, double v) {
  double m = 0.3 * c.Fbm(u, v, 0.5, 0.5, 2, 0.6, 21);
  m += 0.45 * c.Fbm(u, v, 0.04, 0.04, 4, 0.85, 22);
  m -= 0.8 * (c.Mask(c.Noise1(u, v, 0.01, 23), 1.2, kAbove1p2, 0.01) - kAbove1p2);
  m += 0.7 * (c.Mask(c.Noise1(u, v, 0.007, 24), 1.5, kAbove1p5, 0.007) - kAbove1p5);
  m -= 0.3 * (c.Mask(c.Fbm(u, v, 3.0, 3.0, 2, 0.55, 25), 1.2, kAbove1p2, 3.0) - kAbove1p2);
  return m;
}

// Running-bond brick courses with mortar joints; per-row shift and per-joint
// jitter, per-brick shade (some burnt ones), surface grain, weathering.
double Brick(const Ctx& c, double u, double v) {
  const double length = c.Param(31, 0.2, 0.25), course = c.Param(32, 0.065, 0.085);
  const double joint = c.Param(33, 0.008, 0.012);
  const double mortar_value = c.Param(34, -0.4, 0.9);  // recessed-dark to light joints
  const int row = FloorInt(v / course);
  const double shift = (row & 1) * 0.5 * length + 0.04 * Sym(c.CellHash(row, 0, 35));
  const double x = u + shift;
  int k = FloorInt(x / length);
  auto joint_at = [&](int i) { return i * length + 0.015 * Sym(c.CellHash(i, row, 36)); };
  if (x < joint_at(k)) --k;
  if (x > joint_at(k + 1)) ++k;
  const double fl = c.Fade(length);
  const double vertical = (c.Box(x, joint_at(k) - 0.5 * joint, joint_at(k) + 0.5 * joint) +
                           c.Box(x, joint_at(k + 1) - 0.5 * joint, joint_at(k + 1) + 0.5 * joint));
  const double vert = joint / length + fl * (std::min(1.0, vertical) - joint / length);
  const double horiz = c.Lines(v, course, joint);
  const double mortar = 1.0 - (1.0 - vert) * (1.0 - horiz);
  const double mortar_fraction = 1.0 - (1.0 - joint / length) * (1.0 - joint / course);

  const uint32_t h = c.CellHash(k, row, 37);
  const bool burnt = U01(Mix(h)) < 0.05;
  double shade = 0.25 * Sym(h) - (burnt ? 0.5 : 0.0) + 0.05 * 0.5;
  shade *= c.Fade(course);
  const double grain = 0.25 * c.Fbm(u, v, 0.06, 0.06, 5, 0.75, 38);
  const double weather = 0.12 * c.Fbm(u, v, 2.5, 4.0, 2, 0.5, 39);
  // Brick base chosen so that bricks and mortar together have zero mean.
  const double base = -mortar_fraction * mortar_value / (1.0 - mortar_fraction);
  const double brick = base + shade + grain;
  const double mortar_m = mortar_value + 0.3 * c.Fbm(u, v, 0.02, 0.02, 3, 0.7, 40);
  return brick + mortar * (mortar_m - brick) + weather;
}

// Cast concrete: stains, rain streaks, fine grain, bug holes, formwork panel
// joints with per-panel shade and tie holes.
double Concrete(const Ctx& c, double u, double v) {
  const double pw = c.Param(41, 1.2, 2.4), ph = c.Param(42, 0.9, 1.5);
  double m = 0.15 * c.Fbm(u, v, 2.5, 2.5, 2, 0.55, 43);
  m += 0.07 * c.Fbm(u, v, 0.3, 1.5, 2, 0.5, 44);
  m += 0.12 * c.Fbm(u, v, 0.05, 0.05, 5, 0.8, 45);
  m -= 1.0 * (c.Mask(c.Noise1(u, v, 0.015, 46), 2.0, kAbove2p0, 0.015) - kAbove2p0);
  const int pi = FloorInt(u / pw), pj = FloorInt(v / ph);
  m += 0.12 * c.Fade(std::min(pw, ph)) * Sym(c.CellHash(pi, pj, 47));
  const double jw = 0.012;
  const double joints = 1.0 - (1.0 - c.Lines(u, pw, jw)) * (1.0 - c.Lines(v, ph, jw));
  const double joint_fraction = 1.0 - (1.0 - jw / pw) * (1.0 - jw / ph);
  m -= 0.7 * (joints - joint_fraction);
  // Tie holes in the middle of each panel quarter.
  const double hw = 0.025;
  const double holes = c.Lines(u - 0.25 * pw, 0.5 * pw, hw) * c.Lines(v - 0.25 * ph, 0.5 * ph, hw);
  m -= 1.0 * (holes - hw * hw / (0.25 * pw * ph));
  return m;
}

// Plaster facade with a regular grid of windows: frames, optional mullion, a
// sill; every window differs: dark glass, bright sky reflection, blinds down
// to a random height, or a curtain.
double WindowFacade(const Ctx& c, double u, double v) {
  const double bay = c.Param(51, 1.6, 2.6), storey = c.Param(52, 3.0, 3.8);
  const double ww = c.Param(53, 1.0, 1.4), wh = c.Param(54, 1.3, 1.8);
  const double sill = c.Param(55, 0.8, 1.1), frame_w = c.Param(56, 0.05, 0.09);
  const double frame_value = c.Param(57, 0.0, 1.0) < 0.5 ? -0.8 : 0.9;
  const bool mullion = c.Param(58, 0.0, 1.0) < 0.5;
  const double u0 = c.Param(59, 0.0, bay);

  const int i = FloorInt((u - u0) / bay), j = FloorInt(v / storey);
  const double x = u - u0 - i * bay - 0.5 * (bay - ww), y = v - j * storey - sill;
  const double fade = c.Fade(std::min(bay, storey));
  const double wall = 0.12 * c.Fbm(u, v, 3.0, 3.0, 2, 0.5, 60) + 0.15 * c.Fbm(u, v, 0.05, 0.05, 4, 0.7, 61);

  // Expected value of a window opening (frame + glass) and its area, so that
  // the wall level can balance the mean.
  // (Blinds cover 0.6 of the pane on average.)
  constexpr double kGlassMean = 0.4 * -0.9 + 0.25 * 0.5 + 0.25 * (0.4 * -0.9 + 0.6 * 0.6) + 0.1 * -0.2;
  const double glass_area = (ww - 2 * frame_w) * (wh - 2 * frame_w) - (mullion ? frame_w * (wh - 2 * frame_w) : 0.0);
  const double frame_area = ww * wh - glass_area;
  const double sill_area = (ww + 0.1) * 0.06;
  const double wall_level = -(glass_area * kGlassMean + frame_area * frame_value + sill_area * 0.7) /
                            (bay * storey - ww * wh - sill_area);
  if (fade == 0.0) return wall;

  const double opening = c.Box(x, 0.0, ww) * c.Box(y, 0.0, wh);
  const double sill_cov = c.Box(x, -0.05, ww + 0.05) * c.Box(y, -0.06, 0.0);
  double glass_cov = c.Box(x, frame_w, ww - frame_w) * c.Box(y, frame_w, wh - frame_w);
  if (mullion) glass_cov *= 1.0 - c.Box(x, 0.5 * (ww - frame_w), 0.5 * (ww + frame_w));
  const double frame_cov = opening - glass_cov;

  double glass = 0.0;
  if (glass_cov > 0.0) {
    const uint32_t h = c.CellHash(i, j, 62);
    const double kind = U01(h), r = U01(Mix(h));
    if (kind < 0.4) {  // dark interior, faint furniture shapes
      glass = -0.9 + 0.1 * c.Fbm(x, y, 0.4, 0.4, 2, 0.5, 63 + h);
    } else if (kind < 0.65) {  // reflected sky and the opposite buildings
      glass = 0.5 + 0.6 * (y / wh - 0.5) + 0.35 * c.Fbm((u + 50.0 * r), v, 0.4, 3.0, 3, 0.6, 64);
    } else if (kind < 0.9) {  // blinds lowered to a random height, slats
      const double top = wh * (0.2 + 0.8 * r);
      const double blind = c.Step(y - (wh - top));
      const double slats = c.Lines(y, 0.035, 0.005);
      glass = -0.9 + blind * (0.6 - 0.8 * (slats - 0.005 / 0.035) + 0.9);
    } else {  // curtain: vertical folds
      glass = -0.2 + 0.35 * c.Fbm(x, y, 0.12, 1.5, 2, 0.5, 65 + h);
    }
  }
  const double opening_m = frame_cov * frame_value + glass_cov * glass;
  const double structure = opening_m + sill_cov * 0.7 + (1.0 - opening - sill_cov) * wall_level;
  return wall + fade * structure;
}

// Door leaves of width W side by side from u = 0: frame, inset panels with
// shaded bevels, optional glazing, handle and kick plate; wall above.
double Door(const Ctx& c, double u, double v) {
  constexpr double kDetailMean = -0.08;  // of the detail over 0..2.5 m, measured
  const double width = c.Param(71, 0.85, 1.0), height = c.Param(72, 2.0, 2.2), frame_w = 0.06;
  const int i = FloorInt(u / width);
  const double x = u - i * width;
  const uint32_t h = c.CellHash(i, 0, 73);
  const double leaf_shade = 0.3 * Sym(h) * c.Fade(width);
  const bool glazed = U01(Mix(h)) < 0.3;
  const double grain = 0.1 * c.Fbm(u, v, 0.03, 0.6, 4, 0.6, 74);

  const double leaf = c.Box(x, frame_w, width - frame_w) * c.Step(height - frame_w - v);
  const double door = c.Step(height - v);
  const double frame = door - leaf;
  // Inset panels: two columns, an upper and a lower one; top and left bevels
  // in shadow, bottom and right ones lit.
  const double m0 = 0.14, bev = 0.02;
  const double pl = frame_w + m0, pr = width - frame_w - m0, pc = 0.5 * width;
  const double rows[2][2] = {{0.25, 0.95}, {1.15, height - frame_w - m0}};
  double panel_m = 0.0;
  for (int r = 0; r < 2; ++r) {
    for (int col = 0; col < 2; ++col) {
      const double a = col == 0 ? pl : pc + 0.5 * m0, b = col == 0 ? pc - 0.5 * m0 : pr;
      const double lo = rows[r][0], hi = rows[r][1];
      const double outer = c.Box(x, a, b) * c.Box(v, lo, hi);
      const double inner = c.Box(x, a + bev, b - bev) * c.Box(v, lo + bev, hi - bev);
      const double bevel = outer - inner;
      // Lit fraction of the bevel: the lower and right sides.
      const double lit = c.Step(((x - a) / (b - a) - (v - lo) / (hi - lo)) * std::min(b - a, hi - lo));
      const double inside = (r == 1 && glazed) ? -0.9 : 0.1;
      panel_m += inner * inside + bevel * (lit * 0.8 - (1.0 - lit) * 0.8);
    }
  }
  const double handle = c.Box(x, width - frame_w - 0.13, width - frame_w - 0.05) * c.Box(v, 0.98, 1.03);
  const double plate = c.Box(x, width - frame_w - 0.1, width - frame_w - 0.07) * c.Box(v, 0.85, 1.1);
  const double kick = c.Box(x, frame_w, width - frame_w) * c.Box(v, 0.0, 0.2);
  const double leaf_m = leaf_shade + grain + panel_m + 1.2 * std::max(handle, plate) + 0.4 * kick;
  const double wall = 0.15 * c.Fbm(u, v, 1.5, 1.5, 2, 0.5, 75);
  const double m = leaf * leaf_m + frame * -0.7 + (1.0 - door) * wall;
  // The door's detail fades out as a whole, to its mean.
  return wall + c.Fade(width) * (m - wall - kDetailMean);
}

// Signs: rows of glyphs built from 9 strokes (a segment font) in high
// contrast on a plain plate, word gaps and solid logo blocks. Light or dark
// lettering; the plate level keeps the mean.
double Sign(const Ctx& c, double u, double v) {
  const double th = c.Param(81, 0.1, 0.3), gw = 0.6 * th, sw = 0.14 * th;
  const double line = 1.7 * th, pitch = 1.3 * gw;
  const double ink = c.Param(82, 0.0, 1.0) < 0.5 ? 0.9 : -0.9;  // light or dark lettering
  const int row = FloorInt(v / line), col = FloorInt(u / pitch);
  const double x = u - col * pitch, y = v - row * line - 0.35 * th;
  const uint32_t h = c.CellHash(col, row, 83);
  const double kind = U01(h);
  double cov = 0.0;
  if (kind < 0.05) {  // a solid logo block
    cov = c.Box(x, 0.0, gw) * c.Box(y, 0.0, th);
  } else if (kind > 0.2) {  // a glyph (else a word gap)
    // Strokes, each present with probability 1/4 (at least one): horizontal
    // ones at the bottom, middle, top; verticals left/right of the lower and
    // upper halves; a full and a half centre vertical.
    const uint32_t strokes = (Mix(h) & Mix(h + 1)) | (1u << (h & 7u));
    const double hx = c.Box(x, 0.0, gw);
    const double xl = c.Box(x, 0.0, sw), xr = c.Box(x, gw - sw, gw), xc = c.Box(x, 0.5 * (gw - sw), 0.5 * (gw + sw));
    const double yb = c.Box(y, 0.0, sw), ym = c.Box(y, 0.5 * (th - sw), 0.5 * (th + sw)), yt = c.Box(y, th - sw, th);
    const double ylo = c.Box(y, 0.0, 0.5 * th), yhi = c.Box(y, 0.5 * th, th), yall = c.Box(y, 0.0, th);
    const double parts[9] = {hx * yb, hx * ym, hx * yt, xl * ylo, xr * ylo, xl * yhi, xr * yhi, xc * yall, xc * ylo};
    double empty = 1.0;
    for (int s = 0; s < 9; ++s) {
      if (strokes & (1u << s)) empty *= 1.0 - parts[s];
    }
    cov = 1.0 - empty;
  }
  // Expected ink over a glyph's box (blocks 0.05, strokes 0.8 x kStrokeInk,
  // measured), spread over the glyph cell.
  constexpr double kStrokeInk = 0.38;
  const double ink_fraction = (0.05 + 0.8 * kStrokeInk) * (gw * th) / (pitch * line);
  const double plate = -ink_fraction * ink / (1.0 - ink_fraction);  // zero mean
  const double fade = c.Fade(std::min(pitch, line));
  return fade * (plate + cov * (ink - plate)) + 0.1 * c.Fbm(u, v, 1.0, 1.0, 2, 0.6, 85);
}

// Car side (v = height above the ground): dark sill and tyres, paint with
// horizontally smeared reflections, chrome belt line, window band with
// pillars, door seams and handles, wheels.
double CarBody(const Ctx& c, double u, double v) {
  constexpr double kDetailMean = -0.2;  // of the detail over 0..1.5 m, measured
  const double length = c.Param(91, 4.0, 4.8);
  const double belt = c.Param(92, 0.9, 1.0), roof = belt + c.Param(93, 0.35, 0.45);
  const int i = FloorInt(u / length);
  const double x = u - i * length;
  // Per-car shade; light from the sky brightens the upper panels.
  const double paint = 0.15 * Sym(c.CellHash(i, 0, 94)) * c.Fade(length) +
                       c.Fade(1.5) * 0.35 * (std::min(v, 1.5) - 0.75) + 0.25 * c.Fbm(u, v, 0.8, 0.08, 3, 0.55, 95);
  const double glass = -0.85 + 0.25 * c.Fbm(u, v, 0.5, 0.1, 2, 0.5, 96);
  // Pillars: A, B, C at fixed fractions of the length.
  const double pillars = std::max({c.Box(x, 0.26 * length, 0.3 * length), c.Box(x, 0.49 * length, 0.53 * length),
                                   c.Box(x, 0.76 * length, 0.8 * length)});
  const double window = c.Box(v, belt + 0.03, roof) * c.Box(x, 0.27 * length, 0.79 * length) * (1.0 - pillars);
  const double chrome = c.Box(v, belt, belt + 0.03);
  const double sill = c.Box(v, 0.18, 0.32);
  const double seams = std::max(c.Box(x, 0.51 * length - 0.002, 0.51 * length + 0.002),
                                c.Box(x, 0.3 * length - 0.002, 0.3 * length + 0.002)) *
                       c.Box(v, 0.3, belt);
  const double handles = (c.Box(x, 0.43 * length, 0.47 * length) + c.Box(x, 0.68 * length, 0.72 * length)) *
                         c.Box(v, belt - 0.12, belt - 0.09);
  // Wheels: tyre discs with bright rims, box-filtered on the radius.
  double tyre = 0.0, rim = 0.0;
  for (const double cx : {0.18 * length, 0.82 * length}) {
    const double r = std::hypot(x - cx, v - 0.33);
    tyre = std::max(tyre, c.Step(0.33 - r));
    rim = std::max(rim, c.Step(0.2 - r));
  }
  double m = paint;
  m += window * (glass - m);
  m += chrome * (0.8 + 0.3 * paint - m);
  m += sill * (-0.6 + 0.3 * paint - m);
  m += seams * (-0.9 - m) + handles * (0.8 - m);
  const double rubber = -0.95 + 0.1 * c.Noise1(u, v, 0.05, 98);
  m += c.Step(0.18 - v) * (rubber - m);
  m += tyre * (rubber - m);
  m += rim * (0.6 + 0.3 * c.Noise1(x, v, 0.03, 97) - m);
  m += (1.0 - c.Step(roof - v)) * (paint + 0.3 - m);  // roof line and above: paint seen from above
  // The details (0.4 m window band and smaller) fade out together, to their
  // mean.
  return paint + c.Fade(0.4) * (m - paint - kDetailMean);
}

// Tree bark: vertical plates separated by dark furrows, lichen, streaks.
double Bark(const Ctx& c, double u, double v) {
  const double n = c.Fbm(u, v, 0.05, 0.5, 4, 0.6, 101);
  constexpr double kFurrowFraction = 0.311;  // P(|n| < 0.4)
  double furrow = kFurrowFraction;
  if (c.Fade(0.05) > 0.0) {
    const double dist = (0.4 - std::fabs(n)) * (0.05 / kNoiseGradient);
    furrow = kFurrowFraction + c.Fade(0.05) * (c.Step(dist) - kFurrowFraction);
  }
  double m = -1.0 * (furrow - kFurrowFraction);
  m += 0.3 * c.Fbm(u, v, 0.15, 1.5, 2, 0.6, 102) + 0.15 * c.Noise1(u, v * (1.0 / 3.0), 1.0, 105);
  m += 0.2 * c.Fbm(u, v, 0.01, 0.03, 3, 0.7, 103);
  m += 0.5 * (c.Mask(c.Fbm(u, v, 0.3, 0.3, 2, 0.6, 104), 1.5, kAbove1p5, 0.3) - kAbove1p5);
  return m;
}

// Foliage: blobs of leaves with per-leaf brightness and sunlit highlights,
// dark gaps between them, light and shadow over clumps.
double Foliage(const Ctx& c, double u, double v) {
  constexpr double kLeafFraction = 0.655;  // P(n > -0.4)
  const double leaves = c.Mask(c.Fbm(u, v, 0.09, 0.09, 3, 0.55, 111), -0.4, kLeafFraction, 0.09);
  const double gap = -0.9;
  const double leaf_base = -gap * (1.0 - kLeafFraction) / kLeafFraction;
  const double clumps = 0.4 * c.Fbm(u, v, 1.0, 1.0, 2, 0.5, 115);
  if (leaves == 0.0) return gap + clumps;
  double leaf = leaf_base + 0.35 * c.Noise1(u, v, 0.05, 112) + 0.15 * c.Fbm(u, v, 0.02, 0.02, 3, 0.7, 113);
  leaf += 0.9 * (c.Mask(c.Noise1(u, v, 0.035, 114), 1.5, kAbove1p5, 0.035) - kAbove1p5);
  return gap + leaves * (leaf - gap) + clumps;
}

// Metal poles: faint horizontal banding, vertical brushing, rust spots and
// the odd sticker.
double Metal(const Ctx& c, double u, double v) {
  double m = 0.15 * c.Fbm(u, v, 5.0, 0.4, 2, 0.5, 121);
  m += 0.08 * c.Fbm(u, v, 0.004, 0.3, 3, 0.7, 122);
  m -= 0.35 * (c.Mask(c.Fbm(u, v, 0.1, 0.1, 2, 0.6, 123), 2.0, kAbove2p0, 0.1) - kAbove2p0);
  // Stickers: one chance per 0.6 m x 1.5 m cell.
  const double cw = 0.6, ch = 1.5;
  const int i = FloorInt(u / cw), j = FloorInt(v / ch);
  const uint32_t h = c.CellHash(i, j, 124);
  constexpr double kStickerChance = 0.12;
  const double sticker_fraction = kStickerChance * (0.12 * 0.1) / (cw * ch);
  double sticker = 0.0;
  if (U01(h) < kStickerChance) {
    const double x0 = i * cw + 0.4 * cw * U01(Mix(h)), y0 = j * ch + 0.8 * ch * U01(Mix(h + 1));
    sticker = c.Box(u, x0, x0 + 0.12) * c.Box(v, y0, y0 + 0.1);
  }
  return m + 1.2 * (sticker - sticker_fraction);
}

// Deliberately almost featureless: very faint low-frequency variation and a
// faint paint stipple (contrast ~0.01).
double Blank(const Ctx& c, double u, double v) {
  return 0.02 * c.Fbm(u, v, 3.0, 3.0, 2, 0.5, 131) + 0.006 * c.Fbm(u, v, 0.02, 0.02, 3, 0.7, 132);
}

// Painted indoor wall: roller stipple, a skirting band at 0..0.1 m, and in
// some cells along the wall a poster (blocks and noise) or a framed picture,
// or a light switch.
double IndoorWall(const Ctx& c, double u, double v) {
  double m = 0.05 * c.Fbm(u, v, 2.0, 2.0, 2, 0.5, 141) + 0.04 * c.Fbm(u, v, 0.02, 0.02, 3, 0.7, 142);
  const double skirt_value = c.Param(143, 0.0, 1.0) < 0.5 ? -1.0 : 0.5;
  const double skirting = c.Fade(0.2) * c.Step(0.1 - v);
  const double shadow = c.Box(v, 0.1, 0.104);
  m += skirting * (skirt_value + 0.1 * c.Fbm(u, v, 0.02, 0.5, 3, 0.6, 144) - m) - 0.6 * shadow;

  const double cell = c.Param(145, 1.5, 3.0);
  const int i = FloorInt(u / cell);
  const uint32_t h = c.CellHash(i, 0, 146);
  const double kind = U01(h);
  const double fade = c.Fade(cell);
  if (fade == 0.0 || kind >= 0.65) return m;
  if (kind >= 0.55) {  // light switch
    const double x0 = i * cell + 0.1 + 0.2 * U01(Mix(h));
    const double plate = c.Box(u, x0, x0 + 0.08) * c.Box(v, 1.05, 1.13);
    const double rocker = c.Box(u, x0 + 0.025, x0 + 0.055) * c.Box(v, 1.07, 1.11);
    return m + fade * c.Fade(0.08) * (0.4 * plate - 0.6 * rocker);
  }
  const double w = 0.3 + 0.7 * U01(Mix(h)), ht = 0.4 + 0.6 * U01(Mix(h + 1));
  const double x0 = i * cell + (cell - w) * U01(Mix(h + 2)), y0 = 1.5 - 0.5 * ht + 0.3 * Sym(Mix(h + 3));
  const double item = c.Box(u, x0, x0 + w) * c.Box(v, y0, y0 + ht);
  if (item == 0.0) return m;
  const double x = u - x0, y = v - y0;
  double content;
  if (kind < 0.3) {  // poster: a few flat colour blocks plus painted detail
    const int bx = FloorInt(x / (0.25 * w)), by = FloorInt(y / (0.2 * ht));
    content = 1.1 * Sym(c.CellHash(bx + 16 * i, by, 147)) * c.Fade(0.2 * std::min(w, ht)) +
              0.5 * c.Fbm(x, y, 0.15, 0.15, 4, 0.6, 148 + h);
  } else {  // framed picture: dark frame, white mat, image
    const double inner = c.Box(x, 0.03, w - 0.03) * c.Box(y, 0.03, ht - 0.03);
    const double image = c.Box(x, 0.08, w - 0.08) * c.Box(y, 0.08, ht - 0.08);
    const double picture = 0.8 * c.Fbm(x, y, 0.3, 0.3, 4, 0.6, 149 + h) - 0.3;
    content = -1.2 + inner * (0.9 + 1.2) + image * (picture - 0.9);
  }
  // Items fade out with their own size too.
  return m + fade * c.Fade(std::min(w, ht)) * item * (content - m);
}

// Floor tiles: grout grid (optionally staggered rows), per-tile shade and an
// independent per-tile marble/terrazzo pattern, dirt across tiles.
double FloorTile(const Ctx& c, double u, double v) {
  const double sizes[4] = {0.3, 0.45, 0.5, 0.6};
  const double size = sizes[Mix(c.seed ^ 151u) & 3u];
  const double grout_w = c.Param(152, 0.003, 0.006);
  const double grout_value = c.Param(153, 0.0, 1.0) < 0.6 ? -0.9 : 0.6;
  const bool staggered = c.Param(154, 0.0, 1.0) < 0.3;
  const int j = FloorInt(v / size);
  const double x = u + (staggered && (j & 1) ? 0.5 * size : 0.0);
  const int i = FloorInt(x / size);
  const double grout = 1.0 - (1.0 - c.Lines(x, size, grout_w)) * (1.0 - c.Lines(v, size, grout_w));
  const double grout_fraction = 1.0 - (1.0 - grout_w / size) * (1.0 - grout_w / size);

  const uint32_t h = c.CellHash(i, j, 155);
  const double fade = c.Fade(size);
  double tile = -grout_fraction * grout_value / (1.0 - grout_fraction);
  tile += 0.15 * Sym(h) * fade;
  // The pattern's noise seed comes from the tile, so neighbours differ.
  if (fade > 0.0) {
    const Ctx tc{c.fp, c.inv_fp, c.seed ^ h};
    tile += fade * 0.2 * tc.Fbm(u, v, 0.15, 0.15, 5, 0.65, 156);
    tile += fade * 0.5 * (tc.Mask(tc.Noise1(u, v, 0.006, 157), 1.5, kAbove1p5, 0.006) - kAbove1p5);
  }
  const double dirt = 0.15 * c.Fbm(u, v, 1.5, 1.5, 2, 0.5, 158);
  return tile + grout * (grout_value - tile) + dirt;
}

// Suspended ceiling: T-bar grid on 0.6 m with dark reveals, fissured acoustic
// panels with per-panel shade, some light panels with louvres.
double Ceiling(const Ctx& c, double u, double v) {
  const double pu = 0.6, pv = c.Param(161, 0.0, 1.0) < 0.5 ? 0.6 : 1.2;
  const double bar = 0.024, reveal = 0.004;
  auto grid = [&](double w) { return 1.0 - (1.0 - c.Lines(u, pu, w)) * (1.0 - c.Lines(v, pv, w)); };
  const double bars = grid(bar), outer = grid(bar + 2.0 * reveal);
  const int i = FloorInt(u / pu), j = FloorInt(v / pv);
  const uint32_t h = c.CellHash(i, j, 162);
  const double fade = c.Fade(pu);
  constexpr double kLightChance = 0.1;
  const bool light = U01(h) < kLightChance;
  double panel = 0.1 * Sym(Mix(h)) * fade;
  // Light panels: a bright diffuser behind louvres on a 0.1 m grid.
  const double louvre_fraction = 1.0 - (1.0 - 0.08) * (1.0 - 0.08);
  if (light) {
    const double louvres = 1.0 - (1.0 - c.Lines(u, 0.1, 0.008)) * (1.0 - c.Lines(v, 0.1, 0.008));
    panel += fade * (1.0 - 1.2 * louvres);
  } else {
    panel += 0.12 * c.Fbm(u, v, 0.05, 0.05, 4, 0.7, 163);
    panel -= 0.7 * (c.Mask(c.Noise1(u, v, 0.004, 164), 1.5, kAbove1p5, 0.004) - kAbove1p5);
    const double fissure = std::fabs(c.Fbm(u, v, 0.02, 0.05, 2, 0.5, 165));
    panel -= 0.5 * c.Fade(0.02) * (c.Step((0.15 - fissure) * (0.02 / kNoiseGradient)) - 0.12);
  }
  const double bar_fraction = 1.0 - (1.0 - bar / pu) * (1.0 - bar / pv);
  const double reveal_fraction = 1.0 - (1.0 - (bar + 2 * reveal) / pu) * (1.0 - (bar + 2 * reveal) / pv) - bar_fraction;
  const double panel_mean = kLightChance * fade * (1.0 - 1.2 * louvre_fraction);
  const double level = -(panel_mean * (1.0 - bar_fraction - reveal_fraction) + 0.3 * bar_fraction - 1.0 * reveal_fraction) /
                       (1.0 - bar_fraction - reveal_fraction);
  const double m = level + panel;
  return m + (outer - bars) * (-1.0 - m) + bars * (0.3 - m);
}

}  // namespace

double Albedo(const Material& material, const Eigen::Vector2d& uv, double footprint_m) {
  const double fp = footprint_m > kMinFootprint ? footprint_m : kMinFootprint;  // also maps NaN to the minimum
  const Ctx c{fp, 1.0 / fp, material.seed};
  const double u = uv.x(), v = uv.y();
  double m = 0.0;
  switch (material.texture) {
    case TextureKind::kAsphalt: m = Asphalt(c, u, v); break;
    case TextureKind::kRoadMarking: m = RoadMarking(c, u, v); break;
    case TextureKind::kGrass: m = Grass(c, u, v); break;
    case TextureKind::kBrick: m = Brick(c, u, v); break;
    case TextureKind::kConcrete: m = Concrete(c, u, v); break;
    case TextureKind::kWindowFacade: m = WindowFacade(c, u, v); break;
    case TextureKind::kDoor: m = Door(c, u, v); break;
    case TextureKind::kSign: m = Sign(c, u, v); break;
    case TextureKind::kCarBody: m = CarBody(c, u, v); break;
    case TextureKind::kBark: m = Bark(c, u, v); break;
    case TextureKind::kFoliage: m = Foliage(c, u, v); break;
    case TextureKind::kMetal: m = Metal(c, u, v); break;
    case TextureKind::kBlank: m = Blank(c, u, v); break;
    case TextureKind::kIndoorWall: m = IndoorWall(c, u, v); break;
    case TextureKind::kFloorTile: m = FloorTile(c, u, v); break;
    case TextureKind::kCeiling: m = Ceiling(c, u, v); break;
  }
  const double a = Clamp01(material.albedo);
  return SoftClamp01(a + material.contrast * 2.0 * a * (1.0 - a) * m);
}

}  // namespace pdlvo::synthetic
