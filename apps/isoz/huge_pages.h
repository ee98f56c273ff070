// Huge pages for the isoz executable (huge_pages.cpp).
#pragma once

namespace isoz::cli {

// Runs the executable again with glibc asking for transparent huge pages for
// its heaps, when the kernel gives them on request and nothing says
// otherwise; returns (doing nothing) when it need not or cannot. Call first
// thing in main, with main's argv.
void runWithHugePages(char** argv);

}  // namespace isoz::cli
