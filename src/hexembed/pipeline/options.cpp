#include "hexembed/pipeline/options.hpp"

#include "hexembed/core/errors.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <utility>

namespace hexembed {

namespace {

template <class E, std::size_t N>
using NameTable = std::array<std::pair<E, std::string_view>, N>;

constexpr NameTable<MeshMethod, 3> kMethods{{{MeshMethod::Embed, "embed"},
                                             {MeshMethod::InOutInside, "inout-inside"},
                                             {MeshMethod::InOutIntersect, "inout-intersect"}}};
constexpr NameTable<MeshStage, 2> kStages{{{MeshStage::Base, "base"}, {MeshStage::Final, "final"}}};
constexpr NameTable<PillowMode, 3> kPillows{
    {{PillowMode::Curves, "curves"}, {PillowMode::Surfaces, "surfaces"}, {PillowMode::None, "none"}}};

template <class E, std::size_t N>
std::string_view name_of(const NameTable<E, N>& table, E value) {
  for (const auto& [v, name] : table)
    if (v == value) return name;
  return "?";
}

/// The value named `name`; InvalidInput "`option` 'name': not one of a, b, c" otherwise.
template <class E, std::size_t N>
E value_of(const NameTable<E, N>& table, std::string_view name, std::string_view option) {
  std::string known;
  for (const auto& [v, n] : table) {
    if (n == name) return v;
    known += fmt::format("{}{}", known.empty() ? "" : ", ", n);
  }
  throw InvalidInput(fmt::format("{} '{}': not one of {}", option, name, known));
}

/// InvalidInput "`option` value: must be `what`" unless `ok`.
void require(bool ok, std::string_view option, double value, std::string_view what) {
  if (!ok) throw InvalidInput(fmt::format("{} {:g}: must be {}", option, value, what));
}

}  // namespace

std::string_view method_name(MeshMethod method) { return name_of(kMethods, method); }
std::string_view stage_name(MeshStage stage) { return name_of(kStages, stage); }
std::string_view pillow_name(PillowMode pillow) { return name_of(kPillows, pillow); }

MeshMethod parse_method(std::string_view name) { return value_of(kMethods, name, "--method"); }
MeshStage parse_stage(std::string_view name) { return value_of(kStages, name, "--stage"); }
PillowMode parse_pillow(std::string_view name) { return value_of(kPillows, name, "--pillow"); }

void validate_mesh_options(const MeshOptions& o) {
  const auto non_negative = [](double x) { return std::isfinite(x) && x >= 0; };
  require(non_negative(o.cell_size), "--cell-size", o.cell_size, "a positive number (0: not set)");
  require(o.cells >= 0, "--cells", static_cast<double>(o.cells), "at least 1 (0: not set)");
  if (o.cell_size > 0 && o.cells > 0)
    throw InvalidInput(fmt::format("--cell-size {:g} and --cells {}: give one of them", o.cell_size, o.cells));
  require(o.min_quality >= -1 && o.min_quality <= 1, "--min-quality", o.min_quality, "in [-1, 1]");
  require(o.max_iterations >= 0, "--max-iterations", o.max_iterations, "at least 0");
  require(o.placement >= -1 && o.placement <= 3, "--placement", o.placement, "0 to 3 (-1: each in turn)");
  require(o.feature_angle_deg >= 0 && o.feature_angle_deg <= 180, "--feature-angle", o.feature_angle_deg,
          "in [0, 180] degrees");
  require(non_negative(o.deflection), "--deflection", o.deflection, "a positive number (0: a tenth of a cell)");
  require(o.cell_budget >= 1, "--cell-budget", static_cast<double>(o.cell_budget), "at least 1");
  require(non_negative(o.min_cell_size), "--min-cell-size", o.min_cell_size, "a positive number (0: not set)");
  require(non_negative(o.max_cell_size), "--max-cell-size", o.max_cell_size, "a positive number (0: not set)");
  if (o.min_cell_size > 0 && o.max_cell_size > 0 && o.min_cell_size > o.max_cell_size)
    throw InvalidInput(
        fmt::format("--min-cell-size {:g} is larger than --max-cell-size {:g}", o.min_cell_size, o.max_cell_size));
  require(o.hex_budget >= 1, "--hex-budget", static_cast<double>(o.hex_budget), "at least 1");
  require(o.max_refinement_levels >= 0 && o.max_refinement_levels <= 12, "--max-refinement-levels",
          o.max_refinement_levels, "0 to 12");
  require(o.refinement_rounds >= 0, "--refinement-rounds", o.refinement_rounds, "at least 0");
}

ImportOptions import_options(const MeshOptions& options, ProgressFn progress) {
  ImportOptions io;
  io.cell_size = options.cell_size;
  io.cells = options.cells;
  io.deflection = options.deflection;
  io.feature_angle_deg = options.feature_angle_deg;
  io.overlaps = options.overlaps;
  io.overlap_priority = options.overlap_priority;
  io.progress = std::move(progress);
  return io;
}

ProgressFn run_hook(const MeshOptions& options) {
  if (!options.progress && !options.cancel) return {};
  return [progress = options.progress, cancel = options.cancel](std::string_view stage, double fraction) {
    if (cancel && cancel()) return false;
    return !progress || progress(stage, fraction);
  };
}

void check_cancel(const MeshOptions& options) {
  if (options.cancel && options.cancel()) throw Cancelled();
}

}  // namespace hexembed
