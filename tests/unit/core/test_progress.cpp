#include "hexembed/core/errors.hpp"
#include "hexembed/core/progress.hpp"
#include "hexembed/core/types.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace hexembed;

TEST(Progress, EmptyHookNeverCancels) { EXPECT_NO_THROW(report_progress({}, "stage", 0.5)); }

TEST(Progress, HookSeesStageAndFractionAndCanCancel) {
  std::vector<std::pair<std::string, double>> seen;
  ProgressFn hook = [&](std::string_view s, double f) {
    seen.emplace_back(std::string(s), f);
    return f < 0.75;
  };
  EXPECT_NO_THROW(report_progress(hook, "embed", 0.5));
  EXPECT_THROW(report_progress(hook, "embed", 0.8), Cancelled);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].first, "embed");
  EXPECT_DOUBLE_EQ(seen[1].second, 0.8);
}

