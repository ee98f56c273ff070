// Huge pages for the isoz executable's memory.
//
// A decode or encode fills arrays of 10-100 MB (cells, vertices, faces), and
// an encode of a .vdb reads hundreds of thousands of 2 KiB leaves, so much of
// its cost is first-touch page faults: 4 KiB each. Where the kernel gives
// transparent huge pages only on request (transparent_hugepage=madvise, as
// here and in many distributions), a 2 MiB page takes one fault instead of
// 512. Two requests, for this process only and without asking the user:
//
// - runWithHugePages: glibc asks for huge pages for all its heaps with
//   GLIBC_TUNABLES=glibc.malloc.hugetlb=1, a setting read only when a
//   process starts; so the executable runs itself again with it once.
//   Bonsai's one-core decode then takes 0.85x the time and the 2048^3
//   sphere's .vdb loads in 2.9 s instead of 4.5 (docs/notes/2026-12-benchmark-rounds.md,
//   "Allocator"). ISOZ_NO_HUGE_PAGES=1, or a hugetlb tunable of the user's
//   own, keeps the process as it was started; so does running under
//   valgrind.
// - operator new below advises blocks of 4 MiB and more itself, for the
//   process that could not run itself again.
//
// Only the executable does it: the library (and Python, and a user's program
// linking it) keeps the allocator it is given. Blocks stay malloc's own, so
// the standard operator delete frees them.
#include <sys/mman.h>

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <new>
#include <string>

#include "huge_pages.h"

namespace {

constexpr std::size_t kHugePage = std::size_t(2) << 20;
// Smaller blocks come from malloc's heap, where a fresh 2 MiB stretch is rare.
constexpr std::size_t kAdviseFrom = std::size_t(4) << 20;

void* allocate(std::size_t size) {
  void* p = std::malloc(size ? size : 1);
  if (p && size >= kAdviseFrom) {
    const std::uintptr_t start = (reinterpret_cast<std::uintptr_t>(p) + kHugePage - 1) & ~(kHugePage - 1);
    const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + size) & ~(kHugePage - 1);
    // Advice only: a kernel without transparent huge pages says no, and
    // nothing changes.
    if (end > start) madvise(reinterpret_cast<void*>(start), end - start, MADV_HUGEPAGE);
  }
  return p;
}

}  // namespace

void* operator new(std::size_t size) {
  if (void* p = allocate(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  if (void* p = allocate(size)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return allocate(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return allocate(size); }

namespace isoz::cli {

void runWithHugePages(char** argv) {
#if defined(__linux__) && defined(__GLIBC__)
  if (std::getenv("ISOZ_NO_HUGE_PAGES")) return;
  const char* given = std::getenv("GLIBC_TUNABLES");
  std::string tunables = given ? given : "";
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos) return;  // ours (the second start), or the user's
  // Under valgrind a second start would run outside it (it does not follow
  // exec unless asked): stay.
  const char* preload = std::getenv("LD_PRELOAD");
  if (preload && std::string(preload).find("vgpreload") != std::string::npos) return;
  // Only where huge pages come on request: with "always" they come anyway,
  // with "never" not at all.
  std::string mode;
  std::getline(std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled"), mode);
  if (mode.find("[madvise]") == std::string::npos) return;
  tunables += std::string(tunables.empty() ? "" : ":") + "glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // No second start (no /proc, say): go on as started, without the tunable.
  if (given)
    setenv("GLIBC_TUNABLES", given, 1);
  else
    unsetenv("GLIBC_TUNABLES");
#else
  (void)argv;
#endif
}

}  // namespace isoz::cli
