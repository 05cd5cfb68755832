#include "hexembed/embed/embedding.hpp"

#include "hexembed/core/memory.hpp"

#include <algorithm>

namespace hexembed {

Embedding::Embedding(const BaseGrid& grid) : grid_(grid) {
  const GridIndex n = grid.num_cells();
  require_memory(static_cast<std::uint64_t>(n) * sizeof(VolumeId), "the grid's per-cell ownership array");
  cell_owner_.assign(static_cast<std::size_t>(n), kNone);
}

void EmbedReport::fail(const BaseGrid& grid, EntityRef entity, std::string kind, const Vec3& where_grid,
                       std::string reason) {
  EntityDiagnostic d;
  d.entity = entity;
  d.kind = std::move(kind);
  d.where = grid.transform().to_model(where_grid);
  d.reason = std::move(reason);
  d.suggested_cell_size = 0.5 * grid.cell_size(grid.containing_cell(where_grid));
  failures.push_back(std::move(d));
}

GridIndex Embedding::count_owned_cells() const {
  return static_cast<GridIndex>(std::count_if(cell_owner_.begin(), cell_owner_.end(), [](VolumeId v) { return v >= 0; }));
}

std::vector<std::pair<GridIndex, Index>> Embedding::sorted(const Map& m) {
  std::vector<std::pair<GridIndex, Index>> out(m.begin(), m.end());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace hexembed
