// A small parallel loop over independent items (bricks), standard C++ only,
// so the decoding core needs no threading library. Items are handed out one
// at a time from an atomic counter: bricks differ in size, and a static split
// would leave a thread idle behind the largest one.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

namespace isoz {

// Threads to use for `threads` (0: the hardware's concurrency), never more than `items`.
int effectiveThreads(int threads, std::size_t items);

// Threads each of `items` items may use inside itself while all run at
// once: 2 when `threads` leaves two an item (a one-brick stream on two
// cores), else 1.
int threadsPerItem(int threads, std::size_t items);

// Runs body(i) for every i in [0, n). With one thread (or one item) it runs
// inline. The first exception a body throws is rethrown after all threads
// stop; items not yet started are then skipped.
void parallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& body);

// The items by decreasing weight (ties in index order): the order to hand
// them out in, so that the threads do not end on one large item while the
// others idle.
std::vector<std::size_t> heaviestFirst(const std::vector<std::size_t>& weights);

}  // namespace isoz
