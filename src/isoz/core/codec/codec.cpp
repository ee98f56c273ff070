#include "isoz/codec.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "isoz/core/octree/cell_key.h"

namespace isoz {
namespace {

// The range of EncodeOptions::normalError (isoz encode --error), in voxels:
// below 0.002 the bins pass 255 on real surfaces; above 1 a vertex may leave
// its cell's neighbourhood.
constexpr double kMinError = 0.002, kMaxError = 1.0;

// A number as a user typed it (0.05, not 0.050000).
std::string numberText(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

}  // namespace

void EncodeOptions::validate() const { validate(Given{}); }

void EncodeOptions::validate(const Given& given) const {
  auto fail = [](const std::string& message) { throw std::invalid_argument(message); };
  const Given::Names& n = given.names;
  if (scheme != ContextScheme::Isoz && scheme != ContextScheme::Paper) fail("unknown context scheme");
  for (auto [bins, name] : {std::pair{binsTangent, n.binsTangent}, std::pair{binsNormal, n.binsNormal}})
    if (bins < 2 || bins > 255) fail(std::string(name) + " must be in 2..255 (got " + std::to_string(bins) + ")");
  if (given.error || normalError != 0) {
    if (!(normalError >= kMinError && normalError <= kMaxError))
      fail(std::string(n.error) + " must be between 0.002 and 1.0 voxels (got " + numberText(normalError) + ")");
    if (given.bins) fail(std::string(n.error) + " chooses the bins: give either " + n.error + " or " + n.bins);
    if (!given.geometry) fail(std::string(n.error) + " needs geometry: it cannot go with " + n.noGeometry);
  }
  if (!(tangentError >= 0 && std::isfinite(tangentError))) fail("the tangent error must be a finite number >= 0");
  if (!(rdoNormal >= 0 && std::isfinite(rdoNormal)) || !(rdoTangent >= 0 && std::isfinite(rdoTangent)) ||
      !(rdoReferencedNormal >= 0 && std::isfinite(rdoReferencedNormal)))
    fail("the rate-distortion weights must be finite numbers >= 0");
  if (brickLevel < -1 || brickLevel >= kMaxLevels)
    fail(std::string(n.brickLevel) + " must be -1 (chosen from the surface) or 0.." + std::to_string(kMaxLevels - 1) +
         " (got " + std::to_string(brickLevel) + ")");
  // The target of the brick-level rule: only used, so only checked, when the rule chooses.
  if (brickLevel == -1 && brickSurfaceCells == 0) fail("brickSurfaceCells must be positive");
  if (threads < 0) fail(std::string(n.threads) + " must be >= 0 (0: all cores; got " + std::to_string(threads) + ")");
}

std::size_t StreamStats::leafBytes() const {
  std::size_t n = 0;
  for (const auto& l : levels) n += l.leafBytes;
  return n;
}
std::size_t StreamStats::signBytes() const {
  std::size_t n = 0;
  for (const auto& l : levels) n += l.signBytes;
  return n;
}
std::uint64_t StreamStats::leafBits() const {
  std::uint64_t n = 0;
  for (const auto& l : levels) n += l.leafBits;
  return n;
}
std::uint64_t StreamStats::signBits() const {
  std::uint64_t n = 0;
  for (const auto& l : levels) n += l.signBits;
  return n;
}

}  // namespace isoz
