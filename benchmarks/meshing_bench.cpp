// Meshing (issue: Dual Contouring meshes): the final isoz mesh beside OpenVDB's
// tools::volumeToMesh (adaptivity 0) on the same grid and iso value, with the
// time each takes and the topology of each (V, F, components, genus).
//
// Prints one JSON object per model.
#include <iostream>

#include <openvdb/tools/ChangeBackground.h>
#include <openvdb/tools/ValueTransformer.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <nlohmann/json.hpp>

#include "bench_common.h"
#include "isoz/core/mesh/dual_contour.h"
#include "isoz/core/mesh/sign_topology.h"
#include "isoz/topology.h"

using namespace isoz;

namespace {

nlohmann::json topologyJson(const MeshTopology& t) {
  nlohmann::json j = {{"vertices", t.vertices},
                      {"faces", t.faces},
                      {"edges", t.edges},
                      {"components", t.components},
                      {"watertight", t.watertight},
                      {"manifold", t.manifold},
                      {"nonmanifold_edges", t.nonmanifoldEdges},
                      {"boundary_edges", t.boundaryEdges}};
  j["genus"] = t.genus ? nlohmann::json(*t.genus) : nlohmann::json(nullptr);
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"isoz meshing benchmark: isoz Dual Contouring vs OpenVDB volumeToMesh"};
  bench::InputArgs in;
  in.add(app);
  CLI11_PARSE(app, argc, argv);
  try {
    openvdb::initialize();
    const InputGrid grid = loadInput(in.path, in.options());
    bench::Stopwatch t;
    const BuiltOctree built = buildOctree(grid);
    const double buildSeconds = t.seconds();
    t.restart();
    DualContourStats dcStats;
    const DualContourMesh dc = dualContour(built.octree, DualContourOptions{}, &dcStats);
    const double dcSeconds = t.seconds();
    const MeshTopology ours = computeTopology(dc.mesh);

    // volumeToMesh treats values below the iso value as inside: flip "above" grids.
    openvdb::FloatGrid::Ptr g = grid.grid;
    double iso = grid.iso;
    if (grid.inside == Inside::Above) {
      g = grid.grid->deepCopy();
      openvdb::tools::foreach (g->beginValueAll(),
                               [](const openvdb::FloatGrid::ValueAllIter& it) { it.setValue(-*it); });
      openvdb::tools::changeBackground(g->tree(), -grid.grid->background());
      iso = -iso;
    }
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> triangles;
    std::vector<openvdb::Vec4I> quads;
    t.restart();
    openvdb::tools::volumeToMesh(*g, points, triangles, quads, iso, 0.0);
    const double vdbSeconds = t.seconds();
    PolygonMesh vm;
    for (const auto& p : points) vm.addVertex({p[0], p[1], p[2]});
    for (const auto& q : quads) vm.addFace({q[0], q[1], q[2], q[3]});
    for (const auto& tri : triangles) vm.addFace({tri[0], tri[1], tri[2]});
    const MeshTopology theirs = computeTopology(vm);

    nlohmann::json j = {
        {"input", in.path},
        {"iso", grid.iso},
        {"surface_cells", built.octree.surfaceCellCount()},
        {"isoz", topologyJson(ours)},
        {"isoz_expected_euler", surfaceEulerCharacteristic(built.octree)},
        {"isoz_expected_components", signComponents(denseSigns(built.octree)).surfaces},
        {"isoz_doubled_edges_split", dcStats.faceVertices},
        {"openvdb", topologyJson(theirs)},
        {"seconds", {{"octree", buildSeconds}, {"isoz_mesh", dcSeconds}, {"openvdb_mesh", vdbSeconds}}}};
    j["isoz"]["euler"] = ours.eulerCharacteristic;
    j["openvdb"]["euler"] = theirs.eulerCharacteristic;
    std::cout << j.dump() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "isoz_bench_meshing: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
