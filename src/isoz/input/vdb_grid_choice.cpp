#include "isoz/input/vdb_grid_choice.h"

#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <sstream>

#include <openvdb/io/File.h>

#include "isoz/input/vdb_sandbox.h"

namespace isoz::input {

std::vector<VdbGridInfo> readGridMetadata(const std::string& path) {
  openvdb::initialize();
  openvdb::io::File file(path);
  openvdb::GridPtrVecPtr metas;
  try {
    file.open(/*delayLoad=*/false);
    metas = file.readAllGridMetadata();
    file.close();
  } catch (const std::bad_alloc&) { throw; } catch (const std::exception& e) {
    throw InputError("cannot read the VDB file " + path + ": " + e.what());
  }
  std::vector<VdbGridInfo> grids;
  if (!metas) return grids;
  for (const openvdb::GridBase::Ptr& g : *metas) {
    VdbGridInfo info;
    info.name = g->getName();
    info.gridClass = openvdb::GridBase::gridClassToString(g->getGridClass());
    info.valueType = g->valueType();
    const openvdb::Vec3d v = g->voxelSize();
    info.voxelSize = {v[0], v[1], v[2]};
    if (auto count = g->getMetadata<openvdb::Int64Metadata>(openvdb::GridBase::META_FILE_VOXEL_COUNT))
      if (count->value() >= 0) info.activeVoxels = std::uint64_t(count->value());
    grids.push_back(std::move(info));
  }
  return grids;
}

namespace {

// The listing through a pipe: per grid, its strings as decimal length, ':',
// bytes, and its numbers as text, each ended by '\n'.
void putString(std::string& out, const std::string& v) { out += std::to_string(v.size()) + ":" + v + "\n"; }

}  // namespace

std::string serialized(const std::vector<VdbGridInfo>& grids) {
  std::string out = std::to_string(grids.size()) + "\n";
  for (const VdbGridInfo& g : grids) {
    putString(out, g.name);
    putString(out, g.gridClass);
    putString(out, g.valueType);
    std::ostringstream nums;
    nums.precision(17);
    nums << g.voxelSize[0] << " " << g.voxelSize[1] << " " << g.voxelSize[2] << " "
         << (g.activeVoxels ? std::to_string(*g.activeVoxels) : std::string("-")) << "\n";
    out += nums.str();
  }
  return out;
}

std::vector<VdbGridInfo> deserialized(const std::string& in, const std::string& path) {
  std::size_t at = 0;
  auto fail = [&]() -> InputError {
    return InputError("the reading process of " + path + " handed back no grid list");
  };
  auto line = [&]() {
    const std::size_t end = in.find('\n', at);
    if (end == std::string::npos) throw fail();
    std::string l = in.substr(at, end - at);
    at = end + 1;
    return l;
  };
  auto string = [&]() {
    const std::size_t colon = in.find(':', at);
    if (colon == std::string::npos) throw fail();
    const std::size_t n = std::stoul(in.substr(at, colon - at));
    if (colon + 1 + n >= in.size()) throw fail();
    std::string v = in.substr(colon + 1, n);
    at = colon + 1 + n + 1;
    return v;
  };
  std::vector<VdbGridInfo> grids(std::stoul(line()));
  for (VdbGridInfo& g : grids) {
    g.name = string();
    g.gridClass = string();
    g.valueType = string();
    std::istringstream nums(line());
    std::string active;
    nums >> g.voxelSize[0] >> g.voxelSize[1] >> g.voxelSize[2] >> active;
    if (active != "-") g.activeVoxels = std::stoull(active);
  }
  return grids;
}

namespace {

void writeAll(int fd, const std::string& bytes) {
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InputError("cannot hand the grid list back from the reading process");
    done += std::size_t(n);
  }
}

std::string readAll(int fd) {
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return out;
    out.append(buf, std::size_t(n));
  }
}

bool isFloat(const VdbGridInfo& g) { return g.valueType == "float"; }

std::string listText(const std::vector<VdbGridInfo>& grids) {
  std::string list;
  for (const VdbGridInfo& g : grids) list += (list.empty() ? "" : ", ") + gridText(g);
  return list.empty() ? "none" : list;
}

std::string fileName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

}  // namespace

std::string gridText(const VdbGridInfo& g) { return "'" + g.name + "' (" + g.gridClass + ", " + g.valueType + ")"; }

GridChoice chooseVdbGrid(const std::vector<VdbGridInfo>& grids, const std::string& gridName, const std::string& path) {
  const std::string listing = "the grids of " + fileName(path) + ": " + listText(grids);
  if (grids.empty()) throw InputError(path + " holds no grids");
  GridChoice choice;
  if (grids.size() > 1) choice.hint = listing + "; choose one with --grid NAME";
  if (!gridName.empty()) {
    for (const VdbGridInfo& g : grids)
      if (g.name == gridName) {
        if (!isFloat(g))
          throw InputError("grid '" + gridName + "' in " + path + " holds " + g.valueType +
                           " values, not float (isoz encodes float grids); " + listing);
        choice.name = g.name;
        return choice;
      }
    throw InputError("no grid named '" + gridName + "' in " + path + "; " + listing);
  }
  const VdbGridInfo* taken = nullptr;
  for (const VdbGridInfo& g : grids)
    if (isFloat(g) && g.gridClass == "level set") {
      taken = &g;
      break;
    }
  for (const VdbGridInfo& g : grids)
    if (!taken && isFloat(g)) taken = &g;
  if (!taken) throw InputError(path + " has no float grid; " + listing);
  choice.name = taken->name;
  if (grids.size() > 1) {
    std::string skipped;
    for (const VdbGridInfo& g : grids)
      if (&g != taken) skipped += (skipped.empty() ? "" : ", ") + gridText(g);
    choice.notes.push_back(
        "grid " + gridText(*taken) + " taken from " + fileName(path) +
        (taken->gridClass == "level set" ? " (the first level set)" : " (the first float grid; no level set)") +
        "; skipped " + skipped + "; --grid NAME takes another");
  }
  return choice;
}

}  // namespace isoz::input

namespace isoz {

std::vector<VdbGridInfo> listVdbGrids(const std::string& path, const std::optional<VdbReadLimits>& limits) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError("cannot open " + path + ": no such file");
  try {
    // OpenVDB trusts the sizes the file states: the metadata is read first in
    // a child process held to the limits, as loadInput reads grids.
    // The child hands the listing back: the parent does not touch the file
    // (nor grow its heap, which a later limited read would inherit).
    if (limits) {
      const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
      std::string listing;
      if (!ec && input::runLimited(
                     path, input::resolvedLimits(*limits, bytes),
                     [&](int fd) { input::writeAll(fd, input::serialized(input::readGridMetadata(path))); },
                     [&](int fd) { listing = input::readAll(fd); }))
        return input::deserialized(listing, path);
    }
    return input::readGridMetadata(path);
  } catch (const std::bad_alloc&) { throw InputError("not enough memory to read " + path); }
}

}  // namespace isoz
