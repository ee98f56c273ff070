#include "isoz/core/codec/geometry_coding.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "isoz/core/codec/clamped_tangents.h"
#include "isoz/core/codec/geometry_params.h"
#include "isoz/core/codec/local_frame.h"
#include "isoz/core/codec/referenced_normal_rdo.h"
#include "isoz/core/codec/refined_references.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/codec/tangent_flags.h"
#include "isoz/core/entropy/range_coder.h"
#include "isoz/core/octree/bricks.h"
#include "isoz/core/reference/plane_fit.h"
#include "isoz/core/reference/sign_reference.h"
#include "isoz/core/util/parallel_for.h"

namespace isoz {
namespace {

// Lattice coordinates of the minimum corner of a finest-level cell.
Vec3 cellOrigin(const SignOctree& octree, std::uint32_t cell) {
  const Key k = octree.level(octree.depth())[cell].key;
  return {double(keyX(k)), double(keyY(k)), double(keyZ(k))};
}

// Position of a vertex from its (dequantised) residual in its local frame.
Vec3 placeVertex(const SignOctree& octree, const SurfaceVertex& v, const LocalFrame& frame, const Vec3& residual) {
  const Vec3 o = cellOrigin(octree, v.cell);
  const Vec3 p = frame.toCell(residual);
  return {o[0] + p[0], o[1] + p[1], o[2] + p[2]};
}

VertexFrames vertexFrames(const std::vector<SurfaceVertex>& vertices, SheetFrameCache& cache) {
  VertexFrames out;
  out.of.resize(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) out.of[i] = cache.index(vertices[i].corners, vertices[i].edges);
  out.frames = cache.frames();
  return out;
}

// A referenced vertex's reference (the previous frame's vertex) and its
// block vector: what the smooth motion's pairs are made of.
struct ReferenceChoice {
  std::size_t index = 0;
  std::array<int, 3> mv{0, 0, 0};
};

// 3.3: a reference's ReferenceBins[3], whose normal coordinate (shifted by
// the field) is `normal` (refined_references.h).
std::uint8_t refinedReferenceFlags(const GeometryParams& params, double normal, bool neighbouring) {
  const int quarter = referenceQuarter(params.quantizer(2).position(normal), params.binsNormal);
  return std::uint8_t((quarter << 1) | (neighbouring ? 1 : 0));
}

// Each vertex's ReferenceBins: of the previous frame's vertices in its unit
// cell, the one nearest its predicted position, in its frame, quantised.
// frameOf(i): vertex i's local frame. `local`, when given, receives that
// vertex's unquantised frame coordinates (zeros where the cell holds none;
// read for referenceTangents).
template <class FrameOf>
std::vector<ReferenceBins> referenceBins(const SignOctree& octree, const std::vector<SurfaceVertex>& vertices,
                                         FrameOf&& frameOf, const GeometryParams& params,
                                         const GeometryReference& reference, std::vector<Vec3>* local = nullptr,
                                         std::vector<ReferenceChoice>* chosen = nullptr) {
  std::vector<ReferenceBins> out(vertices.size(), ReferenceBins{0, 0, 0, 0});
  if (local) local->assign(vertices.size(), Vec3{0, 0, 0});
  if (chosen) chosen->assign(vertices.size(), ReferenceChoice{});
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const SurfaceVertex& v = vertices[i];
    const Vec3 o = cellOrigin(octree, v.cell);
    Vec3 g{o[0] + reference.offset[0], o[1] + reference.offset[1], o[2] + reference.offset[2]};
    std::array<int, 3> mv{0, 0, 0};
    if (reference.motion) {
      mv = reference.motion->at(std::int64_t(g[0]), std::int64_t(g[1]), std::int64_t(g[2]));
      for (int a = 0; a < 3; ++a) g[a] += mv[a];
    }
    // Lattice points: whole numbers, exactly.
    const std::int64_t gx = std::int64_t(g[0]), gy = std::int64_t(g[1]), gz = std::int64_t(g[2]);
    Vec3 best{0, 0, 0};
    double bestDistance = INFINITY;
    std::size_t bestIndex = 0;
    const LocalFrame& frame = frameOf(i);
    auto consider = [&](std::size_t first, int count) {
      for (int k = 0; k < count; ++k) {
        const Vec3& p = reference.frame->position(first + std::size_t(k));
        const Vec3 r = frame.toLocal({p[0] - g[0], p[1] - g[1], p[2] - g[2]});
        const double d = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        if (d < bestDistance) bestDistance = d, best = r, bestIndex = first + std::size_t(k);
      }
    };
    // The reference `best` taken: its bins, the normal one moved by the
    // smooth motion (3.2, smooth_motion.h), and what the caller reads. A
    // same-cell reference always; a neighbouring-cell one with 3.3.
    auto take = [&](bool neighbouring) {
      double normal = best[2];
      if (reference.smooth)
        normal += reference.smooth->shift(bestIndex, reference.frame->position(bestIndex), mv, frame.axis[2]);
      for (int a = 0; a < 2; ++a) out[i][std::size_t(a)] = std::uint8_t(1 + params.quantize(a, best[a]));
      out[i][2] = std::uint8_t(1 + params.quantize(2, normal));
      if (reference.refinedReferences) out[i][3] = refinedReferenceFlags(params, normal, neighbouring);
      if (local) (*local)[i] = best;
      if (chosen) (*chosen)[i] = ReferenceChoice{bestIndex, mv};
    };
    // The same cell first: where it holds vertices (the common case) the
    // neighbouring cells are not asked.
    std::size_t first = 0;
    const int same = reference.frame->cellVertices(gx, gy, gz, &first);
    if (same > 0) {
      consider(first, same);
      take(false);
      continue;
    }
    // Neighbouring cells, in z, y, x order from -1 to +1.
    const std::uint32_t around = reference.frame->neighbourhood(gx, gy, gz);
    if (around == 0) continue;
    for (std::uint32_t m = around; m; m &= m - 1) {
      const int cell = __builtin_ctz(m);
      const int count =
          reference.frame->cellVertices(gx + cell % 3 - 1, gy + cell / 3 % 3 - 1, gz + cell / 9 - 1, &first);
      consider(first, count);
    }
    if (!reference.refinedReferences) {
      out[i][2] = std::uint8_t(1 + params.quantize(2, best[2]));
      out[i][3] = 1;
      continue;
    }
    take(true);  // 3.3: as a same-cell reference, moved by the field too (refined_references.h)
  }
  return out;
}

// Whether vertex i takes its tangents from its reference (referenceTangents):
// its unit cell itself held previous vertices (not only a neighbouring one).
bool tangentsFromReference(const GeometryReference& reference, const std::vector<ReferenceBins>& bins, std::size_t i) {
  return reference.referenceTangents && bins[i][0] != 0;
}

// referenceTangents, before the tangent pass: such a vertex's tangent bins
// are its reference's (no bins are coded for it; later vertices' tangent
// contexts read these).
void referenceTangentBins(const GeometryReference& reference, const std::vector<ReferenceBins>& bins,
                          std::vector<std::uint8_t>& x, std::vector<std::uint8_t>& y) {
  for (std::size_t i = 0; i < bins.size(); ++i)
    if (tangentsFromReference(reference, bins, i))
      x[i] = std::uint8_t(bins[i][0] - 1), y[i] = std::uint8_t(bins[i][1] - 1);
}

// The tangent coordinate such a vertex is placed at: its reference's,
// clamped to the range of the tangent bins (where any bin would place it).
double referenceTangent(const GeometryParams& params, int axis, double t) {
  return std::min(std::max(t, double(params.lo[std::size_t(axis)])), double(params.hi[std::size_t(axis)]));
}

// referenceTangents, the encoder: the normal coordinate a vertex that takes
// its reference's tangents codes. Its own residual's would put it off the
// surface wherever the sheet's frame is tilted against the true surface (the
// error then grows with the tangent offset); so it takes the point at the
// reference's tangent coordinates on the plane through its input position
// fitted to it and its face neighbours' input positions. Encoder only (the
// decoder reads the bin). `targets`, when given, receives each such vertex's
// normal coordinate there where its bin may be optimised
// (referenced_normal_rdo.h), NaN elsewhere.
void normalsAtReferenceTangents(const SignOctree& octree, const GeometryParams& params,
                                const GeometryResiduals& residuals, const VertexFrames& frames,
                                const std::vector<std::uint32_t>& earlier, const GeometryReference& reference,
                                const std::vector<ReferenceBins>& bins, const std::vector<Vec3>& local,
                                std::vector<std::uint8_t>& z, std::vector<double>* targets = nullptr) {
  const std::vector<SurfaceVertex>& vertices = residuals.vertices;
  const std::size_t n = vertices.size();
  if (targets) targets->assign(n, NAN);
  if (earlier.size() != 3 * n) return;  // the paper scheme: no neighbours, its own residual
  std::vector<Vec3> position(n);
  for (std::size_t i = 0; i < n; ++i) position[i] = placeVertex(octree, vertices[i], frames[i], residuals.residual[i]);
  std::vector<std::uint32_t> later(3 * n, kNoNeighbour);  // the +x, +y, +z cells' vertices
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a)
      if (earlier[3 * i + std::size_t(a)] != kNoNeighbour)
        later[3 * std::size_t(earlier[3 * i + std::size_t(a)]) + std::size_t(a)] = std::uint32_t(i);
  for (std::size_t i = 0; i < n; ++i) {
    if (!tangentsFromReference(reference, bins, i)) continue;
    Vec3 points[7];
    std::size_t count = 0;
    points[count++] = position[i];
    for (const std::vector<std::uint32_t>* side : {&earlier, static_cast<const std::vector<std::uint32_t>*>(&later)})
      for (int a = 0; a < 3; ++a) {
        const std::uint32_t j = (*side)[3 * i + std::size_t(a)];
        if (j == kNoNeighbour) continue;
        const Vec3& p = position[j];
        const double dx = p[0] - position[i][0], dy = p[1] - position[i][1], dz = p[2] - position[i][2];
        if (dx * dx + dy * dy + dz * dz <= 2.5 * 2.5) points[count++] = p;  // another sheet's vertex is no neighbour
      }
    // The input surface's own normal where the encoder has it (the input
    // mesh's: a face neighbour's first vertex may sit on another sheet of a
    // thin splash, and tilt the fitted plane by tens of degrees).
    const bool given =
        i < reference.inputNormals.size() &&
        (reference.inputNormals[i][0] != 0 || reference.inputNormals[i][1] != 0 || reference.inputNormals[i][2] != 0);
    const Vec3 m = given ? reference.inputNormals[i] : fittedPlaneNormal(points, count);
    const LocalFrame& f = frames[i];
    double ml[3];
    for (int k = 0; k < 3; ++k) ml[k] = m[0] * f.axis[k][0] + m[1] * f.axis[k][1] + m[2] * f.axis[k][2];
    const Vec3& r = residuals.residual[i];
    double normal = r[2];
    if (std::fabs(ml[2]) >= 0.5) {  // within 60 degrees of the frame's normal; else its own residual
      const double tx = referenceTangent(params, 0, local[i][0]), ty = referenceTangent(params, 1, local[i][1]);
      const double shift = -(ml[0] * (tx - r[0]) + ml[1] * (ty - r[1])) / ml[2];
      normal += std::max(-1.0, std::min(1.0, shift));
    }
    z[i] = std::uint8_t(params.quantize(2, normal));
    const double tx = referenceTangent(params, 0, local[i][0]), ty = referenceTangent(params, 1, local[i][1]);
    if (reference.clampTangents) {  // 3.4: the bin for where the clamp places it (clamped_tangents.h)
      const Vec3 o = cellOrigin(octree, vertices[i].cell);
      const Vec3 input{position[i][0] - o[0], position[i][1] - o[1], position[i][2] - o[2]};
      z[i] = std::uint8_t(clampedNormalBin(f, params, tx, ty, z[i], input, m));
    }
    if (targets && (!reference.clampTangents || referencedBinsUnclamped(f, params, tx, ty, z[i])))
      (*targets)[i] = normal;
  }
}

// What both directions build before the two passes, from the octree, the
// parameters and the reference alone, so that the encoder and the decoder
// cannot drift apart: the models and the traversal, an inter frame's
// reference bins (and the tangent bins they give), and the isoz schemes'
// earlier face neighbours. `frames`: the vertices' frames (vertexFrames).
template <typename Coder>
struct GeometrySetup {
  GeometrySetup(const SignOctree& octree, const std::vector<SurfaceVertex>& vertices, const VertexFrames& frames,
                ContextScheme scheme, const GeometryParams& params, const GeometryReference& reference,
                std::vector<std::uint8_t> (&q)[3])
      : models(scheme, params.binsTangent, params.binsNormal, reference.frame != nullptr, reference.refinedReferences),
        traversal(scheme, params.binsTangent, params.binsNormal, models, reference.frame && reference.referenceTangents,
                  reference.tangentFlags ? &flags : nullptr, reference.refinedReferences) {
    if (reference.tangentFlags) flags.flag.assign(vertices.size(), 0);
    if (reference.frame) {
      bins = referenceBins(
          octree, vertices, [&](std::size_t i) -> const LocalFrame& { return frames[i]; }, params, reference, &local,
          reference.pairs ? &chosen : nullptr);
      referenceTangentBins(reference, bins, q[0], q[1]);
      ref = &bins;
    }
    if (scheme != ContextScheme::Paper) neighbours = earlierFaceNeighbours(octree, vertices);
  }
  GeometrySetup(const GeometrySetup&) = delete;  // the traversal and `ref` point into it
  GeometrySetup& operator=(const GeometrySetup&) = delete;

  TangentFlags flags;  // 3.2: the referenced vertices' flags (all 0 without the feature)
  GeometryModels models;
  GeometryTraversal<Coder> traversal;
  std::vector<ReferenceBins> bins;                  // an inter frame's, else empty
  std::vector<Vec3> local;                          // referenceTangents: each vertex's reference, unquantised
  std::vector<ReferenceChoice> chosen;              // encoder, with reference.pairs: each vertex's reference
  const std::vector<ReferenceBins>* ref = nullptr;  // &bins for an inter frame
  std::vector<std::uint32_t> neighbours;            // the isoz schemes' earlier face neighbours
};

// Vertex i's position from the bins that arrived (a bin that did not is the
// prediction, 0), with its reference's tangents where the stream gives them,
// and then (3.4, `clamp`) kept inside its cell (clamped_tangents.h): what the
// decoder places and the encoder reports as `decoded`.
Vec3 positionFromBins(const SignOctree& octree, const SurfaceVertex& v, const LocalFrame& frame,
                      const GeometryParams* params, const std::vector<std::uint8_t> (&q)[3], std::size_t i, bool normal,
                      bool tangents, const Vec3* referenceTangents, bool clamp) {
  Vec3 r{0, 0, 0};
  if (normal) r[2] = params->dequantize(2, q[2][i]);
  if (tangents) r[0] = params->dequantize(0, q[0][i]), r[1] = params->dequantize(1, q[1][i]);
  if (!referenceTangents) return placeVertex(octree, v, frame, r);
  r[0] = referenceTangent(*params, 0, (*referenceTangents)[0]);
  r[1] = referenceTangent(*params, 1, (*referenceTangents)[1]);
  if (!clamp) return placeVertex(octree, v, frame, r);
  const Vec3 o = cellOrigin(octree, v.cell), p = clampIntoCell(frame, r);
  return {o[0] + p[0], o[1] + p[1], o[2] + p[2]};
}

// Tangent flags (3.2), the encoder: flags the vertices that take their
// reference's tangents where those tangents, with the normal bin chosen for
// them, would place the vertex beyond the bound or the slide rule
// (tangent_flags.h); a
// flagged vertex codes its own residual's bins, as a vertex without a
// reference does. Encoder only.
void chooseTangentFlags(const SignOctree& octree, const GeometryParams& params, const GeometryResiduals& residuals,
                        const VertexFrames& frames, const GeometryReference& reference,
                        const std::vector<ReferenceBins>& bins, const std::vector<Vec3>& local,
                        std::vector<std::uint8_t> (&q)[3], TangentFlags& flags) {
  const std::vector<SurfaceVertex>& vertices = residuals.vertices;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (!tangentsFromReference(reference, bins, i)) continue;
    const Vec3 at = positionFromBins(octree, vertices[i], frames[i], &params, q, i, true, false, &local[i],
                                     reference.clampTangents);
    const Vec3 input = placeVertex(octree, vertices[i], frames[i], residuals.residual[i]);
    const Vec3 normal = i < reference.inputNormals.size() ? reference.inputNormals[i] : Vec3{0, 0, 0};
    if (!tangentFlagNeeded(at, input, normal, reference.tangentFlagRule)) continue;
    flags.flag[i] = 1;
    for (int a = 0; a < 3; ++a) q[a][i] = std::uint8_t(params.quantize(a, residuals.residual[i][std::size_t(a)]));
  }
}

float floatBelow(double v) {
  float f = float(v);
  return double(f) > v ? std::nextafter(f, -INFINITY) : f;
}
float floatAbove(double v) {
  float f = float(v);
  return double(f) < v ? std::nextafter(f, INFINITY) : f;
}

}  // namespace

GeometryReference brickGeometryReference(const InterReference& inter, const FormatFeatures& features,
                                         const Domain& whole, const Domain& brick) {
  GeometryReference r;
  r.motion = inter.signs ? inter.signs->motion() : nullptr;
  const VertexReference* frame = features.geometryReference ? inter.vertices : nullptr;
  if (!frame) return r;
  r.referenceTangents = features.referenceTangents;
  r.tangentFlags = features.tangentFlags;
  r.tangentFlagRule = {inter.tangentFlagBound, inter.tangentFlagSlide};
  r.smooth = features.smoothMotion ? inter.smooth : nullptr;
  r.pairs = features.referenceTangents && !features.smoothMotion ? inter.smoothPairs : nullptr;
  r.refinedReferences = features.refinedReferences;
  r.clampTangents = features.clampedTangents;
  const Vec3 o = brickOffset(whole, brick);
  r.frame = frame;
  for (int a = 0; a < 3; ++a) r.offset[a] = o[a] + double(whole.origin[a]);
  return r;
}

GeometryResiduals geometryResiduals(const SignOctree& octree, const std::vector<Vec3>& positions) {
  GeometryResiduals out;
  out.vertices = surfaceVertices(octree);
  if (out.vertices.size() != positions.size())
    throw std::invalid_argument("encodeStream: " + std::to_string(positions.size()) + " vertex positions for " +
                                std::to_string(out.vertices.size()) + " surface vertices");
  SheetFrameCache frames;
  out.residual.resize(out.vertices.size());
  for (std::size_t i = 0; i < out.vertices.size(); ++i) {
    const SurfaceVertex& v = out.vertices[i];
    const Vec3 o = cellOrigin(octree, v.cell);
    const Vec3 r = frames.get(v.corners, v.edges)
                       .toLocal({positions[i][0] - o[0], positions[i][1] - o[1], positions[i][2] - o[2]});
    out.residual[i] = r;
    for (int a = 0; a < 3; ++a) {
      out.lo[a] = i == 0 ? r[a] : std::min(out.lo[a], r[a]);
      out.hi[a] = i == 0 ? r[a] : std::max(out.hi[a], r[a]);
    }
  }
  return out;
}

ResidualRange residualRange(const GeometryResiduals& residuals) {
  return ResidualRange{!residuals.vertices.empty(), residuals.lo, residuals.hi};
}

GeometryParams chooseGeometryParams(const EncodeOptions& options, const std::vector<GeometryResiduals>& bricks) {
  std::vector<ResidualRange> ranges;
  ranges.reserve(bricks.size());
  for (const GeometryResiduals& b : bricks) ranges.push_back(residualRange(b));
  return chooseGeometryParams(options, ranges);
}

GeometryParams chooseGeometryParams(const EncodeOptions& options, const std::vector<ResidualRange>& bricks) {
  if (options.binsTangent < 2 || options.binsTangent > 255 || options.binsNormal < 2 || options.binsNormal > 255)
    throw std::invalid_argument("geometry bins must be in 2..255");
  if (!(options.normalError >= 0) || !(options.tangentError >= 0) || !std::isfinite(options.normalError) ||
      !std::isfinite(options.tangentError))
    throw std::invalid_argument("geometry errors must be finite and positive (0: use the bins)");
  if (!(options.rdoNormal >= 0) || !(options.rdoTangent >= 0) || !std::isfinite(options.rdoNormal) ||
      !std::isfinite(options.rdoTangent))
    throw std::invalid_argument("rate-distortion lambdas must be finite and not negative (0: nearest bins)");
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  bool any = false;
  for (const ResidualRange& b : bricks) {
    if (!b.any) continue;
    for (int a = 0; a < 3; ++a) {
      lo[a] = any ? std::min(lo[a], b.lo[a]) : b.lo[a];
      hi[a] = any ? std::max(hi[a], b.hi[a]) : b.hi[a];
    }
    any = true;
  }
  GeometryParams params;
  params.binsTangent = options.binsTangent;
  params.binsNormal = options.binsNormal;
  if (options.normalError > 0)
    params.chooseForError(options.normalError,
                          options.tangentError > 0 ? options.tangentError : tangentErrorFor(options.normalError),
                          {std::max(-lo[0], hi[0]), std::max(-lo[1], hi[1]), std::max(-lo[2], hi[2])});
  else
    for (int a = 0; a < 3; ++a) params.lo[a] = floatBelow(lo[a]), params.hi[a] = floatAbove(hi[a]);
  return params;
}

GeometryStreams encodeGeometry(const SignOctree& octree, ContextScheme scheme, const GeometryParams& params,
                               const GeometryResiduals& residuals, std::vector<Vec3>* decoded,
                               const GeometryReference& reference, int threads, const BinLambdas& lambdas) {
  const std::vector<SurfaceVertex>& vertices = residuals.vertices;
  std::vector<std::uint8_t> q[3];
  for (int a = 0; a < 3; ++a) {
    q[a].resize(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i)
      q[a][i] = std::uint8_t(params.quantize(a, residuals.residual[i][a]));
  }
  SheetFrameCache cache;
  const VertexFrames vertexFrame = vertexFrames(vertices, cache);  // read by both passes
  GeometrySetup<RangeEncoder> setup(octree, vertices, vertexFrame, scheme, params, reference, q);
  GeometryTraversal<RangeEncoder>& traversal = setup.traversal;
  const std::vector<ReferenceBins>* ref = setup.ref;
  const std::vector<std::uint32_t>& neighbours = setup.neighbours;
  RangeEncoder normalCoder, tangentCoder;
  const bool optimise = GeometryModels::mixed(scheme) && lambdas.any();
  // Not with tangent flags (3.2): their rule judged each vertex at the bin
  // chosen above, and a neighbouring bin could take it past the bound.
  const bool optimiseReferenced = optimise && lambdas.referencedNormal > 0 && reference.frame &&
                                  reference.referenceTangents && !reference.tangentFlags;
  std::vector<double> referencedTarget;  // referenced_normal_rdo.h
  if (reference.frame && reference.referenceTangents)
    normalsAtReferenceTangents(octree, params, residuals, vertexFrame, neighbours, reference, setup.bins, setup.local,
                               q[2], optimiseReferenced ? &referencedTarget : nullptr);
  if (reference.frame && reference.tangentFlags)
    chooseTangentFlags(octree, params, residuals, vertexFrame, reference, setup.bins, setup.local, q, setup.flags);
  if (reference.pairs && reference.frame && reference.referenceTangents) {
    // What the smooth motion is fitted to: each referenced vertex's coded
    // normal coordinate against its reference's (smooth_motion.h); a
    // flagged vertex (3.2) codes its own bins and gives none.
    std::vector<SmoothMotionPairs::Pair> pairs;
    std::vector<Vec3> read;
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      if (!tangentsFromReference(reference, setup.bins, i) || setup.flags.set(i)) continue;
      const ReferenceChoice& c = setup.chosen[i];
      const Vec3& p = reference.frame->position(c.index);
      read.push_back(p);
      const std::optional<MotionPair> pair = reference.pairs->pairFor(
          c.index, p, c.mv, vertexFrame[i].axis[2], params.dequantize(2, q[2][i]) - setup.local[i][2]);
      if (pair) pairs.push_back({c.index, *pair});
    }
    reference.pairs->add(std::move(pairs), std::move(read));
  }
  // Rate-distortion optimised bins: mixed geometry only (the models it asks
  // are the mixed ones).
  RateDistortion rdo;
  if (optimise) {
    rdo.lambdaNormal = lambdas.normal;
    rdo.lambdaTangent = lambdas.tangent;
    if (optimiseReferenced) {
      rdo.lambdaReferenced = lambdas.referencedNormal;
      rdo.referencedTarget = &referencedTarget;
    }
    rdo.residual = &residuals.residual;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < params.bins(a); ++b) rdo.value[std::size_t(a)].push_back(params.dequantize(a, b));
      rdo.width[std::size_t(a)] =
          (double(params.hi[std::size_t(a)]) - double(params.lo[std::size_t(a)])) / params.bins(a);
      if (!(rdo.width[std::size_t(a)] > 0)) rdo.width[std::size_t(a)] = 1;
    }
  }
  // The encoder has every bin, so the two passes never wait on each other,
  // unless the normal pass chooses its bins (RDO) for mixed tangent contexts
  // to read: then the tangent pass follows it, as in the decoder.
  NormalProgress progress;
  NormalProgress* follow = optimise && (rdo.lambdaNormal > 0 || rdo.lambdaReferenced > 0) ? &progress : nullptr;
  parallelFor(2, threads, [&](std::size_t pass) {
    if (pass == 0) {
      try {
        const NormalNeighbourhood neighbourhood = params.neighbourhood(neighbours, vertexFrame);
        traversal.normalPass(normalCoder, vertices, q[2], &neighbourhood, ref, follow, optimise ? &rdo : nullptr);
      } catch (...) {
        if (follow) follow->publish(0, true);  // release a waiting tangent pass
        throw;
      }
    } else if (GeometryModels::mixed(scheme)) {
      const TangentNeighbourhood neighbourhood = params.tangentNeighbourhood(neighbours, vertexFrame);
      traversal.tangentPass(tangentCoder, vertices, q[0], q[1], &q[2], ref, &neighbourhood, follow,
                            optimise ? &rdo : nullptr);
    } else {
      traversal.tangentPass(tangentCoder, vertices, q[0], q[1], &q[2], ref);
    }
  });
  GeometryStreams out;
  out.normal = normalCoder.finish();
  out.tangent = tangentCoder.finish();
  if (decoded) {
    decoded->resize(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const bool fromReference = ref && tangentsFromReference(reference, setup.bins, i) && !setup.flags.set(i);
      (*decoded)[i] = positionFromBins(octree, vertices[i], vertexFrame[i], &params, q, i, true, true,
                                       fromReference ? &setup.local[i] : nullptr, reference.clampTangents);
    }
  }
  return out;
}

DecodedGeometry decodeGeometry(const SignOctree& octree, ContextScheme scheme, const GeometryParams* params,
                               const ByteSpan& normal, const ByteSpan& tangent, const GeometryReference& reference,
                               int threads) {
  DecodedGeometry out;
  out.vertices = surfaceVertices(octree);
  const std::size_t n = out.vertices.size();
  SheetFrameCache cache;
  const VertexFrames vertexFrame = vertexFrames(out.vertices, cache);  // read by both passes and the placement
  std::vector<std::uint8_t> q[3];
  for (auto& a : q) a.assign(n, 0);
  std::optional<GeometrySetup<RangeDecoder>> setup;  // with the normal stream only
  if (params && normal.present()) {
    setup.emplace(octree, out.vertices, vertexFrame, scheme, *params, reference, q);
    GeometryTraversal<RangeDecoder>& traversal = setup->traversal;
    const std::vector<ReferenceBins>* ref = setup->ref;
    const std::vector<std::uint32_t>& neighbours = setup->neighbours;
    const bool mixed = GeometryModels::mixed(scheme);
    // Mixed geometry: the tangent contexts read the normal bins, so a tangent
    // pass in the other thread follows the normal pass through `progress`.
    NormalProgress progress;
    auto normalPass = [&](NormalProgress* report) {
      try {
        const NormalNeighbourhood neighbourhood = params->neighbourhood(neighbours, vertexFrame);
        RangeDecoder coder(normal.data, normal.available, !normal.complete());
        out.normals = traversal.normalPass(coder, out.vertices, q[2], &neighbourhood, ref, report);
      } catch (...) {
        if (report) report->publish(0, true);  // release a waiting tangent pass
        throw;
      }
    };
    auto tangentPass = [&](const NormalProgress* follow) {
      RangeDecoder tcoder(tangent.data, tangent.available, !tangent.complete());
      if (mixed) {
        const TangentNeighbourhood neighbourhood = params->tangentNeighbourhood(neighbours, vertexFrame);
        out.tangents = traversal.tangentPass(tcoder, out.vertices, q[0], q[1], &q[2], ref, &neighbourhood, follow);
      } else {
        out.tangents = traversal.tangentPass(tcoder, out.vertices, q[0], q[1], &q[2], ref);
      }
    };
    if (threads > 1 && !ref && normal.complete() && tangent.present()) {
      parallelFor(2, threads, [&](std::size_t pass) { pass == 0 ? normalPass(&progress) : tangentPass(&progress); });
      if (out.normals != n) out.tangents = 0;  // as if never read: tangents follow whole normals
    } else {
      normalPass(nullptr);
      if (out.normals == n && normal.complete() && tangent.present()) tangentPass(nullptr);
    }
  }
  out.positions.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    // (The tangents from the reference need no tangent stream, only the normal one.)
    // (A flagged vertex whose tangent bins did not arrive takes them too.)
    const bool fromReference = setup && setup->ref && tangentsFromReference(reference, setup->bins, i) &&
                               !(setup->flags.set(i) && i < out.tangents);
    out.positions[i] =
        positionFromBins(octree, out.vertices[i], vertexFrame[i], params, q, i, i < out.normals, i < out.tangents,
                         fromReference ? &setup->local[i] : nullptr, reference.clampTangents);
  }
  return out;
}

}  // namespace isoz
