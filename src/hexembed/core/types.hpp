#pragma once
/// @file types.hpp
/// Basic ids and vectors shared by every hexembed module.
///
/// Ids are dense integers per kind; `kNone` marks "no entity". Grid ids (nodes, edges, faces,
/// cells of a Cartesian grid) may exceed 2^31 and use `GridIndex`.

#include <Eigen/Core>

#include <array>
#include <cstdint>

namespace hexembed {

/// Dense id of a B-Rep or mesh entity (vertex, curve, surface, volume, mesh node, element).
using Index = std::int32_t;
/// Id of a Cartesian grid entity (node, edge, face, cell); 64-bit since grids may exceed 2^31 entities.
using GridIndex = std::int64_t;
/// "No entity" sentinel for `Index` and `GridIndex`.
inline constexpr Index kNone = -1;
inline constexpr GridIndex kNoGrid = -1;

/// A point or vector in model units (or in grid space, where a function says so).
using Vec3 = Eigen::Vector3d;
/// An integer lattice coordinate (i, j, k) in grid cells.
using Int3 = std::array<std::int64_t, 3>;

/// Key of the undirected edge {a, b} between two non-negative ids (points, mesh nodes): the smaller
/// id in the high 32 bits, the larger in the low ones; the same for (a, b) and (b, a).
inline std::uint64_t edge_key(Index a, Index b) {
  const auto lo = static_cast<std::uint64_t>(static_cast<std::uint32_t>(a < b ? a : b));
  const auto hi = static_cast<std::uint64_t>(static_cast<std::uint32_t>(a < b ? b : a));
  return (lo << 32) | hi;
}
/// The smaller and the larger id of an `edge_key`.
inline Index edge_key_lo(std::uint64_t k) { return static_cast<Index>(k >> 32); }
inline Index edge_key_hi(std::uint64_t k) { return static_cast<Index>(k & 0xffffffffu); }

/// Dimension of a B-Rep entity: 0 vertex, 1 curve, 2 surface, 3 volume.
enum class Dim : std::int8_t { Vertex = 0, Curve = 1, Surface = 2, Volume = 3, None = -1 };

/// Reference to one B-Rep entity: its dimension and its id within that dimension.
struct EntityRef {
  Dim dim = Dim::None;
  Index id = kNone;

  /// True when the reference names an entity.
  [[nodiscard]] bool valid() const { return dim != Dim::None && id != kNone; }
  friend bool operator==(const EntityRef&, const EntityRef&) = default;
};

/// Human-readable kind name: "vertex", "curve", "surface", "volume" (or "none").
const char* dim_name(Dim d);

}  // namespace hexembed
