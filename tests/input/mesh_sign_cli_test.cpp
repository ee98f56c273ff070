// isoz encode on meshes of any quality, as a user runs it: the class line,
// --sign, --shell, --strict and coverage in --json.
#include <catch2/catch.hpp>

#include "input_test_support.h"
#include "support/run_cli.h"
#include "test_meshes.h"

using namespace isoz::test;

TEST_CASE("isoz encode: a sheet is encoded as a shell and said so, --sign and --shell are checked",
          "[cli][mesh][winding]") {
  ScratchDir dir;
  writeText(dir.file("face.off"), singleFace().off());
  const std::string face = dir.file("face.off"), out = dir.file("face.isoz");
  Run r = runIsoz("encode " + face + " -o " + out + " --resolution 32");
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("isoz: mesh: open (1 hole, 3 boundary edges): no volume enclosed (no point has "
                                    "winding number >= 0.5): encoded as a thin shell |distance| <= 0.5 voxel"));
  CHECK_THAT(r.out,
             Catch::Contains("coverage        100.0% of the mesh's area within 2 voxels of the encoded surface"));
  r = runIsoz("encode " + face + " -o " + out + " --resolution 32 --sign shell --shell 1.5");
  CHECK(r.status == 0);
  CHECK_THAT(r.out,
             Catch::Contains(
                 "encoded as a thin shell |distance| <= 1.5 voxels (--shell W sets the half-width) (--sign shell)"));
  // Forced flood fill: the sheet encloses nothing, and the error says so.
  r = runIsoz("encode " + face + " -o " + out + " --resolution 32 --sign closed");
  CHECK(r.status == 1);
  CHECK_THAT(r.out, Catch::Contains("(--sign closed: right only for closed meshes)"));
  CHECK_THAT(r.out, Catch::Contains("isoz: error:"));
  r = runIsoz("encode " + face + " -o " + out + " --sign sometimes");
  CHECK(r.status != 0);
  r = runIsoz("encode " + face + " -o " + out + " --sign winding --shell 2");
  CHECK(r.status != 0);
  CHECK_THAT(r.out, Catch::Contains("--shell sets the half-width of a shell"));
}

TEST_CASE("isoz encode: coverage below 99% is a warning naming it, an error with --strict, and in --json",
          "[cli][mesh][winding]") {
  ScratchDir dir;
  // Two overlapping spheres: the walls inside the other sphere are not surface.
  TestMesh two = uvSphere(1.0, {0, 0, 0}, 24, 48, 0.3);
  two.append(uvSphere(0.9, {0.8, 0, 0}, 24, 48));
  writeText(dir.file("two.off"), two.off());
  const std::string in = dir.file("two.off"), out = dir.file("two.isoz");
  Run r = runIsoz("encode " + in + " -o " + out + " --resolution 48 --json");
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("isoz: warning: only "));
  CHECK_THAT(r.out, Catch::Contains("% of the mesh's area lies within 2 voxels of the encoded surface"));
  CHECK_THAT(r.out, Catch::Contains("\"coverage\": 0."));
  r = runIsoz("encode " + in + " -o " + out + " --resolution 48 --strict");
  CHECK(r.status == 1);
  CHECK_THAT(r.out, Catch::Contains("isoz: error: only "));
  CHECK_THAT(r.out, Catch::Contains("(--strict)"));
}
