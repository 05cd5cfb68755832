// pipeline/run_report.cpp: stage times in the order the stages ran, totals and peak memory added on
// writing, the figures kept, and an atomic write (no file when it fails).
#include "hexembed/pipeline/run_report.hpp"

#include "expect_error.hpp"
#include "hexembed/core/errors.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace hexembed {
namespace {

TEST(RunReport, RecordsEachStageOnceInOrder) {
  RunReport r;
  r.end();  // no stage open: nothing recorded
  EXPECT_TRUE(r.data()["stages"].empty());
  r.begin("import");
  r.begin("grid");
  r.end();
  r.end();
  r.begin("embed");
  r.end();
  const nlohmann::json& stages = r.data()["stages"];
  ASSERT_EQ(stages.size(), 3u);
  EXPECT_EQ(stages[0]["name"], "import");
  EXPECT_EQ(stages[1]["name"], "grid");
  EXPECT_EQ(stages[2]["name"], "embed");
  for (const auto& s : stages) {
    EXPECT_GE(s["seconds"].get<double>(), 0.0);
    EXPECT_GT(s["peak_memory_bytes"].get<std::uint64_t>(), 0u);
  }
}

TEST(RunReport, WriteEndsTheOpenStageAndAddsTheTotals) {
  const auto dir = test::temp_dir("run_report");
  RunReport r;
  r.data()["counts"]["hexes"] = 27;
  r.begin("mesh");
  r.begin("write");
  r.write(dir / "r.json");
  std::ifstream in(dir / "r.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["counts"]["hexes"], 27);
  ASSERT_EQ(j["stages"].size(), 2u);
  EXPECT_EQ(j["stages"][1]["name"], "write");
  double sum = 0;
  for (const auto& s : j["stages"]) sum += s["seconds"].get<double>();
  EXPECT_GE(j["total_seconds"].get<double>(), sum);
  EXPECT_GT(j["peak_memory_bytes"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(j, r.data()) << "what is written is the data";
}

TEST(RunReport, AFailedWriteIsAnIOErrorAndLeavesNoFile) {
  const auto dir = test::temp_dir("run_report_fail");
  RunReport r;
  test::expect_error<IOError>([&] { r.write(dir / "missing" / "r.json"); }, {"missing"});
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace hexembed
