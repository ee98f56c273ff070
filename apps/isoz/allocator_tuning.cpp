// The isoz executable keeps freed memory for reuse instead of returning it
// to the kernel at once.
//
// A decode or encode allocates and frees arrays of 1-60 MB in turn (a
// brick's cells, vertices, frames, the mesh's growing polygon list). glibc
// gives blocks above its mmap threshold (128 KiB at first, raised as blocks
// are freed, at most 32 MiB) pages of their own and unmaps them on free, and
// trims the heap's top above 128 KiB free: so each new array takes its pages
// from the kernel again, a 4 KiB first-touch fault each. On bonsai's one-core
// decode that was a fifth of the process time; with blocks up to 64 MiB
// served from the heap and up to 256 MiB kept free at its top, the faults
// fall from about 9,000 to 5,000 and the decode takes 0.87x the time (paired
// whole-process runs, docs/notes/2026-12-benchmark-rounds.md, "Allocator"). Peak memory grows by
// at most the memory kept free, and by about 1 MB on bonsai.
//
// Not one arena for every thread (M_ARENA_MAX 1), though it was tried:
// glibc gives each further thread an arena of 64 MiB heaps that it unmaps
// as soon as one is wholly free, so the dragon's decode -o x.vdb at two
// threads takes 16,500-18,100 page faults (2,000 with one arena); but with
// one arena the two threads wait on its lock (system time 0.18 -> 0.40 s)
// and on a quiet machine the decode took 1.10x the wall time (paired
// whole-process runs, docs/notes/2026-12-24-vdb-output-serial-parts.md,
// "One malloc arena").
//
// A top pad of 64 MiB instead: glibc deletes a further thread's heap when a
// free leaves it wholly free, unless the free space below it and the top pad
// say to keep it; with the pad as large as a heap (HEAP_MAX_SIZE, 64 MiB) no
// heap is deleted, so its pages stay mapped for the next brick, and the
// threads keep their own arenas. The dragon's decode -o x.vdb at two threads
// then takes 1,600-1,900 page faults instead of 19,000 and 0.96-0.99x the CPU (paired
// whole-process runs, docs/notes/2026-12-24-vdb-output-serial-parts.md,
// "2026-12-25"). The main arena grows by brk in steps of the pad, which costs
// address space only: pages never touched are not resident. A kept heap
// serves only its own arena, so the peak can grow: the same for that
// decode, 19 MiB more (348 against 329 MiB) for the dragon's encode.
//
// Only the executable does it, before main: the library (and Python, and a
// user's program linking it) keeps the allocator settings it is given.
#include <cstdlib>  // defines __GLIBC__ where the C library is glibc

#if defined(__GLIBC__)
#include <malloc.h>

namespace {

struct AllocatorTuning {
  AllocatorTuning() {
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    mallopt(M_TOP_PAD, 64 << 20);
  }
};

const AllocatorTuning tuning;

}  // namespace
#endif
