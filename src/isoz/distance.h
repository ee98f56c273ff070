// Metro-style distance between two surfaces (Cignoni, Rocchini & Scopigno,
// "Metro: measuring error on simplified surfaces", 1998).
//
// Each mesh is sampled on its vertices, its edges and its faces, and every
// sample's exact closest point on the other mesh is found through a bounding
// volume hierarchy (Embree point queries, exact double-precision
// point-triangle distance in the callback). One direction A -> B measures how
// far the points of A are from B; the Hausdorff distance is the larger of the
// two one-sided maxima.
//
// Sampling, per direction (see DistanceOptions::samples):
//   * every vertex used by a face,
//   * about 1/5 of the budget on the triangles' edges, length-weighted
//     (systematic sampling over the total edge length, jittered along each edge),
//   * the rest (at least half the budget) on the faces, area-weighted:
//     systematic sampling over the cumulative area gives each triangle floor
//     or ceil of its share, placed with a randomly shifted 2-D low-discrepancy
//     sequence mapped uniformly onto the triangle.
//   Everything is seeded (DistanceOptions::seed) and independent of the thread
//   count, so results are reproducible; a mesh is sampled the same way whether
//   it is passed first or second.
//
// What the statistics mean (a deliberate, documented difference from Metro,
// which averages all samples alike and so over-weights edges):
//   * min and max are taken over all samples (vertex, edge and face): vertex
//     and edge samples are there to catch the extremes at corners and creases;
//   * mean and rms are estimates of the area-weighted surface integrals
//     (1/|A| ∫_A d(p, B) dA and sqrt(1/|A| ∫_A d(p, B)² dA)), from the face
//     samples only, each of which stands for the same amount of area.
//
// Symmetric values follow Metro's convention: max, mean and rms are each the
// larger of the two one-sided values (so symmetric.max is the Hausdorff
// distance; symmetric.mean and symmetric.rms are NOT the mean / rms over the
// union of both sample sets). symmetric.min is the smaller of the two minima.
//
// Polygons are split into triangles with isoz::triangulated() (quads along the
// shorter diagonal); the distance is to and from that triangle surface.
#pragma once

#include <cstddef>
#include <cstdint>

#include "isoz/core/mesh/polygon_mesh.h"

namespace isoz {

struct DistanceOptions {
  // Samples per direction (vertex + edge + face). 0: Metro's default,
  // 10 × max(triangles of A, triangles of B) where a triangle is one of the
  // non-degenerate triangles of the triangulated mesh.
  std::size_t samples = 0;
  // Multiplier of the default above (used only when samples == 0).
  double samplesPerTriangle = 10;
  bool vertexSamples = true;
  bool edgeSamples = true;
  std::uint64_t seed = 1;

  // Whose bounding box diagonal the relative (×1e-4) values refer to.
  enum class Diagonal {
    B,         // the reference mesh (second argument): the default
    A,         // the first argument
    Union,     // the bounding box of both meshes together
    Explicit,  // explicitDiagonal
  };
  Diagonal diagonal = Diagonal::B;
  double explicitDiagonal = 0;  // > 0, used with Diagonal::Explicit

  // A face whose area is zero (all of its triangles degenerate: its vertices
  // on one line or at one point) or that has fewer than three vertices is a
  // segment or a point, and is measured as one (MeshSummary::zeroAreaFaces):
  // its vertices and edges are sampled and distances are to its points too,
  // but it has no area, so no face samples. With this set such faces are
  // dropped instead (and counted in MeshSummary::droppedFaces). Zero-area
  // triangles inside a face of positive area (a quad with a repeated vertex,
  // say) are always dropped silently: the face's other triangles hold them.
  bool dropDegenerateFaces = false;
};

// One direction's statistics, or the symmetric combination (see above).
struct DistanceStats {
  double min = 0;   // smallest sample distance
  double mean = 0;  // area-weighted mean of the distance
  double rms = 0;   // area-weighted root mean square of the distance
  double max = 0;   // largest sample distance (one-sided Hausdorff)
  // Relative to DistanceReport::diagonal, in units of 1e-4: value / diagonal × 1e4.
  double mean_e4 = 0;
  double rms_e4 = 0;
  double max_e4 = 0;
  // Sample counts (samples = vertexSamples + edgeSamples + faceSamples); for
  // the symmetric result, both directions together.
  std::size_t samples = 0;
  std::size_t vertexSamples = 0;
  std::size_t edgeSamples = 0;
  std::size_t faceSamples = 0;
};

// What was measured of one input mesh.
struct MeshSummary {
  std::size_t faces = 0;          // input polygons kept
  std::size_t triangles = 0;      // non-degenerate triangles sampled and indexed
  std::size_t zeroAreaFaces = 0;  // faces of no area, measured as segments or points (kept in `faces`)
  std::size_t droppedFaces = 0;   // ... dropped instead, with DistanceOptions::dropDegenerateFaces
  double area = 0;
  double diagonal = 0;  // of the bounding box of the vertices used by faces
};

struct DistanceReport {
  DistanceStats aToB;       // samples on A, distances to B
  DistanceStats bToA;       // samples on B, distances to A
  DistanceStats symmetric;  // Metro's convention: max of the two directions
  double diagonal = 0;      // the one the *_e4 values refer to (B's by default)
  MeshSummary a, b;
  double seconds = 0;  // wall-clock time of the whole computation
};

// Distance between surface a and the reference surface b (world coordinates).
// Throws std::invalid_argument for an empty mesh, a mesh without area,
// malformed face arrays, out-of-range vertex indices, non-finite coordinates
// or bad options; throws
// std::runtime_error if the spatial index cannot be built.
// Uses TBB for parallelism (limit it with a tbb::task_arena or
// tbb::global_control around the call).
DistanceReport surfaceDistance(const PolygonMesh& a, const PolygonMesh& b, const DistanceOptions& options = {});

}  // namespace isoz
