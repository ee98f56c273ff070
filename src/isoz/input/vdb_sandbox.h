// Reading an untrusted .vdb file in a child process held to limits (see
// VdbReadLimits in isoz/input.h for why).
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "isoz/input.h"

namespace isoz::input {

// The limits with their defaults filled in for a file of `fileBytes`.
VdbReadLimits resolvedLimits(const VdbReadLimits& limits, std::uintmax_t fileBytes);

// Whether runLimited sets the memory limit here: not without fork, nor under
// AddressSanitizer (which reserves terabytes of address space up front).
bool limitsMemory();

// Runs read() in a child process under `limits` (already resolved) and
// returns if it returned. Throws InputError naming `path` if it threw (its
// message), ran out of memory or CPU time, took more than 4x its CPU time and
// 5 s of wall time (a child that blocks), or died of a signal. read() runs
// in a forked copy of this process: it must not need other threads (OpenVDB's
// file reading does not). Without fork (not POSIX), calls nothing.
void runLimited(const std::string& path, const VdbReadLimits& limits, const std::function<void()>& read);

// The same, with a second pipe for the result: the child runs work(fd) and
// writes what it made to fd; the parent runs receive(fd) on the other end
// meanwhile (until end of file). An exception from receive() is kept and
// thrown after the child's own failure, if any, has been reported. Returns
// false without fork, having called nothing.
bool runLimited(const std::string& path, const VdbReadLimits& limits, const std::function<void(int)>& work,
                const std::function<void(int)>& receive);

}  // namespace isoz::input
