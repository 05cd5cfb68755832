// Corpus tier of the size field (brep/size_field.hpp) on real parts from ../shared/models: the same
// sources for one thread and many, every curve asking for at most half its length, the field at
// least as fine as the uniform rule's measurements (curve lengths, walls and gaps of
// `measure_brep`), and every source's box round its feature. Skips when the corpus is absent. The
// table of figures over every model is bench/bench_size_field.
#include "hexembed/brep/finalize.hpp"
#include "hexembed/brep/measure.hpp"
#include "hexembed/brep/query.hpp"
#include "hexembed/brep/size_field.hpp"
#include "hexembed/cad/import.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace hexembed {
namespace {

/// Real parts of each kind: a machined CAD part with holes and fillets, a cast housing, a triangle
/// mesh, and two of the paper's models.
const std::vector<std::string> kModels = {"visible/nist_ftc_06_asme1_rd.stp", "visible/gmsh_918_pump_carter_sup.stp",
                                          "visible/cino_3holes.obj", "paper/plate_holes.step", "paper/cylinder.step"};

TEST(CorpusSizeField, RealPartsGiveConsistentDeterministicFields) {
  if (test::shared_model(kModels.front()).empty()) GTEST_SKIP() << "../shared/models is absent: corpus tier skipped";
  for (const std::string& name : kModels) {
    const auto file = test::shared_model(name);
    ASSERT_FALSE(file.empty()) << name;
    const BRep brep = import_model(file);
    const BRepQuery query(brep);
    const SizeField field = measure_size_field(brep, query);
    ASSERT_FALSE(field.sources.empty()) << name;
    SizeField one;
    {
      tbb::global_control only(tbb::global_control::max_allowed_parallelism, 1);
      one = measure_size_field(brep, query);
    }
    EXPECT_TRUE(field == one) << name << ": the field depends on the thread count";

    // Every curve asks for at most half its length where it is.
    std::vector<double> at_curve(static_cast<std::size_t>(brep.num_curves()), std::numeric_limits<double>::infinity());
    for (const SizeSource& s : field.sources)
      if (s.feature.a.dim == Dim::Curve)
        at_curve[static_cast<std::size_t>(s.feature.a.id)] =
            std::min(at_curve[static_cast<std::size_t>(s.feature.a.id)], s.size);
    for (CurveId c = 0; c < brep.num_curves(); ++c)
      EXPECT_LE(at_curve[static_cast<std::size_t>(c)], 0.5 * curve_length(brep, c) * (1 + 1e-12))
          << name << " curve " << c;

    // At least as fine as the uniform rule's own measurements of lengths, walls and gaps.
    const BRepStats stats = measure_brep(brep, query);
    for (const FeatureSize& f : stats.features)
      if (f.kind != "narrow surface")
        EXPECT_LE(field.sources.front().size, 0.5 * f.size * (1 + 1e-12)) << name << " " << f.kind;

    // Each source: the size of its feature, a box holding the place it was measured, within the
    // model's box grown by the margin.
    for (const SizeSource& s : field.sources) {
      EXPECT_NEAR(s.size, 0.5 * s.feature.size, 1e-12 * s.feature.size) << name;
      EXPECT_TRUE((s.feature.where.array() >= s.box.lo.array() - 1e-9 * s.size).all() &&
                  (s.feature.where.array() <= s.box.hi.array() + 1e-9 * s.size).all())
          << name << " " << s.feature.kind;
      EXPECT_TRUE((s.box.lo.array() >= field.box.lo.array() - s.size * (1 + 1e-9)).all() &&
                  (s.box.hi.array() <= field.box.hi.array() + s.size * (1 + 1e-9)).all())
          << name << " " << s.feature.kind;
    }
    const SizeFieldSummary sum = summarize(field, 1);
    std::printf("%-40s %6zu sources, smallest %.4g (%s), largest %.4g, uniform grid at the smallest %.3g cells\n",
                name.c_str(), sum.sources, sum.smallest, sum.smallest_sources.front().feature.kind.c_str(), sum.largest,
                sum.uniform_cells);
  }
}

}  // namespace
}  // namespace hexembed
