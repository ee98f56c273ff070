// EncodeOptions::validate, the one home of the encoder's option checks: each
// value out of range, and each combination that cannot be honoured, is
// refused with one line that names the option as the caller spells it.
#include <catch2/catch.hpp>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "isoz/codec.h"
#include "isoz/core/octree/bricks.h"
#include "support/implicit_octree.h"
#include "support/shapes.h"

using namespace isoz;

namespace {

// The message validate() throws, or "" when it accepts.
std::string refusal(const EncodeOptions& o, const EncodeOptions::Given& given = {}) {
  try {
    o.validate(given);
  } catch (const std::invalid_argument& e) { return e.what(); }
  return "";
}

// Each bad value and the one line validate() refuses it with.
struct Bad {
  const char* what;
  std::function<void(EncodeOptions&)> set;
  const char* message;
};
std::vector<Bad> badOptions() {
  return {
      {"tangent bins below 2", [](EncodeOptions& o) { o.binsTangent = 1; }, "--bins-tangent must be in 2..255 (got 1)"},
      {"normal bins above 255", [](EncodeOptions& o) { o.binsNormal = 256; },
       "--bins-normal must be in 2..255 (got 256)"},
      {"an error too small", [](EncodeOptions& o) { o.normalError = 0.001; },
       "--error must be between 0.002 and 1.0 voxels (got 0.001)"},
      {"an error too large", [](EncodeOptions& o) { o.normalError = 5; },
       "--error must be between 0.002 and 1.0 voxels (got 5)"},
      {"a negative error", [](EncodeOptions& o) { o.normalError = -0.1; },
       "--error must be between 0.002 and 1.0 voxels (got -0.1)"},
      {"a negative tangent error", [](EncodeOptions& o) { o.tangentError = -1; },
       "the tangent error must be a finite number >= 0"},
      {"a negative rdo weight", [](EncodeOptions& o) { o.rdoTangent = -1; },
       "the rate-distortion weights must be finite numbers >= 0"},
      {"a brick level below -1", [](EncodeOptions& o) { o.brickLevel = -2; },
       "--brick-level must be -1 (chosen from the surface) or 0..19 (got -2)"},
      {"a brick level past the deepest octree", [](EncodeOptions& o) { o.brickLevel = 20; },
       "--brick-level must be -1 (chosen from the surface) or 0..19 (got 20)"},
      {"no surface cells a brick", [](EncodeOptions& o) { o.brickSurfaceCells = 0; },
       "brickSurfaceCells must be positive"},
      {"negative threads", [](EncodeOptions& o) { o.threads = -1; }, "--threads must be >= 0 (0: all cores; got -1)"},
  };
}

}  // namespace

TEST_CASE("EncodeOptions::validate accepts the defaults and every value in range", "[codec][options]") {
  CHECK(refusal(EncodeOptions{}) == "");
  for (int bins : {2, 6, 255}) {
    EncodeOptions o;
    o.binsTangent = o.binsNormal = bins;
    CHECK(refusal(o) == "");
  }
  for (double e : {0.002, 0.05, 1.0}) {
    EncodeOptions o;
    o.normalError = e;
    CHECK(refusal(o) == "");
    EncodeOptions::Given given;
    given.error = true;
    CHECK(refusal(o, given) == "");
  }
}

TEST_CASE("EncodeOptions::validate refuses each bad value with a line naming its option", "[codec][options]") {
  for (const Bad& b : badOptions()) {
    INFO(b.what);
    EncodeOptions o;
    b.set(o);
    CHECK(refusal(o) == b.message);
  }
}

TEST_CASE("EncodeOptions::validate: the rules on what the caller set, in the caller's words", "[codec][options]") {
  EncodeOptions o;
  EncodeOptions::Given given;
  // An error the user set to 0 is out of range (0 is "no error" only when unset).
  given.error = true;
  CHECK(refusal(o, given) == "--error must be between 0.002 and 1.0 voxels (got 0)");
  o.normalError = 0.05;
  CHECK(refusal(o, given) == "");
  given.bins = true;
  CHECK(refusal(o, given) == "--error chooses the bins: give either --error or --bins-tangent/--bins-normal");
  given.bins = false;
  given.geometry = false;
  CHECK(refusal(o, given) == "--error needs geometry: it cannot go with --no-geometry");
  // Without an error, bins and no geometry go together.
  EncodeOptions plain;
  EncodeOptions::Given noError;
  noError.bins = true;
  noError.geometry = false;
  CHECK(refusal(plain, noError) == "");
  // Python's spelling of the same rules.
  given.names = {"error", "bins_tangent", "bins_normal", "bins_tangent/bins_normal", "geometry=False"};
  CHECK(refusal(o, given) == "error needs geometry: it cannot go with geometry=False");
  given.geometry = true;
  given.bins = true;
  CHECK(refusal(o, given) == "error chooses the bins: give either error or bins_tangent/bins_normal");
  EncodeOptions bins;
  bins.binsNormal = 300;
  CHECK(refusal(bins, given) == "bins_normal must be in 2..255 (got 300)");
}

TEST_CASE("encodeStream refuses bad options as validate() does, in every form", "[codec][options]") {
  const SignOctree octree = test::implicitOctree(4, test::sphere(8, 8, 8, 5));
  for (const Bad& b : badOptions()) {
    INFO(b.what);
    EncodeOptions o;
    b.set(o);
    auto refusedWith = [&](const std::function<void()>& encode) {
      try {
        encode();
      } catch (const std::invalid_argument& e) { return std::string(e.what()); }
      return std::string();
    };
    CHECK(refusedWith([&] { encodeStream(octree, {}, o); }) == b.message);
    CHECK(refusedWith([&] { encodeStream(SignOctree(octree), {}, o); }) == b.message);
    CHECK(refusedWith([&] { encodeStream(splitIntoBricks(SignOctree(octree), 1), {}, o, nullptr, {}); }) == b.message);
  }
}
