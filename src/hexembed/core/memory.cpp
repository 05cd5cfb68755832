#include "hexembed/core/memory.hpp"

#include "hexembed/core/errors.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

#include <fstream>
#include <limits>
#include <sstream>

namespace hexembed {

namespace {

std::uint64_t read_u64_file(const char* path) {
  std::ifstream in(path);
  std::string s;
  if (!(in >> s) || s == "max") return std::numeric_limits<std::uint64_t>::max();
  try {
    return std::stoull(s);
  } catch (...) {
    return std::numeric_limits<std::uint64_t>::max();
  }
}

}  // namespace

std::uint64_t available_memory_bytes() {
  std::uint64_t avail = std::numeric_limits<std::uint64_t>::max();
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("MemAvailable:", 0) == 0) {
      std::istringstream ss(line.substr(13));
      std::uint64_t kb = 0;
      if (ss >> kb) avail = kb * 1024ULL;
      break;
    }
  }
  rlimit rl{};
  if (getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) avail = std::min<std::uint64_t>(avail, rl.rlim_cur);
  avail = std::min(avail, read_u64_file("/sys/fs/cgroup/memory.max"));
  return avail;
}

std::uint64_t peak_memory_bytes() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<std::uint64_t>(ru.ru_maxrss) * 1024ULL;
}

std::string format_bytes(std::uint64_t bytes) {
  const double b = static_cast<double>(bytes);
  if (b >= 1e9) return fmt::format("{:.1f} GB", b / 1e9);
  if (b >= 1e6) return fmt::format("{:.1f} MB", b / 1e6);
  if (b >= 1e3) return fmt::format("{:.1f} kB", b / 1e3);
  return fmt::format("{} B", bytes);
}

void require_memory(std::uint64_t bytes, const std::string& what) {
  const std::uint64_t avail = available_memory_bytes();
  // Keep 10% of what is available for everything else the run allocates.
  if (static_cast<double>(bytes) > 0.9 * static_cast<double>(avail)) {
    throw ResourceError(fmt::format("{} needs about {} of memory, the machine has {} available", what,
                                    format_bytes(bytes), format_bytes(avail)));
  }
}

}  // namespace hexembed
