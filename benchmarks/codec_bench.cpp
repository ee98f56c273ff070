// One model through the whole codec: rates and distortion (paper Tables 2, 3).
//
// Prints one JSON object: V (final mesh vertices), bytes of the sign, leaf and
// geometry streams and of the whole file, bits per vertex, the distortion of
// the decoded mesh against the unquantised Dual Contouring mesh (the encoder's
// exact vertex positions) and, for mesh inputs, against the original mesh
// (Metro: RMS and Hausdorff in 1e-4 of the reference's bounding-box diagonal),
// and encode / decode times. --write-exact writes the unquantised mesh (the
// reference of benchmarks/rd.sh).
#include <iostream>

#include <nlohmann/json.hpp>

#include "bench_common.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/decoder.h"
#include "isoz/distance.h"
#include "isoz/input/vertex_placement.h"
#include "isoz/mesh_io.h"

using namespace isoz;

int main(int argc, char** argv) {
  CLI::App app{"isoz codec benchmark: one model, one JSON line"};
  bench::InputArgs in;
  in.add(app);
  std::string contexts = "isoz", placement;
  int binsTangent = EncodeOptions().binsTangent, binsNormal = EncodeOptions().binsNormal;
  bool distortion = true;
  std::string writeExact;
  app.add_option("--contexts", contexts)->check(CLI::IsMember({"isoz", "paper"}));
  app.add_option("--placement", placement)->check(CLI::IsMember({"qef", "barycenter"}));
  app.add_option("--bins-tangent", binsTangent);
  app.add_option("--bins-normal", binsNormal);
  double normalError = 0, tangentError = 0;
  app.add_option("--error", normalError, "Largest normal quantisation error, voxels (isoz encode --error)");
  app.add_option("--tangent-error", tangentError, "With --error: the tangent one (default: the rule)");
  double rdoNormal = EncodeOptions().rdoNormal, rdoTangent = EncodeOptions().rdoTangent;
  app.add_option("--rdo-normal", rdoNormal, "RDO lambda of the normal bins (bits per squared bin width)");
  app.add_option("--rdo-tangent", rdoTangent, "RDO lambda of the tangent bins");
  app.add_flag("!--no-distortion", distortion, "Skip the distance measurements");
  app.add_option("--write-exact", writeExact,
                 "Write the unquantised Dual Contouring mesh (world space, triangulated) to this file");
  CLI11_PARSE(app, argc, argv);

  try {
    bench::Stopwatch t;
    const InputGrid grid = loadInput(in.path, in.options());
    const double loadSeconds = t.seconds();
    t.restart();
    BuiltOctree built = buildOctree(grid);
    const double buildSeconds = t.seconds();
    t.restart();
    const Placement place = placement.empty() ? defaultPlacement(grid) : parsePlacement(placement);
    const std::vector<Vec3> exact = placeVertices(grid, built.octree, surfaceVertices(built.octree), place);
    const double placeSeconds = t.seconds();
    t.restart();
    EncodeOptions opt;
    opt.scheme = contexts == "paper" ? ContextScheme::Paper : ContextScheme::Isoz;
    opt.binsTangent = binsTangent;
    opt.binsNormal = binsNormal;
    opt.normalError = normalError;
    opt.tangentError = tangentError;
    opt.rdoNormal = rdoNormal;
    opt.rdoTangent = rdoTangent;
    StreamStats st;
    const int levels = built.octree.depth();
    const std::size_t surfaceCells = built.octree.surfaceCellCount();
    // As isoz encode does: the octree is consumed (cut into bricks, not copied).
    const std::vector<std::uint8_t> bytes = encodeStream(std::move(built.octree), built.header, opt, &st, &exact);
    const double encodeSeconds = t.seconds();
    t.restart();
    const DecodedSurface decoded = decodeSurface(bytes.data(), bytes.size());
    const double decodeSeconds = t.seconds();
    // What isoz decode does with a whole stream (the mesh left in pieces).
    t.restart();
    {
      std::vector<PolygonMesh> pieces;
      decodeSurfaceByBricks(bytes.data(), bytes.size(), {}, &pieces);
    }
    const double byBricksSeconds = t.seconds();

    const double V = double(decoded.mesh.vertexCount());
    auto bpv = [&](double b) { return 8.0 * b / V; };
    nlohmann::json j = {
        {"input", in.path},
        {"iso", grid.iso},
        {"placement", placementName(place)},
        {"contexts", contexts},
        {"bins", {st.binsTangent, st.binsNormal}},
        {"levels", levels},
        {"surface_cells", surfaceCells},
        {"vertices", decoded.mesh.vertexCount()},
        {"faces", decoded.mesh.faceCount()},
        {"bytes_sign", st.signBytes()},
        {"bytes_leaf", st.leafBytes()},
        {"bytes_geometry", st.geometryBytes()},
        {"bytes_total", bytes.size()},
        {"bpv_connectivity", bpv(double(st.signBytes() + st.leafBytes()))},
        {"bpv_geometry", bpv(double(st.geometryBytes()))},
        {"bpv_total", bpv(double(bytes.size()))},
        {"seconds",
         {{"load", loadSeconds},
          {"build", buildSeconds},
          {"place", placeSeconds},
          {"encode", encodeSeconds},
          {"decode_and_mesh", decodeSeconds},
          {"decode_by_bricks", byBricksSeconds}}},
    };
    if (!writeExact.empty()) {
      DualContourMesh exactMesh = decoded.lattice;
      applyVertexPositions(exactMesh, exact);
      latticeToWorld(exactMesh.mesh, decoded.decoded.header);
      WriteOptions w;
      w.triangulate = true;
      writeMesh(exactMesh.mesh, writeExact, w);
    }
    if (distortion) {
      // The unquantised mesh: the same Dual Contouring mesh with the exact positions.
      DualContourMesh exactMesh = decoded.lattice;
      applyVertexPositions(exactMesh, exact);
      latticeToWorld(exactMesh.mesh, decoded.decoded.header);
      // Vertices on a grid point can make a face of zero area: it adds no surface.
      DistanceOptions dopt;
      dopt.dropDegenerateFaces = true;
      const DistanceReport q = surfaceDistance(decoded.mesh, exactMesh.mesh, dopt);
      j["vs_unquantised"] = {{"rms_e4", q.symmetric.rms_e4}, {"max_e4", q.symmetric.max_e4}, {"seconds", q.seconds}};
      if (isMeshFileName(in.path)) {
        const PolygonMesh original = readMesh(in.path);
        const DistanceReport o = surfaceDistance(decoded.mesh, original, dopt);
        const DistanceReport e = surfaceDistance(exactMesh.mesh, original, dopt);
        j["vs_original"] = {{"rms_e4", o.symmetric.rms_e4}, {"max_e4", o.symmetric.max_e4}};
        j["unquantised_vs_original"] = {{"rms_e4", e.symmetric.rms_e4}, {"max_e4", e.symmetric.max_e4}};
      }
    }
    j["peak_memory_bytes"] = bench::peakMemoryBytes();
    std::cout << j.dump() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "isoz_bench_codec: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
