#pragma once
/// @file refinement_templates.hpp
/// The conforming templates of node-marked 3-refinement (Schneiders 1996; Ito, Shih and Soni 2009),
/// as used by the adaptive base grid (adaptive_grid.hpp; docs/enrichment.md, "Templates").
///
/// A leaf of the 27-tree (refinement_tree.hpp) is a cube whose corners may be *marked* (corners of a
/// refined cell of the leaf's own level). Its pattern follows from the marks alone:
///   - an edge is split into thirds iff both its ends are marked;
///   - no split edge: the leaf stays one hex (Regular), whatever its isolated marks;
///   - exactly one split edge: the EDGE template (5 hexes);
///   - exactly the four edges of one face split (the marks are that face's corners): the FACE
///     template (13 hexes);
///   - anything else is invalid: the tree refines that leaf (convexification).
/// On the leaf's faces the templates show: a face whose 4 corners are marked is split 3x3; a face with
/// one split edge shows the 2D 1->4 transition (two interior points at half the face's height above the
/// edge's 1/3 and 2/3 points); every other face stays whole. Two leaves of one level sharing a face see
/// the same marks, hence the same pattern on it: the union of all templates is conforming.
///
/// Leaf-local numbering (used by the marks and the patterns):
///   corner b = dx + 2 dy + 4 dz (dx, dy, dz in {0, 1}); bit b of a mark byte;
///   edge   4 a + sb + 2 sd: along axis a, at side sb of axis (a+1)%3 and side sd of axis (a+2)%3;
///   face   2 a + s: normal to axis a, at side s (0 = minimum, 1 = maximum).
/// Template nodes are given in twelfths of the leaf edge (0..12 per axis), which makes the thirds of
/// the split edges and the halves and quarters of the transition points integers.

#include <array>
#include <cstdint>
#include <optional>
#include <span>

namespace hexembed {

/// Template coordinates are integers in [0, kTemplateUnits] per axis: twelfths of the leaf edge.
inline constexpr int kTemplateUnits = 12;

/// A point of a template in leaf-local twelfths (x, y, z).
using TemplatePoint = std::array<std::int8_t, 3>;

/// The three templates. Regular: the leaf itself; Edge: 1 -> 5; Face: 1 -> 13.
enum class TemplateKind : std::uint8_t { Regular = 0, Edge = 1, Face = 2 };

/// The template a leaf takes and where: `index` is the split local edge (0..11) for Edge, the split
/// local face (0..5) for Face, -1 for Regular.
struct LeafPattern {
  TemplateKind kind = TemplateKind::Regular;
  std::int8_t index = -1;

  /// A dense code in [0, kNumLeafPatterns): 0 Regular, 1 + edge for Edge, 13 + face for Face.
  [[nodiscard]] std::uint8_t code() const;
  [[nodiscard]] static LeafPattern from_code(std::uint8_t code);
  friend bool operator==(const LeafPattern&, const LeafPattern&) = default;
};

/// Number of distinct leaf patterns (1 regular + 12 edge + 6 face).
inline constexpr int kNumLeafPatterns = 19;

/// Hexes a template makes: 1, 5 or 13.
int template_hex_count(TemplateKind kind);

/// The pattern of a leaf with corner marks `marks` (bit b = corner b marked), or nothing when the
/// marks form no valid pattern (the leaf must be refined). Never throws.
std::optional<LeafPattern> classify_marks(std::uint8_t marks);

/// The two local corners of local edge `e` (0..11), the lower one first.
std::array<int, 2> local_edge_corners(int e);

/// The four local corners of local face `f` (0..5) in cyclic order.
std::array<int, 4> local_face_corners(int f);

/// One template: its distinct nodes (leaf-local twelfths, sorted by z, then y, then x) and its hexes
/// as indices into `nodes`, each in the VTK/Gmsh hexahedron order with positive orientation.
struct LeafTemplate {
  std::span<const TemplatePoint> nodes;
  std::span<const std::array<std::uint8_t, 8>> hexes;
};

/// The template of `pattern`: the canonical EDGE template (split edge along x at y = z = 0) or FACE
/// template (split face z = 0) mapped by a symmetry of the cube onto the pattern's edge or face, the
/// node order of each hex restored to positive orientation where the symmetry is a reflection.
/// Static data, valid for the whole program; never throws.
const LeafTemplate& leaf_template(LeafPattern pattern);

}  // namespace hexembed
