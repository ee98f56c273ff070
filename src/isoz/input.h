// isoz public API: inputs and the encoder side (OpenVDB, TBB).
//
//   isoz::InputGrid in = isoz::loadInput("bunny.vdb", {});
//   isoz::BuiltOctree built = isoz::buildOctree(in);
//   std::vector<uint8_t> bytes = isoz::encodeStream(built.octree, built.header);
//
// Every input becomes an OpenVDB FloatGrid plus an iso value and an inside
// convention; the sign of a grid point is value <= iso (Inside::Below) or
// value >= iso (Inside::Above). Outside the grid everything is outside.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <openvdb/openvdb.h>

#include "isoz/codec.h"

namespace isoz {

// Bad input: unreadable file, unknown format, wrong size, no surface, ...
// The message is one line that says what is wrong and how to fix it.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class InputKind { Auto, Vdb, Raw, Mesh };

// OpenVDB's reader trusts the sizes a .vdb file states: a corrupt file of a
// few hundred bytes can make it allocate gigabytes or loop for minutes before
// it reports an error (tests/fuzz/regressions/openvdb). With limits, loadInput
// first reads the grid in a child process (POSIX fork) held to them, and reads
// it itself only after the child succeeded; a file that breaks a limit, or
// crashes OpenVDB, is one InputError. The cost is a second read of the file
// (docs/notes/2026-12-24-figures-from-comments.md).
// Not on platforms without fork.
struct VdbReadLimits {
  std::uint64_t memoryBytes = 0;  // address space the read may add; 0: 1 GiB + 32 x the file size
  double cpuSeconds = 0;          // CPU time of the read; 0: 2 s + 1 s per whole 10 MB of file
};
enum class SampleType { U8, I16, U16, F32 };

// How a mesh's inside is found (README "Meshes of any quality").
enum class MeshSign {
  Auto,     // Closed for a closed, consistently oriented mesh, else Winding (Shell when nothing is enclosed)
  Closed,   // OpenVDB's meshToLevelSet and its flood fill (right for closed meshes only)
  Winding,  // inside where the generalized winding number |w| >= 0.5
  Shell,    // a thin shell |distance| <= shellHalfWidth voxels around the surface
};

struct InputOptions {
  InputKind kind = InputKind::Auto;  // Auto: from the file name
  std::string gridName;              // .vdb: grid to use (default: the first level set, else the first float grid)
  std::optional<double> iso;     // default 0 for level sets and meshes, 0.5 for fog volumes; required for raw volumes
  std::optional<Inside> inside;  // default Below for level sets and meshes, Above for fog and raw volumes
  std::optional<std::array<int, 3>> dims;        // raw: NX,NY,NZ (default: parsed from the file name)
  std::optional<SampleType> type;                // raw: sample type (default: parsed from the file name)
  int resolution = 256;                          // meshes: voxels along the longest bounding-box side
  MeshSign sign = MeshSign::Auto;                // meshes: how the inside is found
  double shellHalfWidth = 0.5;                   // meshes, MeshSign::Shell: half-width of the shell in voxels
  std::optional<std::array<double, 3>> spacing;  // raw: voxel size per axis (default 1,1,1: index = voxel)
  std::optional<VdbReadLimits> vdbLimits = VdbReadLimits{};  // .vdb: unset reads in this process, unbounded
};

struct InputGrid {
  openvdb::FloatGrid::Ptr grid;
  double iso = 0;
  Inside inside = Inside::Below;
  SourceKind source = SourceKind::Unknown;
  std::string name;         // grid name (the .vdb grid's, else the file's stem)
  std::string description;  // one line for people, e.g. "raw volume 256x256x256 u8, iso 60 (inside above)"
  // Lines for people on what was chosen for the user (which grid of a .vdb,
  // a fog volume's defaults); `isoz encode` prints them on stderr.
  std::vector<std::string> notes;
  // A .vdb with several grids: its grids and "--grid NAME", which errors
  // about the chosen grid end with (buildOctree's too).
  std::string gridHint;
  std::vector<std::string> warnings;  // lines to show even when quiet, e.g. a mesh's surface not all encoded
  // Meshes: the share of the input's area within 2 voxels of a change of sign
  // of the encoded lattice (so of the encoded surface); see README.
  std::optional<double> coverage;
};

// One grid of a .vdb file, as its metadata describes it.
struct VdbGridInfo {
  std::string name;
  std::string gridClass;  // "level set", "fog volume", "staggered" or "unknown" (OpenVDB's names)
  std::string valueType;  // "float", "vec3s", ...
  std::array<double, 3> voxelSize{0, 0, 0};
  std::optional<std::uint64_t> activeVoxels;  // the statistics OpenVDB writes with a grid, when the file has them
};

// The grids of a .vdb file in the order OpenVDB lists them (by name, as
// vdb_print does; not the order they were written in), reading only
// their metadata (first within `limits`, as loadInput does). Throws InputError.
std::vector<VdbGridInfo> listVdbGrids(const std::string& path,
                                      const std::optional<VdbReadLimits>& limits = VdbReadLimits{});

// Throws InputError.
InputGrid loadInput(const std::string& path, const InputOptions& options = {});

// A dense volume in memory: sample (x, y, z) is the `type` value (native byte
// order) at data + x * strides[0] + y * strides[1] + z * strides[2] bytes.
// strides {0, 0, 0} means packed, x fastest (the raw file layout).
struct VolumeView {
  const void* data = nullptr;
  std::array<int, 3> dims{0, 0, 0};  // NX, NY, NZ
  SampleType type = SampleType::F32;
  std::array<std::ptrdiff_t, 3> strides{0, 0, 0};
};

// The grid loadInput makes of a raw file holding the same samples (options as
// for raw volumes: iso required, inside default above, spacing), named
// `name`. The samples are read once, slice by slice; no copy is kept.
// Throws InputError.
InputGrid loadVolume(const VolumeView& volume, const InputOptions& options, const std::string& name = "volume");

// A FloatGrid already in memory (shared, not copied): what loadInput makes of
// a .vdb file holding it (unless the options say otherwise iso 0 and inside
// below, a fog volume iso 0.5 and inside above; name from the grid). Throws
// InputError for a null grid; an empty one has an empty surface (buildOctree).
InputGrid inputFromGrid(openvdb::FloatGrid::Ptr grid, const InputOptions& options = {});

struct BuildStats {
  double seconds = 0;                                         // wall time of buildOctree (buildOctreeAndPlace: of both)
  double placeSeconds = 0;                                    // of which placing the vertices (buildOctreeAndPlace)
  std::size_t surfaceCells = 0;                               // unit cells whose corners disagree
  std::array<int, 3> insideMin{0, 0, 0}, insideMax{0, 0, 0};  // index bbox of the inside points
  // Empty when the surface is not; else why it is ("grid 'surface' is empty
  // (no active voxels or tiles)", "no point of ... is inside at iso ..."):
  // then the octree is the smallest domain's root, a leaf, and meshes to nothing.
  std::string emptyReason;
};

struct BuiltOctree {
  SignOctree octree;
  StreamHeader header;  // metadata for encodeStream: transform, iso, inside, grid name, source
  BuildStats stats;
};

// The complete sign octree of the grid's isosurface. The domain is the
// smallest cube of 2^L + 1 points that holds every inside point with a margin
// of one outside point, so the surface is closed. When no point is inside
// (an empty grid, or one whose values are all outside), the surface is empty:
// the domain is the smallest (L = 1) and stats.emptyReason says why. Throws
// InputError when the background itself is inside (the inside would be
// unbounded), or when the transform is not affine.
BuiltOctree buildOctree(const InputGrid& input);

}  // namespace isoz
