// The velocity of isoz_make_sequence's liquid-like sequence: drops falling
// into a pool, spreading on impact, running to the tank's walls, climbing
// them and coming back over the top to fall again, under a churning flow.
// Exactly divergence-free, as an incompressible liquid's velocity is, smooth
// in time, and closed: tangential at the walls of a tank (the box [kWall,
// 1 - kWall]^3), so no liquid ever leaves it.
//
//   v = curl(w A),  A = A_drift + A_noise
//
// Any v = curl(w A) is divergence-free; w is a window that is 1 inside the
// tank and falls smoothly to 0 at its walls over kRamp, so at a wall
// v = grad w x A is tangential (grad w is the wall's normal). That is what
// keeps the liquid's volume: the first generator (2026-12-24, before this
// window) let the drift carry the spreading splash out of the cube and
// emptied the sequence by frame 195 of 240.
//
// A_drift: two 2-D stream functions, g/2 f(x) s(y) about z and -g/2 f(z) s(y)
// about x, so curl A_drift = g/2 (f(x) s'(y), -(f'(x) + f'(z)) s(y), f(z) s'(y)).
// f(u) = W/pi sin(pi (u - 1/2) / W) makes the fall fastest over the pool's
// middle; s(y) = tanh((y - floor) / L) above the pool's surface and 0 below
// it, so falling liquid slows as it meets the pool and spreads sideways (s'
// is largest there): a splash, without the pool itself being stirred by the
// drift. Beyond |u - 1/2| = W/2 the drift rises; the window turns it up the
// walls and back over the top: a closed circulation, so the liquid that has
// fallen falls again. g pulses slowly in time, so the spreading sheet breathes.
//
// A_noise: sum_i a_i e_i sin(k_i . x + w_i t + phi_i), a few fixed random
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
  static constexpr double kWall = 0.04;   // the tank's walls: [kWall, 1 - kWall] on every axis
  static constexpr double kRamp = 0.08;   // the window's width inside the walls

  // g: fall speed over the pool's middle; noise: the curl noise's typical speed
  // (both world units a frame); seed: the noise modes.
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
      m.e = e;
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
    openvdb::Vec3d a(0.0), curlA(0.0);
    potential(p, double(time), a, curlA);
    // curl(w A) = w curl A + grad w x A.
    openvdb::Vec3d gradW;
    const double w = window(p, gradW);
    const openvdb::Vec3d v = w * curlA + gradW.cross(a);
    return VectorType(float(v[0]), float(v[1]), float(v[2]));
  }

  VectorType operator()(const openvdb::Coord& ijk, ValueType time) const { return (*this)(ijk.asVec3d(), time); }

  // Whether p lies inside the tank (where the liquid may be).
  static bool inTank(const openvdb::Vec3d& p) {
    for (int i = 0; i < 3; ++i)
      if (p[i] <= kWall || p[i] >= 1 - kWall) return false;
    return true;
  }

 private:
  struct Mode {
    openvdb::Vec3d k, e, kxe;
    double a = 0, w = 0, phi = 0;
  };

  // A and curl A at p.
  void potential(const openvdb::Vec3d& p, double t, openvdb::Vec3d& a, openvdb::Vec3d& curlA) const {
    const double g = g_ * (1.0 + 0.4 * std::sin(2 * M_PI * t / 90.0));
    const double h = (p[1] - kFloor) / kLayer;
    if (h > 0) {
      const double s = std::tanh(h), ds = (1 - s * s) / kLayer;
      const double c = M_PI / kWidth;
      const double fx = std::sin(c * (p[0] - 0.5)) / c, fz = std::sin(c * (p[2] - 0.5)) / c;
      const double dfx = std::cos(c * (p[0] - 0.5)), dfz = std::cos(c * (p[2] - 0.5));
      a += 0.5 * g * openvdb::Vec3d(-fz * s, 0.0, fx * s);
      curlA += 0.5 * g * openvdb::Vec3d(fx * ds, -(dfx + dfz) * s, fz * ds);
    }
    for (const Mode& m : modes_) {
      const double phase = m.k.dot(p) + m.w * t + m.phi;
      a += m.e * (m.a * std::sin(phase));
      curlA += m.kxe * (m.a * std::cos(phase));
    }
  }

  // w(p) = prod_i r(d_i / kRamp), d_i the distance to the nearer wall on axis
  // i, r the smoothstep 3x^2 - 2x^3 clamped to [0, 1]; and its gradient.
  static double window(const openvdb::Vec3d& p, openvdb::Vec3d& grad) {
    double r[3], dr[3];
    for (int i = 0; i < 3; ++i) {
      const bool low = p[i] < 0.5;
      const double d = low ? p[i] - kWall : 1 - kWall - p[i];
      const double x = d / kRamp;
      if (x <= 0) {
        r[i] = 0, dr[i] = 0;
      } else if (x >= 1) {
        r[i] = 1, dr[i] = 0;
      } else {
        r[i] = x * x * (3 - 2 * x);
        dr[i] = 6 * x * (1 - x) / kRamp * (low ? 1.0 : -1.0);
      }
    }
    grad = openvdb::Vec3d(dr[0] * r[1] * r[2], r[0] * dr[1] * r[2], r[0] * r[1] * dr[2]);
    return r[0] * r[1] * r[2];
  }

  double g_;
  std::vector<Mode> modes_;
};

}  // namespace isoz::bench
