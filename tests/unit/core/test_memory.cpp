#include "hexembed/core/memory.hpp"
#include "hexembed/core/errors.hpp"

#include <gtest/gtest.h>

#include <vector>

using namespace hexembed;

TEST(Memory, AvailableIsPositiveAndPeakGrowsWithAnAllocation) {
  EXPECT_GT(available_memory_bytes(), 0u);
  const auto before = peak_memory_bytes();
  std::vector<char> big(64u << 20, 1);  // touch 64 MB
  volatile char sink = big[big.size() / 2];
  (void)sink;
  EXPECT_GE(peak_memory_bytes(), before);
  EXPECT_GE(peak_memory_bytes(), 64u << 20);
}

TEST(Memory, RequireMemoryRefusesMoreThanTheMachineHas) {
  EXPECT_NO_THROW(require_memory(1024, "a small array"));
  const auto avail = available_memory_bytes();
  try {
    require_memory(avail + (1ull << 30), "a huge grid");
    FAIL() << "expected ResourceError";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find("a huge grid"), std::string::npos) << e.what();
  }
}

TEST(Memory, FormatBytes) {
  EXPECT_EQ(format_bytes(512), "512 B");
  EXPECT_EQ(format_bytes(1500), "1.5 kB");
  EXPECT_EQ(format_bytes(2'500'000), "2.5 MB");
  EXPECT_EQ(format_bytes(3'000'000'000ull), "3.0 GB");
}
