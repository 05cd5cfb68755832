#pragma once
/// @file memory.hpp
/// Memory figures: what the machine has available (checked before large allocations) and the
/// process's peak resident size (reported in the JSON report and the benchmarks).

#include <cstdint>
#include <string>

namespace hexembed {

/// Bytes of memory available to a new allocation (Linux MemAvailable, capped by RLIMIT_AS and the
/// cgroup limit when set). Returns a large value when unknown.
std::uint64_t available_memory_bytes();

/// Peak resident set size of this process in bytes (getrusage).
std::uint64_t peak_memory_bytes();

/// Throws ResourceError naming `what` when `bytes` exceeds `available_memory_bytes()` (with a margin).
void require_memory(std::uint64_t bytes, const std::string& what);

/// "1.5 GB" style.
std::string format_bytes(std::uint64_t bytes);

}  // namespace hexembed
