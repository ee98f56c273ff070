// The velocity of isoz_make_sequence's liquid-like sequence: drops falling
// into a pool, spreading on impact and merging with it, under a churning
// flow. Exactly divergence-free (every term is a curl or comes from a stream
// function), as an incompressible liquid's velocity is, and smooth in time.
//
//   v = gravity-like drift + curl noise
//
// Drift: two 2-D stream-function flows, psi = g f(x) s(y) in the x-y plane
// and the same in z-y, so v = g/2 (f(x) s'(y), -(f'(x) + f'(z)) s(y), f(z) s'(y))
// (div = g/2 (f'(x)s' - (f'(x) + f'(z))s' + f'(z)s') = 0). f(u) = W/pi sin(pi (u - 1/2) / W)
// makes the fall fastest over the pool's middle and still at its rim;
// s(y) = tanh((y - floor) / L) above the pool's surface and 0 below it, so
// falling liquid slows as it meets the pool and spreads sideways (s' is
// largest there): a splash, without the pool itself draining away. g
// varies in time (a slow pulse), so the sheet of spreading liquid breathes.
//
// Curl noise: A = sum_i a_i e_i sin(k_i . x + w_i t + phi_i), v = curl A =
// sum_i a_i cos(k_i . x + w_i t + phi_i) (k_i x e_i), a few fixed random
// modes (wavelengths 1/2 to 1/4 of the cube) drifting in phase over time.
//
// Units: world (the unit cube) per frame; time in frames.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include <openvdb/math/Transform.h>
#include <openvdb/math/Vec3.h>

namespace isoz::bench {

class LiquidField {
 public:
  using ValueType = float;
  using VectorType = openvdb::math::Vec3<float>;

  static constexpr double kFloor = 0.30;  // the pool's surface (y)
  static constexpr double kLayer = 0.08;  // s(y)'s length scale
  static constexpr double kWidth = 0.80;  // f's half period: the pool's span

  // g: fall speed over the pool's middle; noise: the curl noise's typical speed
  // (both world units a frame).
  LiquidField(double g, double noise, unsigned seed = 7) : g_(g) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> n(0.0, 1.0);
    const int modes = 6;
    for (int i = 0; i < modes; ++i) {
      Mode m;
      openvdb::Vec3d dir(n(rng), n(rng), n(rng));
      dir.normalize();
      const double wavelength = 0.5 / (1.0 + double(i % 3) * 0.5);  // 1/2, 1/3, 1/4
      m.k = dir * (2 * M_PI / wavelength);
      openvdb::Vec3d e(n(rng), n(rng), n(rng));
      e -= dir * e.dot(dir);
      e.normalize();
      m.kxe = m.k.cross(e);
      // |curl| = a |k|; the modes' speeds add in quadrature to about `noise`.
      m.a = noise / std::sqrt(double(modes)) / m.k.length();
      m.w = 2 * M_PI / (60.0 + 40.0 * u(rng));  // a period of 60-100 frames
      m.phi = 2 * M_PI * u(rng);
      modes_.push_back(m);
    }
  }

  openvdb::math::Transform transform() const { return openvdb::math::Transform(); }

  VectorType operator()(const openvdb::Vec3d& p, ValueType time) const {
    const double t = time;
    openvdb::Vec3d v(0.0);
    // Drift.
    const double g = g_ * (1.0 + 0.4 * std::sin(2 * M_PI * t / 90.0));
    const double h = (p[1] - kFloor) / kLayer;
    if (h > 0) {
      const double s = std::tanh(h), ds = (1 - s * s) / kLayer;
      const double c = M_PI / kWidth;
      const double fx = std::sin(c * (p[0] - 0.5)) / c, fz = std::sin(c * (p[2] - 0.5)) / c;
      const double dfx = std::cos(c * (p[0] - 0.5)), dfz = std::cos(c * (p[2] - 0.5));
      v += 0.5 * g * openvdb::Vec3d(fx * ds, -(dfx + dfz) * s, fz * ds);
    }
    // Curl noise.
    for (const Mode& m : modes_) v += m.kxe * (m.a * std::cos(m.k.dot(p) + m.w * t + m.phi));
    return VectorType(float(v[0]), float(v[1]), float(v[2]));
  }

  VectorType operator()(const openvdb::Coord& ijk, ValueType time) const { return (*this)(ijk.asVec3d(), time); }

 private:
  struct Mode {
    openvdb::Vec3d k, kxe;
    double a = 0, w = 0, phi = 0;
  };
  double g_;
  std::vector<Mode> modes_;
};

}  // namespace isoz::bench
