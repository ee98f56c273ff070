// .vdb files as simulations write them: a velocity field, a density fog
// volume and the surface level set, in that order. With no --grid the
// surface is taken (the first level set), and what was skipped is said; a
// fog volume alone encodes with iso 0.5, inside above; errors about the chosen
// grid list the grids and name --grid.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include <openvdb/tools/LevelSetSphere.h>
#include <openvdb/tools/LevelSetUtil.h>

#include "input/input_test_support.h"
#include "isoz/input.h"

namespace {

using Catch::Matchers::Contains;
using isoz::test::ScratchDir;

openvdb::FloatGrid::Ptr surface() {
  auto g = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(4.0f, openvdb::Vec3f(1, 2, 3), 0.5f);
  g->setName("surface");
  return g;
}

// The sphere's fog volume (0 outside, rising to 1 inside), offset so that
// it is not the surface grid in disguise.
openvdb::FloatGrid::Ptr density() {
  auto g = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(3.0f, openvdb::Vec3f(-2, 0, 0), 0.5f);
  openvdb::tools::sdfToFogVolume(*g);
  g->setName("density");
  return g;
}

openvdb::Vec3SGrid::Ptr velocity() {
  auto g = openvdb::Vec3SGrid::create();
  g->setName("vel");
  for (int i = 0; i < 20; ++i) g->tree().setValueOn(openvdb::Coord(i, 0, 0), openvdb::Vec3s(1, 0, 0));
  g->setTransform(openvdb::math::Transform::createLinearTransform(0.5));
  return g;
}

std::string simulationCache(const ScratchDir& dir) {
  openvdb::initialize();
  const std::string path = dir.file("cache.vdb");
  isoz::test::writeVdb(path, {velocity(), density(), surface()});
  return path;
}

std::vector<std::uint8_t> encoded(const isoz::InputGrid& in) {
  isoz::BuiltOctree built = isoz::buildOctree(in);
  return isoz::encodeStream(built.octree, built.header);
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

}  // namespace

TEST_CASE("a simulation cache encodes its level set, and says which grids it skipped", "[input][vdb][grids]") {
  ScratchDir dir;
  const std::string path = simulationCache(dir);
  const isoz::InputGrid in = isoz::loadInput(path);
  CHECK(in.name == "surface");
  CHECK(in.source == isoz::SourceKind::LevelSet);
  CHECK(in.iso == 0);
  CHECK(in.inside == isoz::Inside::Below);
  const std::string notes = joined(in.notes);
  CAPTURE(notes);
  CHECK(in.notes.size() == 1);
  CHECK_THAT(notes, Contains("'surface' (level set, float) taken") && Contains("'vel' (unknown, vec3s)") &&
                        Contains("'density' (fog volume, float)") && Contains("--grid NAME"));

  // The same stream as naming the grid, and as a file holding the surface alone.
  isoz::InputOptions named;
  named.gridName = "surface";
  const isoz::InputGrid byName = isoz::loadInput(path, named);
  CHECK(byName.notes.empty());  // the user chose: nothing to say
  const std::string alone = dir.file("surface.vdb");
  isoz::test::writeVdb(alone, {surface()});
  const std::vector<std::uint8_t> bytes = encoded(in);
  CHECK(bytes == encoded(byName));
  CHECK(bytes == encoded(isoz::loadInput(alone)));
  CHECK(isoz::loadInput(alone).notes.empty());

  // The same choice when the file is read in this process, without limits.
  isoz::InputOptions trusted;
  trusted.vdbLimits.reset();
  const isoz::InputGrid own = isoz::loadInput(path, trusted);
  CHECK(own.name == "surface");
  CHECK(own.notes == in.notes);
}

TEST_CASE("with no level set the first float grid is taken, a fog volume defaults to iso 0.5, inside above",
          "[input][vdb][grids]") {
  ScratchDir dir;
  openvdb::initialize();
  const std::string path = dir.file("fog.vdb");
  isoz::test::writeVdb(path, {velocity(), density()});
  const isoz::InputGrid in = isoz::loadInput(path);
  CHECK(in.name == "density");
  CHECK(in.source == isoz::SourceKind::FogVolume);
  CHECK(in.iso == 0.5);
  CHECK(in.inside == isoz::Inside::Above);
  const std::string notes = joined(in.notes);
  CAPTURE(notes);
  CHECK_THAT(notes, Contains("no level set") && Contains("'vel' (unknown, vec3s)") &&
                        Contains("fog volume: --iso 0.5 --inside above"));
  // Its surface is the density's one-half crossing. sdfToFogVolume makes
  // the fog -distance / 1.5 (three voxels of 0.5) inside the radius-3 sphere:
  // one half at distance -0.75, a sphere of diameter 4.5.
  const isoz::BuiltOctree built = isoz::buildOctree(in);
  CHECK(built.stats.surfaceCells > 100);
  const double voxel = 0.5;
  CHECK((built.stats.insideMax[0] - built.stats.insideMin[0] + 1) * voxel == Approx(4.5).margin(0.5));

  // What the user gives wins, and the note says only what was defaulted.
  isoz::InputOptions iso;
  iso.iso = 0.25;
  const isoz::InputGrid given = isoz::loadInput(path, iso);
  CHECK(given.iso == 0.25);
  CHECK(given.inside == isoz::Inside::Above);
  CHECK_THAT(joined(given.notes), Contains("fog volume: --inside above by default") && !Contains("--iso 0.5"));
  iso.inside = isoz::Inside::Above;
  CHECK_THAT(joined(isoz::loadInput(path, iso).notes), !Contains("is a fog volume"));

  // A fog volume in memory (Python's pyopenvdb grids) gets the same defaults.
  const isoz::InputGrid memory = isoz::inputFromGrid(density());
  CHECK(memory.iso == 0.5);
  CHECK(memory.inside == isoz::Inside::Above);
}

TEST_CASE("errors about the chosen grid list the file's grids and name --grid", "[input][vdb][grids][errors]") {
  ScratchDir dir;
  const std::string path = simulationCache(dir);
  // In the order OpenVDB lists a file's grids: by name.
  const std::string grids = "'density' (fog volume, float), 'surface' (level set, float), 'vel' (unknown, vec3s)";
  isoz::InputOptions o;
  o.gridName = "vel";
  CHECK_THROWS_WITH(isoz::loadInput(path, o), Contains("not float") && Contains("'vel' (unknown, vec3s)"));
  o.gridName = "pressure";
  CHECK_THROWS_WITH(isoz::loadInput(path, o),
                    Contains("no grid named 'pressure'") && Contains("'surface' (level set, float)"));
  // The density at the level-set convention: its zero background is inside.
  o.gridName = "density";
  o.iso = 0;
  o.inside = isoz::Inside::Below;
  const isoz::InputGrid fog = isoz::loadInput(path, o);
  CHECK_THROWS_WITH(isoz::buildOctree(fog), Contains("unbounded") && Contains(grids) && Contains("--grid NAME"));
  // Above every value: nothing is inside, an empty surface whose reason names the other grids.
  o.iso = 2;
  o.inside = isoz::Inside::Above;
  CHECK_THAT(isoz::buildOctree(isoz::loadInput(path, o)).stats.emptyReason,
             Contains("no point") && Contains(grids) && Contains("--grid NAME"));
  // A file with one grid has nothing to choose from: no listing.
  const std::string alone = dir.file("alone.vdb");
  isoz::test::writeVdb(alone, {density()});
  isoz::InputOptions below;
  below.iso = 0;
  below.inside = isoz::Inside::Below;
  CHECK_THROWS_WITH(isoz::buildOctree(isoz::loadInput(alone, below)), Contains("unbounded") && !Contains("--grid"));
}

TEST_CASE("listVdbGrids: name, class, type, voxel size and active voxels of every grid", "[input][vdb][grids]") {
  ScratchDir dir;
  const std::string path = simulationCache(dir);
  for (bool limited : {true, false}) {
    CAPTURE(limited);
    const std::vector<isoz::VdbGridInfo> grids =
        isoz::listVdbGrids(path, limited ? std::optional<isoz::VdbReadLimits>(isoz::VdbReadLimits{}) : std::nullopt);
    REQUIRE(grids.size() == 3);
    // In the order OpenVDB lists them (by name, as vdb_print does), not the order written.
    CHECK(grids[0].name == "density");
    CHECK(grids[0].gridClass == "fog volume");
    CHECK(grids[0].valueType == "float");
    CHECK(grids[1].name == "surface");
    CHECK(grids[1].gridClass == "level set");
    CHECK(grids[1].voxelSize[2] == 0.5);
    CHECK(grids[2].name == "vel");
    CHECK(grids[2].gridClass == "unknown");
    CHECK(grids[2].valueType == "vec3s");
    CHECK(grids[2].voxelSize[0] == 0.5);
    // OpenVDB writes each grid's active voxel count into the file.
    REQUIRE(grids[2].activeVoxels);
    CHECK(*grids[2].activeVoxels == 20);
    REQUIRE(grids[1].activeVoxels);
    CHECK(*grids[1].activeVoxels == surface()->activeVoxelCount());
  }
  CHECK_THROWS_AS(isoz::listVdbGrids(dir.file("missing.vdb")), isoz::InputError);
  isoz::test::writeText(dir.file("garbage.vdb"), "not a vdb file at all, just text");
  CHECK_THROWS_AS(isoz::listVdbGrids(dir.file("garbage.vdb")), isoz::InputError);
}
