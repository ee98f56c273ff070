// Candidate geometry contexts, measured before any goes into the format.
//
// For one model at one --error, the ideal code length (sum of -log2 p, the
// adaptive models and the logistic mixer of the codec, nothing learns ahead)
// of every vertex's normal bin and tangent bins under each candidate: the
// isoz contexts of format 2.0 ("current"), single contexts and mixes of them,
// predictions from the decoded neighbours (their displacement projected, or
// their position: "geo"), 26-neighbour states, mixer weight sets, and an APM
// stage. Prints b/v per candidate ("N" normal, "T" the two tangents).
// benchmarks/README.md ("Mixed geometry") has what it found; the codec's
// mixes are "mix cur, face, corners" (N) and "mix4 e x qz, tn x qz" (T).
//
//   isoz_bench_geometry_contexts INPUT [--iso V] [--error E]
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <unordered_map>

#include "bench_common.h"
#include "isoz/core/codec/geometry_coding.h"
#include "isoz/core/codec/geometry_params.h"
#include "isoz/core/codec/local_frame.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/entropy/logistic_mixer.h"
#include "isoz/core/octree/cell_key.h"
#include "isoz/input/vertex_placement.h"

using namespace isoz;

struct Cost {
  double bits = 0;
  void add(const BitModel& m, int bit) {
    double p = m.p1() / 65536.0;
    bits += -std::log2(bit ? p : 1 - p);
  }
  void addp(std::uint32_t p16, int bit) {
    double p = p16 / 65536.0;
    bits += -std::log2(bit ? p : 1 - p);
  }
};

// Code value with binary tree nodes from K context tables mixed (K=1: plain).
struct Coder {
  int bins, bits, nodes;
  std::vector<std::vector<BitModel>> tables;  // per input, ctx*nodes
  std::vector<std::size_t> sizes;
  LogisticMixer<1> m1{0};
  std::vector<std::array<std::int32_t, 8>> dummy;
  Cost cost;
  Coder(int b, std::vector<std::size_t> ctxCounts) : bins(b) {
    bits = binBits(b);
    nodes = 1 << bits;
    for (auto c : ctxCounts) tables.emplace_back(c * nodes);
  }
  // One digit loop for both: `refine(p, node, bit)` gives the probability
  // coded from the mixed one (and may learn from the bit).
  template <int N, class Refine>
  void codeMixedWith(LogisticMixer<N>& mixer, std::size_t set, const std::array<std::size_t, N>& ctx, int value,
                     Refine&& refine) {
    int node = 1;
    for (int b = bits - 1; b >= 0; --b) {
      const int bit = (value >> b) & 1;
      std::array<const BitModel*, N> at;
      for (int m = 0; m < N; ++m) at[m] = &tables[m][ctx[m] * nodes + node];
      mixer.mixAndUpdate(set * nodes + node, at, [&](std::uint32_t p) {
        cost.addp(refine(p, node, bit), bit);
        return bit;
      });
      for (int m = 0; m < N; ++m) tables[m][ctx[m] * nodes + node].update(bit);
      node = node * 2 + bit;
    }
  }
  template <int N>
  void codeMixed(LogisticMixer<N>& mixer, std::size_t set, const std::array<std::size_t, N>& ctx, int value) {
    codeMixedWith<N>(mixer, set, ctx, value, [](std::uint32_t p, int, int) { return p; });
  }
  // mixed then APM keyed by actx (per node), final = (p + 3 apm)/4
  std::vector<std::array<std::uint16_t, 33>> apm;
  int apmRate = 7;
  template <int N>
  void codeMixedApm(LogisticMixer<N>& mixer, std::size_t set, const std::array<std::size_t, N>& ctx, std::size_t actx,
                    std::size_t actxCount, int value) {
    if (apm.empty()) {
      apm.resize(actxCount * nodes);
      for (auto& a : apm)
        for (int j = 0; j < 33; ++j) a[j] = std::uint16_t(detail::squash((j - 16) * 128) * 16);
    }
    codeMixedWith<N>(mixer, set, ctx, value, [&](std::uint32_t p, int node, int bit) {
      const int st = detail::stretch(p) + 2048;  // 0..4095
      const int lo = st >> 7, w = st & 127;
      auto& a = apm[actx * nodes + node];
      const int pa = (a[lo] * (128 - w) + a[lo + 1] * w) >> 7;
      std::uint32_t pf = (p + 3 * std::uint32_t(pa)) / 4;
      pf = std::min<std::uint32_t>(65536 - 31, std::max<std::uint32_t>(31, pf));
      const int target = bit ? 65535 : 0;
      a[lo] += (target - a[lo]) * (128 - w) >> (apmRate + 7);
      a[lo + 1] += (target - a[lo + 1]) * w >> (apmRate + 7);
      return pf;
    });
  }
  void code(std::size_t ctx, int value) {
    int node = 1;
    for (int b = bits - 1; b >= 0; --b) {
      const int bit = (value >> b) & 1;
      BitModel& m = tables[0][ctx * nodes + node];
      cost.add(m, bit);
      m.update(bit);
      node = node * 2 + bit;
    }
  }
};

int main(int argc, char** argv) {
  CLI::App app{"isoz geometry contexts lab: ideal code lengths of candidate geometry contexts"};
  bench::InputArgs in;
  in.add(app);
  double E = 0.025;
  app.add_option("--error", E);
  CLI11_PARSE(app, argc, argv);
  const InputGrid grid = loadInput(in.path, in.options());
  BuiltOctree built = buildOctree(grid);
  const SignOctree& oct = built.octree;
  const Placement place = defaultPlacement(grid);
  const std::vector<Vec3> exact = placeVertices(grid, oct, surfaceVertices(oct), place);
  GeometryResiduals res = geometryResiduals(oct, exact);
  EncodeOptions opt;
  opt.normalError = E;
  GeometryParams P = chooseGeometryParams(opt, {res});
  const auto& V = res.vertices;
  const std::size_t n = V.size();
  SheetFrameCache frames;
  std::vector<int> qz(n), qx(n), qy(n);
  std::vector<Vec3> nrm(n), c(n);  // normal, predicted position (lattice)
  std::vector<std::array<Vec3, 3>> ax(n);
  const auto& finest = oct.level(oct.depth());
  std::unordered_map<Key, std::uint32_t> first;
  for (std::size_t i = 0; i < n; ++i) {
    qx[i] = P.quantize(0, res.residual[i][0]);
    qy[i] = P.quantize(1, res.residual[i][1]);
    qz[i] = P.quantize(2, res.residual[i][2]);
    const LocalFrame& f = frames.get(V[i].corners, V[i].edges);
    const Key k = finest[V[i].cell].key;
    first.emplace(k, std::uint32_t(i));
    nrm[i] = f.axis[2];
    ax[i] = f.axis;
    c[i] = {keyX(k) + f.origin[0], keyY(k) + f.origin[1], keyZ(k) + f.origin[2]};
  }
  const int Bn = P.binsNormal, Bt = P.binsTangent;
  std::printf("V %zu bins %d/%d\n", n, Bt, Bn);
  auto dot = [](const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  // neighbours: earlier vertices (first of cell) in 26-neighbourhood; face ones flagged
  std::vector<std::vector<std::pair<std::uint32_t, int>>> nb(n);  // (j, manhattan dist)
  for (std::size_t i = 0; i < n; ++i) {
    const Key k = finest[V[i].cell].key;
    const long x = keyX(k), y = keyY(k), z = keyZ(k);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!dx && !dy && !dz) continue;
          if (x + dx < 0 || y + dy < 0 || z + dz < 0) continue;
          auto it = first.find(packKey(std::uint32_t(x + dx), std::uint32_t(y + dy), std::uint32_t(z + dz)));
          if (it == first.end() || it->second >= i) continue;
          nb[i].push_back({it->second, std::abs(dx) + std::abs(dy) + std::abs(dz)});
        }
  }
  auto deqz = [&](int q) { return P.dequantize(2, q); };
  auto deqx = [&](int q) { return P.dequantize(0, q); };
  auto binOf = [&](double r) { return P.quantize(2, r); };
  // features
  std::vector<int> stFace(n), stGeo(n), stGeo26(n), stDisp26(n), cnt26(n), stPlane(n);
  std::vector<double> predGeo26(n);
  for (std::size_t i = 0; i < n; ++i) {
    double sd = 0, sg = 0, sg26 = 0, sd26 = 0, w26 = 0;
    int cf = 0;
    for (auto [j, d] : nb[i]) {
      const Vec3 pj{c[j][0] + deqz(qz[j]) * nrm[j][0], c[j][1] + deqz(qz[j]) * nrm[j][1],
                    c[j][2] + deqz(qz[j]) * nrm[j][2]};
      const double g = dot(nrm[i], Vec3{pj[0] - c[i][0], pj[1] - c[i][1], pj[2] - c[i][2]});
      const double dd = deqz(qz[j]) * dot(nrm[i], nrm[j]);
      const double w = d == 1 ? 1.0 : (d == 2 ? 0.5 : 0.25);
      if (d == 1) sd += dd, sg += g, ++cf;
      sg26 += w * g, sd26 += w * dd, w26 += w;
    }
    stFace[i] = cf ? 1 + binOf(sd / cf) : 0;
    stGeo[i] = cf ? 1 + binOf(sg / cf) : 0;
    stGeo26[i] = w26 > 0 ? 1 + binOf(sg26 / w26) : 0;
    stDisp26[i] = w26 > 0 ? 1 + binOf(sd26 / w26) : 0;
    cnt26[i] = std::min<int>(3, int(nb[i].size()) / 3);
  }
  const std::size_t B1 = Bn + 1;
  auto runN = [&](const char* name, std::function<double()> f) { std::printf("N %-28s %.4f b/v\n", name, f() / n); };
  runN("corners x face (current)", [&] {
    Coder k(Bn, {256 * B1});
    for (std::size_t i = 0; i < n; ++i) k.code(V[i].corners * B1 + stFace[i], qz[i]);
    return k.cost.bits;
  });
  runN("face only", [&] {
    Coder k(Bn, {B1});
    for (std::size_t i = 0; i < n; ++i) k.code(stFace[i], qz[i]);
    return k.cost.bits;
  });
  runN("corners only", [&] {
    Coder k(Bn, {256});
    for (std::size_t i = 0; i < n; ++i) k.code(V[i].corners, qz[i]);
    return k.cost.bits;
  });
  runN("geo face only", [&] {
    Coder k(Bn, {B1});
    for (std::size_t i = 0; i < n; ++i) k.code(stGeo[i], qz[i]);
    return k.cost.bits;
  });
  runN("corners x geo face", [&] {
    Coder k(Bn, {256 * B1});
    for (std::size_t i = 0; i < n; ++i) k.code(V[i].corners * B1 + stGeo[i], qz[i]);
    return k.cost.bits;
  });
  runN("geo26 only", [&] {
    Coder k(Bn, {B1});
    for (std::size_t i = 0; i < n; ++i) k.code(stGeo26[i], qz[i]);
    return k.cost.bits;
  });
  runN("disp26 only", [&] {
    Coder k(Bn, {B1});
    for (std::size_t i = 0; i < n; ++i) k.code(stDisp26[i], qz[i]);
    return k.cost.bits;
  });
  runN("corners x disp26", [&] {
    Coder k(Bn, {256 * B1});
    for (std::size_t i = 0; i < n; ++i) k.code(V[i].corners * B1 + stDisp26[i], qz[i]);
    return k.cost.bits;
  });
  runN("corners x geo26", [&] {
    Coder k(Bn, {256 * B1});
    for (std::size_t i = 0; i < n; ++i) k.code(V[i].corners * B1 + stGeo26[i], qz[i]);
    return k.cost.bits;
  });
  runN("mix cur, face, corners", [&] {
    Coder k(Bn, {256 * B1, B1, 256});
    LogisticMixer<3> mx(k.nodes);
    for (std::size_t i = 0; i < n; ++i)
      k.codeMixed<3>(mx, 0, {V[i].corners * B1 + stFace[i], std::size_t(stFace[i]), V[i].corners}, qz[i]);
    return k.cost.bits;
  });
  runN("mix cur, disp26, geo26", [&] {
    Coder k(Bn, {256 * B1, B1, B1});
    LogisticMixer<3> mx(k.nodes);
    for (std::size_t i = 0; i < n; ++i)
      k.codeMixed<3>(mx, 0, {V[i].corners * B1 + stFace[i], std::size_t(stDisp26[i]), std::size_t(stGeo26[i])}, qz[i]);
    return k.cost.bits;
  });
  runN("mix cur, c x disp26, c x geo26", [&] {
    Coder k(Bn, {256 * B1, 256 * B1, 256 * B1});
    LogisticMixer<3> mx(k.nodes);
    for (std::size_t i = 0; i < n; ++i)
      k.codeMixed<3>(mx, 0,
                     {V[i].corners * B1 + stFace[i], V[i].corners * B1 + stDisp26[i], V[i].corners * B1 + stGeo26[i]},
                     qz[i]);
    return k.cost.bits;
  });
  runN("mix4 cur, d26, g26, disp26xgeo26", [&] {
    Coder k(Bn, {256 * B1, B1, B1, B1 * B1});
    LogisticMixer<4> mx(k.nodes);
    for (std::size_t i = 0; i < n; ++i)
      k.codeMixed<4>(mx, 0,
                     {V[i].corners * B1 + stFace[i], std::size_t(stDisp26[i]), std::size_t(stGeo26[i]),
                      stDisp26[i] * B1 + stGeo26[i]},
                     qz[i]);
    return k.cost.bits;
  });
  // tangents
  auto runT = [&](const char* name, std::function<double()> f) { std::printf("T %-28s %.4f b/v\n", name, f() / n); };
  const std::size_t tc = 256 * 4;
  runT("corners x sheet (current)", [&] {
    Coder kx(Bt, {tc}), ky(Bt, {tc});
    for (std::size_t i = 0; i < n; ++i) {
      kx.code(V[i].corners * 4 + V[i].sheet, qx[i]);
      ky.code(V[i].corners * 4 + V[i].sheet, qy[i]);
    }
    return kx.cost.bits + ky.cost.bits;
  });
  runT("x: +qz ctx", [&] {
    Coder kx(Bt, {tc * Bn}), ky(Bt, {tc * Bn});
    for (std::size_t i = 0; i < n; ++i) {
      kx.code((V[i].corners * 4 + V[i].sheet) * Bn + qz[i], qx[i]);
      ky.code((V[i].corners * 4 + V[i].sheet) * Bn + qz[i], qy[i]);
    }
    return kx.cost.bits + ky.cost.bits;
  });
  runT("mix cur, qz, y|x", [&] {
    Coder kx(Bt, {tc, std::size_t(Bn), 1}), ky(Bt, {tc, std::size_t(Bn), std::size_t(Bt)});
    LogisticMixer<3> mx(kx.nodes), my(ky.nodes);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t t = V[i].corners * 4 + V[i].sheet;
      kx.codeMixed<3>(mx, 0, {t, std::size_t(qz[i]), 0}, qx[i]);
      ky.codeMixed<3>(my, 0, {t, std::size_t(qz[i]), std::size_t(qx[i])}, qy[i]);
    }
    return kx.cost.bits + ky.cost.bits;
  });

  // more normal variants
  std::vector<int> nEdges(n);
  for (std::size_t i = 0; i < n; ++i) nEdges[i] = __builtin_popcount(V[i].edges);
  runN("mix4 cur, face, corners, disp26", [&] {
    Coder k(Bn, {256 * B1, B1, 256, B1});
    LogisticMixer<4> mx(k.nodes);
    for (std::size_t i = 0; i < n; ++i)
      k.codeMixed<4>(mx, 0,
                     {V[i].corners * B1 + stFace[i], std::size_t(stFace[i]), V[i].corners, std::size_t(stDisp26[i])},
                     qz[i]);
    return k.cost.bits;
  });
  runN("mix4 +edges x disp26", [&] {
    Coder k(Bn, {256 * B1, B1, 256, 13 * B1});
    LogisticMixer<4> mx(k.nodes);
    for (std::size_t i = 0; i < n; ++i)
      k.codeMixed<4>(
          mx, 0, {V[i].corners * B1 + stFace[i], std::size_t(stFace[i]), V[i].corners, nEdges[i] * B1 + stDisp26[i]},
          qz[i]);
    return k.cost.bits;
  });
  runN("mix5 cur face corners d26 e*d26", [&] {
    Coder k(Bn, {256 * B1, B1, 256, B1, 13 * B1});
    LogisticMixer<5> mx(k.nodes);
    for (std::size_t i = 0; i < n; ++i)
      k.codeMixed<5>(mx, 0,
                     {V[i].corners * B1 + stFace[i], std::size_t(stFace[i]), V[i].corners, std::size_t(stDisp26[i]),
                      nEdges[i] * B1 + stDisp26[i]},
                     qz[i]);
    return k.cost.bits;
  });
  runN("mix5, sets by face>0", [&] {
    Coder k(Bn, {256 * B1, B1, 256, B1, 13 * B1});
    LogisticMixer<5> mx(4 * k.nodes);
    for (std::size_t i = 0; i < n; ++i)
      k.codeMixed<5>(mx, std::size_t(stFace[i] > 0) + 2 * (stDisp26[i] > 0),
                     {V[i].corners * B1 + stFace[i], std::size_t(stFace[i]), V[i].corners, std::size_t(stDisp26[i]),
                      nEdges[i] * B1 + stDisp26[i]},
                     qz[i]);
    return k.cost.bits;
  });
  runN("mix5 face x d26 instead", [&] {
    Coder k(Bn, {256 * B1, B1 * B1, 256, B1, 13 * B1});
    LogisticMixer<5> mx(k.nodes);
    for (std::size_t i = 0; i < n; ++i)
      k.codeMixed<5>(mx, 0,
                     {V[i].corners * B1 + stFace[i], stFace[i] * B1 + stDisp26[i], V[i].corners,
                      std::size_t(stDisp26[i]), nEdges[i] * B1 + stDisp26[i]},
                     qz[i]);
    return k.cost.bits;
  });
  // tangent neighbour states
  std::vector<int> tnx(n), tny(n);
  auto binT = [&](double r) { return P.quantize(0, r); };
  for (std::size_t i = 0; i < n; ++i) {
    double sx = 0, sy = 0;
    int cf = 0;
    for (auto [j, d] : nb[i]) {
      if (d != 1) continue;
      Vec3 t{0, 0, 0};
      for (int k = 0; k < 3; ++k) t[k] = deqx(qx[j]) * ax[j][0][k] + deqx(qy[j]) * ax[j][1][k];
      sx += dot(t, ax[i][0]);
      sy += dot(t, ax[i][1]);
      ++cf;
    }
    tnx[i] = cf ? 1 + binT(sx / cf) : 0;
    tny[i] = cf ? 1 + binT(sy / cf) : 0;
  }
  const std::size_t T1 = Bt + 1;
  runT("mix4 cur, qz, y|x, tn", [&] {
    Coder kx(Bt, {tc, std::size_t(Bn), 1, T1}), ky(Bt, {tc, std::size_t(Bn), std::size_t(Bt), T1});
    LogisticMixer<4> mx(kx.nodes), my(ky.nodes);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t t = V[i].corners * 4 + V[i].sheet;
      kx.codeMixed<4>(mx, 0, {t, std::size_t(qz[i]), 0, std::size_t(tnx[i])}, qx[i]);
      ky.codeMixed<4>(my, 0, {t, std::size_t(qz[i]), std::size_t(qx[i]), std::size_t(tny[i])}, qy[i]);
    }
    return kx.cost.bits + ky.cost.bits;
  });
  runT("mix4 cur, e x qz, y|x, tn", [&] {
    Coder kx(Bt, {tc, 13 * std::size_t(Bn), 1, T1}), ky(Bt, {tc, 13 * std::size_t(Bn), std::size_t(Bt), T1});
    LogisticMixer<4> mx(kx.nodes), my(ky.nodes);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t t = V[i].corners * 4 + V[i].sheet;
      kx.codeMixed<4>(mx, 0, {t, nEdges[i] * Bn + std::size_t(qz[i]), 0, std::size_t(tnx[i])}, qx[i]);
      ky.codeMixed<4>(my, 0, {t, nEdges[i] * Bn + std::size_t(qz[i]), std::size_t(qx[i]), std::size_t(tny[i])}, qy[i]);
    }
    return kx.cost.bits + ky.cost.bits;
  });
  runT("mix5 cur, qz, y|x, tn, c x qz", [&] {
    Coder kx(Bt, {tc, std::size_t(Bn), 1, T1, tc * Bn}), ky(Bt, {tc, std::size_t(Bn), std::size_t(Bt), T1, tc * Bn});
    LogisticMixer<5> mx(kx.nodes), my(ky.nodes);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t t = V[i].corners * 4 + V[i].sheet;
      kx.codeMixed<5>(mx, 0, {t, std::size_t(qz[i]), 0, std::size_t(tnx[i]), t * Bn + qz[i]}, qx[i]);
      ky.codeMixed<5>(my, 0, {t, std::size_t(qz[i]), std::size_t(qx[i]), std::size_t(tny[i]), t * Bn + qz[i]}, qy[i]);
    }
    return kx.cost.bits + ky.cost.bits;
  });

  std::vector<int> nFace(n);
  for (std::size_t i = 0; i < n; ++i) {
    int cf = 0;
    for (auto [j, d] : nb[i]) cf += d == 1;
    nFace[i] = cf;
  }
  runN("mix3 sets by nFace", [&] {
    Coder k(Bn, {256 * B1, B1, 256});
    LogisticMixer<3> mx(4 * k.nodes);
    for (std::size_t i = 0; i < n; ++i)
      k.codeMixed<3>(mx, nFace[i], {V[i].corners * B1 + stFace[i], std::size_t(stFace[i]), V[i].corners}, qz[i]);
    return k.cost.bits;
  });
  runN("mix3 sets by stFace", [&] {
    Coder k(Bn, {256 * B1, B1, 256});
    LogisticMixer<3> mx(B1 * k.nodes);
    for (std::size_t i = 0; i < n; ++i)
      k.codeMixed<3>(mx, stFace[i], {V[i].corners * B1 + stFace[i], std::size_t(stFace[i]), V[i].corners}, qz[i]);
    return k.cost.bits;
  });
  runN("mix4 cur face corners, nFace x face; sets nFace", [&] {
    Coder k(Bn, {256 * B1, B1, 256, 4 * B1});
    LogisticMixer<4> mx(4 * k.nodes);
    for (std::size_t i = 0; i < n; ++i)
      k.codeMixed<4>(mx, nFace[i],
                     {V[i].corners * B1 + stFace[i], std::size_t(stFace[i]), V[i].corners, nFace[i] * B1 + stFace[i]},
                     qz[i]);
    return k.cost.bits;
  });
  runT("mix4 e x qz; sets by nFace", [&] {
    Coder kx(Bt, {tc, 13 * std::size_t(Bn), 1, T1}), ky(Bt, {tc, 13 * std::size_t(Bn), std::size_t(Bt), T1});
    LogisticMixer<4> mx(4 * kx.nodes), my(4 * ky.nodes);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t t = V[i].corners * 4 + V[i].sheet;
      kx.codeMixed<4>(mx, nFace[i], {t, nEdges[i] * Bn + std::size_t(qz[i]), 0, std::size_t(tnx[i])}, qx[i]);
      ky.codeMixed<4>(my, nFace[i], {t, nEdges[i] * Bn + std::size_t(qz[i]), std::size_t(qx[i]), std::size_t(tny[i])},
                      qy[i]);
    }
    return kx.cost.bits + ky.cost.bits;
  });
  runT("mix4 e x qz, tn x qz", [&] {
    Coder kx(Bt, {tc, 13 * std::size_t(Bn), 1, T1 * Bn}), ky(Bt, {tc, 13 * std::size_t(Bn), std::size_t(Bt), T1 * Bn});
    LogisticMixer<4> mx(kx.nodes), my(ky.nodes);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t t = V[i].corners * 4 + V[i].sheet;
      kx.codeMixed<4>(mx, 0, {t, nEdges[i] * Bn + std::size_t(qz[i]), 0, std::size_t(tnx[i]) * Bn + qz[i]}, qx[i]);
      ky.codeMixed<4>(
          my, 0, {t, nEdges[i] * Bn + std::size_t(qz[i]), std::size_t(qx[i]), std::size_t(tny[i]) * Bn + qz[i]}, qy[i]);
    }
    return kx.cost.bits + ky.cost.bits;
  });
  runT("mix4 e x qz, y|x x t, tn", [&] {
    Coder kx(Bt, {tc, 13 * std::size_t(Bn), 1, T1}), ky(Bt, {tc, 13 * std::size_t(Bn), std::size_t(Bt) * tc, T1});
    LogisticMixer<4> mx(kx.nodes), my(ky.nodes);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t t = V[i].corners * 4 + V[i].sheet;
      kx.codeMixed<4>(mx, 0, {t, nEdges[i] * Bn + std::size_t(qz[i]), 0, std::size_t(tnx[i])}, qx[i]);
      ky.codeMixed<4>(my, 0, {t, nEdges[i] * Bn + std::size_t(qz[i]), t * Bt + std::size_t(qx[i]), std::size_t(tny[i])},
                      qy[i]);
    }
    return kx.cost.bits + ky.cost.bits;
  });

  runT("NOQZ mix4 t, e, y|x, tn", [&] {
    Coder kx(Bt, {tc, 13, 1, T1}), ky(Bt, {tc, 13, std::size_t(Bt), T1});
    LogisticMixer<4> mx(kx.nodes), my(ky.nodes);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t t = V[i].corners * 4 + V[i].sheet;
      kx.codeMixed<4>(mx, 0, {t, std::size_t(nEdges[i]), 0, std::size_t(tnx[i])}, qx[i]);
      ky.codeMixed<4>(my, 0, {t, std::size_t(nEdges[i]), std::size_t(qx[i]), std::size_t(tny[i])}, qy[i]);
    }
    return kx.cost.bits + ky.cost.bits;
  });
  runT("NOQZ mix4 t, tn x e, y|x, tn x tn'", [&] {
    Coder kx(Bt, {tc, 13 * T1, T1, T1 * T1}), ky(Bt, {tc, 13 * T1, std::size_t(Bt) * T1, T1 * T1});
    LogisticMixer<4> mx(kx.nodes), my(ky.nodes);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t t = V[i].corners * 4 + V[i].sheet;
      kx.codeMixed<4>(mx, 0, {t, nEdges[i] * T1 + tnx[i], std::size_t(tny[i]), std::size_t(tnx[i] * T1 + tny[i])},
                      qx[i]);
      ky.codeMixed<4>(my, 0,
                      {t, nEdges[i] * T1 + tny[i], std::size_t(qx[i] * T1 + tny[i]), std::size_t(tny[i] * T1 + tnx[i])},
                      qy[i]);
    }
    return kx.cost.bits + ky.cost.bits;
  });

  runN("APM(face) on mix3", [&] {
    Coder k(Bn, {256 * B1, B1, 256});
    LogisticMixer<3> mx(k.nodes);
    for (std::size_t i = 0; i < n; ++i)
      k.codeMixedApm<3>(mx, 0, {V[i].corners * B1 + stFace[i], std::size_t(stFace[i]), V[i].corners}, stFace[i], B1,
                        qz[i]);
    return k.cost.bits;
  });
  runN("APM(d26) on mix3", [&] {
    Coder k(Bn, {256 * B1, B1, 256});
    LogisticMixer<3> mx(k.nodes);
    for (std::size_t i = 0; i < n; ++i)
      k.codeMixedApm<3>(mx, 0, {V[i].corners * B1 + stFace[i], std::size_t(stFace[i]), V[i].corners}, stDisp26[i], B1,
                        qz[i]);
    return k.cost.bits;
  });
  runN("APM(0) on mix3", [&] {
    Coder k(Bn, {256 * B1, B1, 256});
    LogisticMixer<3> mx(k.nodes);
    for (std::size_t i = 0; i < n; ++i)
      k.codeMixedApm<3>(mx, 0, {V[i].corners * B1 + stFace[i], std::size_t(stFace[i]), V[i].corners}, 0, 1, qz[i]);
    return k.cost.bits;
  });
  runT("APM(qz) on mix4 e x qz, tn x qz", [&] {
    Coder kx(Bt, {tc, 13 * std::size_t(Bn), 1, T1 * Bn}), ky(Bt, {tc, 13 * std::size_t(Bn), std::size_t(Bt), T1 * Bn});
    LogisticMixer<4> mx(kx.nodes), my(ky.nodes);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t t = V[i].corners * 4 + V[i].sheet;
      kx.codeMixedApm<4>(mx, 0, {t, nEdges[i] * Bn + std::size_t(qz[i]), 0, std::size_t(tnx[i]) * Bn + qz[i]}, tnx[i],
                         T1, qx[i]);
      ky.codeMixedApm<4>(my, 0,
                         {t, nEdges[i] * Bn + std::size_t(qz[i]), std::size_t(qx[i]), std::size_t(tny[i]) * Bn + qz[i]},
                         tny[i], T1, qy[i]);
    }
    return kx.cost.bits + ky.cost.bits;
  });

  runT("mix3 t, e x qz, tn x qz", [&] {
    Coder kx(Bt, {tc, 13 * std::size_t(Bn), T1 * Bn}), ky(Bt, {tc, 13 * std::size_t(Bn), T1 * Bn});
    LogisticMixer<3> mx(kx.nodes), my(ky.nodes);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t t = V[i].corners * 4 + V[i].sheet;
      kx.codeMixed<3>(mx, 0, {t, nEdges[i] * Bn + std::size_t(qz[i]), std::size_t(tnx[i]) * Bn + qz[i]}, qx[i]);
      ky.codeMixed<3>(my, 0, {t, nEdges[i] * Bn + std::size_t(qz[i]), std::size_t(tny[i]) * Bn + qz[i]}, qy[i]);
    }
    return kx.cost.bits + ky.cost.bits;
  });
  runT("mix3 t, e x qz, tn x qz x (y: qx)", [&] {
    Coder kx(Bt, {tc, 13 * std::size_t(Bn), T1 * Bn}), ky(Bt, {tc, 13 * std::size_t(Bn), T1 * Bn * Bt});
    LogisticMixer<3> mx(kx.nodes), my(ky.nodes);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t t = V[i].corners * 4 + V[i].sheet;
      kx.codeMixed<3>(mx, 0, {t, nEdges[i] * Bn + std::size_t(qz[i]), std::size_t(tnx[i]) * Bn + qz[i]}, qx[i]);
      ky.codeMixed<3>(my, 0, {t, nEdges[i] * Bn + std::size_t(qz[i]), (std::size_t(tny[i]) * Bn + qz[i]) * Bt + qx[i]},
                      qy[i]);
    }
    return kx.cost.bits + ky.cost.bits;
  });
  runN("mix2 cur, face", [&] {
    Coder k(Bn, {256 * B1, B1});
    LogisticMixer<2> mx(k.nodes);
    for (std::size_t i = 0; i < n; ++i)
      k.codeMixed<2>(mx, 0, {V[i].corners * B1 + stFace[i], std::size_t(stFace[i])}, qz[i]);
    return k.cost.bits;
  });
  return 0;
}
