#include "isoz/input/vdb_input.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <istream>
#include <ostream>
#include <sstream>
#include <streambuf>
#include <vector>

#include <openvdb/io/Stream.h>

#include "isoz/input/vdb_grid_choice.h"
#include "isoz/input/vdb_sandbox.h"

namespace isoz::input {
namespace {

// std::streambuf over bytes in memory, seekable within them; a read past the
// end gets end of file.
class MemoryBuf : public std::streambuf {
 public:
  MemoryBuf(const char* data, std::size_t size) {
    char* p = const_cast<char*>(data);  // only ever read
    setg(p, p, p + size);
  }

 protected:
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override {
    const off_type base =
        dir == std::ios_base::beg ? 0 : (dir == std::ios_base::cur ? gptr() - eback() : egptr() - eback());
    if (off < -base || off > (egptr() - eback()) - base) return pos_type(off_type(-1));
    setg(eback(), eback() + base + off, egptr());
    return pos_type(base + off);
  }
  pos_type seekpos(pos_type pos, std::ios_base::openmode which) override {
    return seekoff(off_type(pos), std::ios_base::beg, which);
  }
};

// The grid of a one-grid .vdb file, parsed from the file mapped into memory
// as an OpenVDB stream (a .vdb file is one, with its grids' offsets besides).
// io::File reads through a std::ifstream with a seek and a read call per
// leaf: a 2048^3 level set (404 k leaves) took 3.7-4.6 s that way here. Its
// delayed loading maps the file too and is as fast, but on corrupt files it
// reads past what the file holds: the fuzz regressions gave a different error
// from run to run. Here a read past the end is end of file, the same every
// time. Null when the file cannot be mapped (then io::File reads it). (A
// file cut short while it is mapped ends the reading process with SIGBUS:
// the limited child's is reported as a crash; --vdb-trusted trusts it.)
openvdb::GridBase::Ptr readOnlyGrid(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return nullptr;
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size <= 0) {
    ::close(fd);
    return nullptr;
  }
  const std::size_t size = std::size_t(st.st_size);
  void* map = mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) return nullptr;  // e.g. under a tight address-space limit
  struct Unmap {
    void* p;
    std::size_t n;
    ~Unmap() { munmap(p, n); }
  } unmap{map, size};
  MemoryBuf buf(static_cast<const char*>(map), size);
  std::istream in(&buf);
  openvdb::io::Stream stream(in, /*delayLoad=*/false);
  openvdb::GridPtrVecPtr grids = stream.getGrids();
  if (!grids || grids->size() != 1)
    throw InputError("its data holds " + std::to_string(grids ? grids->size() : 0) +
                     " grids where its header names one");
  return grids->front();
}

// Opens `path` and reads the chosen grid. Throws InputError, or std::bad_alloc
// as it is (the limited read tells running out of memory from other errors).
openvdb::FloatGrid::Ptr readFloatGrid(const std::string& path, const InputOptions& options) {
  openvdb::initialize();
  openvdb::io::File file(path);
  openvdb::GridBase::Ptr base;
  openvdb::GridPtrVecPtr metas;
  try {
    file.open(/*delayLoad=*/false);  // no delayed loading: timing is honest and later access thread-safe
    metas = file.readAllGridMetadata();
  } catch (const std::bad_alloc&) { throw; } catch (const std::exception& e) {
    throw InputError("cannot read the VDB file " + path + ": " + e.what());
  }
  if (!metas || metas->empty()) throw InputError(path + " holds no grids");

  // chooseVdbGrid has chosen a float grid by name from the same metadata.
  openvdb::GridBase::Ptr chosen;
  for (const auto& g : *metas)
    if (g->getName() == options.gridName && g->isType<openvdb::FloatGrid>()) {
      chosen = g;
      break;
    }
  if (!chosen) throw InputError("no float grid named '" + options.gridName + "' in " + path);

  try {
    if (metas->size() == 1) base = readOnlyGrid(path);
    if (!base) base = file.readGrid(chosen->getName());
  } catch (const std::bad_alloc&) { throw; } catch (const std::exception& e) {
    throw InputError("cannot read grid '" + chosen->getName() + "' from " + path + ": " + e.what());
  }
  file.close();

  openvdb::FloatGrid::Ptr grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  if (!grid) throw InputError("grid '" + chosen->getName() + "' in " + path + " is not a float grid");
  grid->setName(chosen->getName());
  return grid;
}

// std::streambuf over a file descriptor (a pipe end), buffered. The buffers
// are on the heap: under the child's address-space limit a large frame
// would fault on stack growth (a crash) where an allocation throws.
class FdBuf : public std::streambuf {
 public:
  explicit FdBuf(int fd) : fd_(fd), in_(kSize), out_(kSize) {
    setg(in_.data(), in_.data(), in_.data());
    setp(out_.data(), out_.data() + kSize);
  }
  ~FdBuf() override { sync(); }

 protected:
  int_type underflow() override {
    ssize_t n;
    do n = ::read(fd_, in_.data(), kSize);
    while (n < 0 && errno == EINTR);
    if (n <= 0) return traits_type::eof();
    setg(in_.data(), in_.data(), in_.data() + n);
    return traits_type::to_int_type(in_[0]);
  }
  int_type overflow(int_type c) override {
    if (sync() != 0) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) *pptr() = traits_type::to_char_type(c), pbump(1);
    return traits_type::not_eof(c);
  }
  int sync() override {
    for (char* p = pbase(); p < pptr();) {
      const ssize_t n = ::write(fd_, p, std::size_t(pptr() - p));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return -1;
      p += n;
    }
    setp(out_.data(), out_.data() + kSize);
    return 0;
  }

 private:
  static constexpr std::size_t kSize = std::size_t(1) << 20;  // the pipe's size (vdb_sandbox.cpp)
  int fd_;
  std::vector<char> in_, out_;
};

// Reads the grid in a child process held to the limits, which hands it back
// through a pipe uncompressed: the parent does not read (and decompress) the
// file a second time, which took as long as the child's read (7 s of a 2048^3
// level set's 35 s encode). What the parent parses is OpenVDB's own writing
// of a grid that the limited read accepted.
// Lists the file's grids into `grids`, chooses one (vdb_grid_choice.h) and
// reads it; errors after the choice end with its hint.
openvdb::FloatGrid::Ptr readChosenGrid(const std::string& path, const InputOptions& given,
                                       std::vector<VdbGridInfo>& grids) {
  grids = readGridMetadata(path);
  const GridChoice choice = chooseVdbGrid(grids, given.gridName, path);
  InputOptions options = given;
  options.gridName = choice.name;
  try {
    return readFloatGrid(path, options);
  } catch (const InputError& e) { throw InputError(e.what() + (choice.hint.empty() ? "" : "; " + choice.hint)); }
}

openvdb::FloatGrid::Ptr readChosenGridLimited(const std::string& path, const InputOptions& options,
                                              const VdbReadLimits& limits, std::vector<VdbGridInfo>& grids,
                                              bool& done) {
  openvdb::initialize();  // the parent parses grids too
  openvdb::FloatGrid::Ptr grid;
  done = runLimited(
      path, limits,
      [&](int fd) {
        std::vector<VdbGridInfo> list;
        openvdb::FloatGrid::Ptr g = readChosenGrid(path, options, list);
        FdBuf buf(fd);
        std::ostream out(&buf);
        // The listing (its length on a line of its own), then the grid.
        const std::string listing = serialized(list);
        out << listing.size() << "\n" << listing;
        openvdb::io::Stream stream(out);
        stream.setCompression(openvdb::io::COMPRESS_NONE);
        stream.write(openvdb::GridCPtrVec{g});
        out.flush();
        if (!out) throw InputError("cannot hand the grid of " + path + " back from the reading process");
      },
      [&](int fd) {
        FdBuf buf(fd);
        std::istream in(&buf);
        std::size_t length = 0;
        std::string listing;
        if (in >> length && in.get() == '\n' && length < (std::size_t(1) << 30)) {
          listing.resize(length);
          in.read(&listing[0], std::streamsize(length));
        }
        if (!in) throw InputError("the reading process of " + path + " handed back no grid");
        grids = deserialized(listing, path);
        openvdb::io::Stream stream(in, /*delayLoad=*/false);
        openvdb::GridPtrVecPtr got = stream.getGrids();
        if (!got || got->size() != 1) throw InputError("the reading process of " + path + " handed back no grid");
        grid = openvdb::gridPtrCast<openvdb::FloatGrid>(got->front());
      });
  return grid;
}

}  // namespace

InputGrid loadVdb(const std::string& path, const InputOptions& options) {
  openvdb::FloatGrid::Ptr grid;
  std::vector<VdbGridInfo> grids;
  try {
    bool limited = false;
    if (options.vdbLimits) {
      std::error_code ec;
      const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
      if (!ec) grid = readChosenGridLimited(path, options, resolvedLimits(*options.vdbLimits, bytes), grids, limited);
    }
    if (!limited) grid = readChosenGrid(path, options, grids);
  } catch (const std::bad_alloc&) { throw InputError("not enough memory to read " + path); }
  // The same choice the reading made, from the same listing: what to say.
  const GridChoice choice = chooseVdbGrid(grids, options.gridName, path);
  const std::string hint = choice.hint.empty() ? "" : "; " + choice.hint;
  if (!grid) throw InputError("cannot read grid '" + choice.name + "' of " + path + hint);
  InputOptions chosen = options;
  chosen.gridName = choice.name;
  InputGrid in = floatGridInput(grid, chosen, " from " + path);
  in.notes.insert(in.notes.begin(), choice.notes.begin(), choice.notes.end());
  in.gridHint = choice.hint;
  return in;
}

InputGrid floatGridInput(openvdb::FloatGrid::Ptr grid, const InputOptions& options, const std::string& from) {
  InputGrid in;
  in.grid = std::move(grid);
  const bool levelSet = in.grid->getGridClass() == openvdb::GRID_LEVEL_SET;
  const bool fog = in.grid->getGridClass() == openvdb::GRID_FOG_VOLUME;
  in.source = levelSet ? SourceKind::LevelSet : SourceKind::FogVolume;
  // A fog volume is a density in [0, 1] that is 0 outside: its surface is
  // where it crosses one half, and the inside is above.
  in.iso = options.iso.value_or(fog ? 0.5 : 0.0);
  in.inside = options.inside.value_or(fog ? Inside::Above : Inside::Below);
  in.name = in.grid->getName();
  if (fog && (!options.iso || !options.inside))
    in.notes.push_back("grid '" + in.name + "' is a fog volume: " + (options.iso ? "" : "--iso 0.5 ") +
                       (options.inside ? "" : "--inside above ") + "by default");

  std::ostringstream s;
  s << (levelSet ? "level set"
        : fog    ? "fog volume"
                 : "float grid")
    << " '" << in.name << "'" << from << ", voxel size " << in.grid->voxelSize()[0] << ", "
    << in.grid->activeVoxelCount() << " active voxels, iso " << in.iso << " (inside "
    << (in.inside == Inside::Above ? "above" : "below") << ")";
  in.description = s.str();
  return in;
}

}  // namespace isoz::input
