#pragma once
/// @file refinement_templates.hpp
/// The conforming templates of node-marked 3-refinement (Schneiders 1996; Ito, Shih and Soni 2009),
/// as used by the adaptive base grid (adaptive_grid.hpp; docs/enrichment.md, "Templates").
///
/// A leaf of the 27-tree (refinement_tree.hpp) is a cube whose corners may be *marked* (corners of a
/// refined cell of the leaf's own level). An edge is split into thirds iff both its ends are marked;
/// only the split edges matter (a mark on no split edge changes nothing). Each face of the leaf then
/// shows one of four face patterns, fixed by that face's marks alone:
///   - no split edge: whole (one quad);
///   - one split edge: the 2D 1->4 transition (two interior points at half the face's height above
///     the edge's 1/3 and 2/3 points);
///   - two split edges meeting at a corner (3 marks): the 2D corner transition, 7 quads: the 1->4
///     transition of the *primary* edge (the one along the lower global axis, x before y before z),
///     whose end quad at the corner is split again by the 1->4 transition of the other edge
///     (docs/enrichment.md, "2D corner transition");
///   - four split edges (4 marks): 3x3.
/// Two leaves of one level sharing a face see the same marks, hence the same pattern on it: the union
/// of all templates is conforming. The leaf's template follows from its split edges:
///   - none: the leaf stays one hex (Regular);
///   - one: the EDGE template (5 hexes);
///   - the four edges of one face: the FACE template (13 hexes);
///   - two edges meeting at a corner: the CORNER template (9 hexes);
///   - any other set except all twelve: a COMPOSITE template (23 to 67 hexes): a core hex inside the
///     leaf and, between each face and the core, a cap (the Regular, EDGE, CORNER or FACE template
///     that the face's pattern asks for, mapped trilinearly onto the frustum between face and core);
///   - all twelve (all 8 corners marked) is invalid: the tree refines that leaf (convexification).
/// A leaf without split edges may instead take the PILLOW template (7 hexes: a core hex [1/4, 3/4]^3
/// and one hex between each face and the core), which keeps its faces whole and adds one edge at each
/// of its corners, to the core's corner (valence enrichment: docs/enrichment.md, "Valence enrichment").
///
/// Leaf-local numbering (used by the marks and the patterns):
///   corner b = dx + 2 dy + 4 dz (dx, dy, dz in {0, 1}); bit b of a mark byte;
///   edge   4 a + sb + 2 sd: along axis a, at side sb of axis (a+1)%3 and side sd of axis (a+2)%3;
///   face   2 a + s: normal to axis a, at side s (0 = minimum, 1 = maximum).
/// Template nodes are integers in [0, kTemplateUnits] per axis (fractions of the leaf edge): the
/// thirds, halves and quarters of the EDGE and FACE templates and the finer fractions of the CORNER
/// and COMPOSITE templates are all multiples of 1 / kTemplateUnits.

#include <array>
#include <cstdint>
#include <optional>
#include <span>

namespace hexembed {

/// Template coordinates are integers in [0, kTemplateUnits] per axis. 1152 = 2^7 * 3^2 holds the
/// twelfths of the EDGE and FACE templates, the 24ths of the CORNER template and the points the
/// COMPOSITE templates get by mapping those onto frustums (their cores lie on twelfths).
inline constexpr int kTemplateUnits = 1152;

/// A point of a template in leaf-local units of 1 / kTemplateUnits (x, y, z).
using TemplatePoint = std::array<std::int16_t, 3>;

/// The templates. Regular: the leaf itself; Edge: 1 -> 5; Face: 1 -> 13; Corner: 1 -> 9 (two split
/// edges meeting at a corner); Composite: a core hex and six caps (all other valid patterns);
/// Pillow: 1 -> 7, a leaf without split edges pillowed for valence (chosen by the tree, not by marks).
enum class TemplateKind : std::uint8_t { Regular = 0, Edge = 1, Face = 2, Corner = 3, Composite = 4, Pillow = 5 };

/// The template a leaf takes and where: `index` is the split local edge (0..11) for Edge, the split
/// local face (0..5) for Face, 3 c + a for Corner (the split edges meet at local corner c, on the
/// face through c normal to axis a), the marks that end a split edge (a byte) for Composite, -1 for
/// Regular and Pillow.
struct LeafPattern {
  TemplateKind kind = TemplateKind::Regular;
  std::int16_t index = -1;

  /// A dense code in [0, kNumLeafPatterns): 0 Regular, 1 + edge for Edge, 13 + face for Face,
  /// 19 + 3 c + a for Corner, then the Composite patterns in increasing order of their byte, then
  /// Pillow (kNumLeafPatterns - 1).
  [[nodiscard]] std::uint8_t code() const;
  [[nodiscard]] static LeafPattern from_code(std::uint8_t code);
  friend bool operator==(const LeafPattern&, const LeafPattern&) = default;
};

/// Sets of split edges templated by a Composite: every set that a mark byte can make, except none,
/// one edge, one face's four, two at a corner and all twelve.
inline constexpr int kNumCompositePatterns = 122;
/// Number of distinct leaf patterns (1 regular + 12 edge + 6 face + 24 corner + the composites +
/// the pillow).
inline constexpr int kNumLeafPatterns = 44 + kNumCompositePatterns;

/// Hexes the template of `pattern` makes: 1, 5, 13, 9, 23 to 67 for a Composite, 7 for Pillow.
int template_hex_count(LeafPattern pattern);

/// The pattern of a leaf with corner marks `marks` (bit b = corner b marked), or nothing when all
/// eight corners are marked (the leaf must be refined). Never throws.
std::optional<LeafPattern> classify_marks(std::uint8_t marks);

/// The two local corners of local edge `e` (0..11), the lower one first.
std::array<int, 2> local_edge_corners(int e);

/// The four local corners of local face `f` (0..5) in cyclic order.
std::array<int, 4> local_face_corners(int f);

/// One template: its distinct nodes (leaf-local units, sorted by z, then y, then x) and its hexes
/// as indices into `nodes`, each in the VTK/Gmsh hexahedron order with positive orientation.
struct LeafTemplate {
  std::span<const TemplatePoint> nodes;
  std::span<const std::array<std::uint8_t, 8>> hexes;
};

/// The template of `pattern`: the canonical EDGE template (split edge along x at y = z = 0), FACE
/// template (split face z = 0) or CORNER template (split edges along x and y at corner 0, primary
/// along x) mapped by a symmetry of the cube onto the pattern's place, the node order of each hex
/// restored to positive orientation where the symmetry is a reflection; a Composite built from those
/// (see the file comment). Static data, built on first use, valid for the whole program; never
/// throws.
const LeafTemplate& leaf_template(LeafPattern pattern);

}  // namespace hexembed
