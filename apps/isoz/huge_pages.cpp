// Large allocations of the isoz executable ask for transparent huge pages.
//
// A decode fills a few arrays of 10-100 MB (cells, vertices, faces) once, so
// its cost is largely first-touch page faults: 4 KiB each, about a fifth of a
// bonsai decode on the project's machine, and more at 2048^3. Where the
// kernel gives huge pages only on request (transparent_hugepage=madvise, as
// here and in many distributions), a 2 MiB page takes one fault instead of
// 512. This is what glibc does with GLIBC_TUNABLES=glibc.malloc.hugetlb=1,
// for this process only and without asking the user to set it.
//
// Only the executable does it: the library (and Python, and a user's program
// linking it) keeps the allocator it is given. Blocks stay malloc's own, so
// the standard operator delete frees them.
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <new>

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
