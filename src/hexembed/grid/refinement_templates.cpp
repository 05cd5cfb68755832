#include "hexembed/grid/refinement_templates.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace hexembed {

namespace {

/// A hex of a canonical table: 8 points in fractions 1/den of the leaf edge (den given per table).
using SmallHex = std::array<std::array<std::int8_t, 3>, 8>;
/// A hex in template units (1 / kTemplateUnits of the leaf edge).
using Hex = std::array<TemplatePoint, 8>;

// The canonical EDGE template: split edge along x at y = z = 0 (local edge 0). With a1, a2 the edge's
// third points, p1, p2 the transition points on face y = 0 and q1, q2 those on face z = 0 (half height
// above a1, a2), r1, r2 the interior points: H1 under the edge, H2/H3 at its ends, H4 against y = 1,
// H5 against z = 1. Twelfths; VTK order, positive orientation.
constexpr std::array<SmallHex, 5> kCanonicalEdge = {{
    {{{4, 0, 0}, {8, 0, 0}, {8, 6, 0}, {4, 6, 0}, {4, 0, 6}, {8, 0, 6}, {8, 6, 6}, {4, 6, 6}}},          // H1
    {{{0, 0, 0}, {4, 0, 0}, {4, 6, 0}, {0, 12, 0}, {0, 0, 12}, {4, 0, 6}, {4, 6, 6}, {0, 12, 12}}},      // H2
    {{{8, 0, 0}, {12, 0, 0}, {12, 12, 0}, {8, 6, 0}, {8, 0, 6}, {12, 0, 12}, {12, 12, 12}, {8, 6, 6}}},  // H3
    {{{4, 6, 0}, {8, 6, 0}, {12, 12, 0}, {0, 12, 0}, {4, 6, 6}, {8, 6, 6}, {12, 12, 12}, {0, 12, 12}}},  // H4
    {{{4, 6, 6}, {8, 6, 6}, {12, 12, 12}, {0, 12, 12}, {4, 0, 6}, {8, 0, 6}, {12, 0, 12}, {0, 0, 12}}},  // H5
}};

// The canonical FACE template: split face z = 0 (local face 4). Two sweeps of the 2D 1->4 transition:
// in x (x-z section, extruded along y) it gives three lower hexes over x in [0,1/3], [1/3,2/3],
// [2/3,1] and the top hex over z = 1/2 .. 1; each lower hex is then split by the same transition in its
// own y-z section (interior points at half its local height above y = 1/3, 2/3), extruded along x.
// Rows: the left lower hex's four, the middle's four, the right's four, then the top hex.
constexpr std::array<SmallHex, 13> kCanonicalFace = {{
    {{{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 0}, {0, 0, 12}, {4, 0, 6}, {4, 4, 3}, {0, 4, 6}}},
    {{{0, 4, 0}, {4, 4, 0}, {4, 8, 0}, {0, 8, 0}, {0, 4, 6}, {4, 4, 3}, {4, 8, 3}, {0, 8, 6}}},
    {{{0, 8, 0}, {4, 8, 0}, {4, 12, 0}, {0, 12, 0}, {0, 8, 6}, {4, 8, 3}, {4, 12, 6}, {0, 12, 12}}},
    {{{0, 4, 6}, {4, 4, 3}, {4, 8, 3}, {0, 8, 6}, {0, 0, 12}, {4, 0, 6}, {4, 12, 6}, {0, 12, 12}}},
    {{{4, 0, 0}, {8, 0, 0}, {8, 4, 0}, {4, 4, 0}, {4, 0, 6}, {8, 0, 6}, {8, 4, 3}, {4, 4, 3}}},
    {{{4, 4, 0}, {8, 4, 0}, {8, 8, 0}, {4, 8, 0}, {4, 4, 3}, {8, 4, 3}, {8, 8, 3}, {4, 8, 3}}},
    {{{4, 8, 0}, {8, 8, 0}, {8, 12, 0}, {4, 12, 0}, {4, 8, 3}, {8, 8, 3}, {8, 12, 6}, {4, 12, 6}}},
    {{{4, 4, 3}, {8, 4, 3}, {8, 8, 3}, {4, 8, 3}, {4, 0, 6}, {8, 0, 6}, {8, 12, 6}, {4, 12, 6}}},
    {{{8, 0, 0}, {12, 0, 0}, {12, 4, 0}, {8, 4, 0}, {8, 0, 6}, {12, 0, 12}, {12, 4, 6}, {8, 4, 3}}},
    {{{8, 4, 0}, {12, 4, 0}, {12, 8, 0}, {8, 8, 0}, {8, 4, 3}, {12, 4, 6}, {12, 8, 6}, {8, 8, 3}}},
    {{{8, 8, 0}, {12, 8, 0}, {12, 12, 0}, {8, 12, 0}, {8, 8, 3}, {12, 8, 6}, {12, 12, 12}, {8, 12, 6}}},
    {{{8, 4, 3}, {12, 4, 6}, {12, 8, 6}, {8, 8, 3}, {8, 0, 6}, {12, 0, 12}, {12, 12, 12}, {8, 12, 6}}},
    {{{4, 0, 6}, {8, 0, 6}, {8, 12, 6}, {4, 12, 6}, {0, 0, 12}, {12, 0, 12}, {12, 12, 12}, {0, 12, 12}}},
}};

// The canonical CORNER template: split edges along x (local edge 0, the primary one) and y (local
// edge 4) meeting at corner 0; face z = 0 shows the 2D corner transition, y = 0 and x = 0 the 1->4
// transition, the other three faces stay whole. Built as the EDGE template of the x edge whose hex
// at x = 0 (the one holding the y edge and the whole face x = 0) is replaced by the EDGE template of
// the y edge mapped trilinearly into it: rows 2-6 (the mapped template: under the y edge, at its two
// ends, against the hex's far faces), the others as in kCanonicalEdge. 24ths; VTK order, positive
// orientation. The interior points of the corner transition on z = 0 are (1/6, 1/4) and (1/6, 1/2),
// half way between the y edge and the opposite side of the quad it splits.
constexpr std::array<SmallHex, 9> kCanonicalCorner = {{
    {{{8, 0, 0}, {16, 0, 0}, {16, 12, 0}, {8, 12, 0}, {8, 0, 12}, {16, 0, 12}, {16, 12, 12}, {8, 12, 12}}},
    {{{0, 8, 12}, {0, 16, 12}, {4, 12, 9}, {4, 6, 9}, {0, 8, 0}, {0, 16, 0}, {4, 12, 0}, {4, 6, 0}}},
    {{{0, 0, 24}, {0, 8, 12}, {4, 6, 9}, {8, 0, 12}, {0, 0, 0}, {0, 8, 0}, {4, 6, 0}, {8, 0, 0}}},
    {{{0, 16, 12}, {0, 24, 24}, {8, 12, 12}, {4, 12, 9}, {0, 16, 0}, {0, 24, 0}, {8, 12, 0}, {4, 12, 0}}},
    {{{4, 6, 9}, {4, 12, 9}, {8, 12, 12}, {8, 0, 12}, {4, 6, 0}, {4, 12, 0}, {8, 12, 0}, {8, 0, 0}}},
    {{{0, 8, 12}, {0, 16, 12}, {0, 24, 24}, {0, 0, 24}, {4, 6, 9}, {4, 12, 9}, {8, 12, 12}, {8, 0, 12}}},
    {{{16, 0, 0}, {24, 0, 0}, {24, 24, 0}, {16, 12, 0}, {16, 0, 12}, {24, 0, 24}, {24, 24, 24}, {16, 12, 12}}},
    {{{8, 12, 0}, {16, 12, 0}, {24, 24, 0}, {0, 24, 0}, {8, 12, 12}, {16, 12, 12}, {24, 24, 24}, {0, 24, 24}}},
    {{{8, 12, 12}, {16, 12, 12}, {24, 24, 24}, {0, 24, 24}, {8, 0, 12}, {16, 0, 12}, {24, 0, 24}, {0, 0, 24}}},
}};

constexpr SmallHex kUnitCube = {
    {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};

/// The core hex of the COMPOSITE templates, per representative of the split-edge sets under the 8
/// mirror symmetries that keep the axes (the ones that keep the primary-edge rule of the corner
/// transition): the marks that end a split edge, then the core box [lo, hi] per axis in twelfths
/// (x lo, x hi, y lo, y hi, z lo, z hi). Chosen by a local search over twelfths that maximises the
/// template's minimum scaled Jacobian (docs/enrichment.md, "COMPOSITE templates").
struct CoreBox {
  std::uint8_t marks;
  std::array<std::int8_t, 6> box;
};
constexpr std::array<CoreBox, 21> kCompositeCores = {{
    {0b00010111, {4, 10, 4, 10, 4, 10}},  // 31 hexes, min scaled Jacobian 0.3254
    {0b00011011, {4, 8, 4, 9, 4, 9}},     // 31 hexes, min scaled Jacobian 0.2919
    {0b00011101, {4, 10, 3, 8, 4, 9}},    // 31 hexes, min scaled Jacobian 0.3090
    {0b00011111, {3, 9, 4, 8, 4, 10}},    // 43 hexes, min scaled Jacobian 0.2449
    {0b00110101, {4, 10, 4, 9, 3, 8}},    // 31 hexes, min scaled Jacobian 0.3090
    {0b00110111, {3, 9, 4, 8, 4, 8}},     // 43 hexes, min scaled Jacobian 0.2449
    {0b00111100, {3, 9, 4, 8, 4, 8}},     // 23 hexes, min scaled Jacobian 0.3465
    {0b00111101, {4, 9, 4, 9, 4, 9}},     // 39 hexes, min scaled Jacobian 0.2854
    {0b00111111, {3, 9, 4, 8, 4, 8}},     // 55 hexes, min scaled Jacobian 0.2449
    {0b01010111, {5, 8, 3, 9, 3, 9}},     // 43 hexes, min scaled Jacobian 0.2516
    {0b01011010, {4, 8, 3, 9, 4, 8}},     // 23 hexes, min scaled Jacobian 0.3465
    {0b01011011, {4, 9, 4, 9, 4, 9}},     // 39 hexes, min scaled Jacobian 0.2854
    {0b01011111, {3, 9, 3, 9, 5, 8}},     // 55 hexes, min scaled Jacobian 0.2127
    {0b01100110, {4, 8, 4, 8, 3, 9}},     // 23 hexes, min scaled Jacobian 0.3465
    {0b01100111, {4, 9, 4, 9, 4, 9}},     // 39 hexes, min scaled Jacobian 0.2854
    {0b01101111, {3, 9, 4, 8, 4, 9}},     // 51 hexes, min scaled Jacobian 0.2449
    {0b01110111, {4, 9, 4, 9, 5, 8}},     // 55 hexes, min scaled Jacobian 0.2143
    {0b01111011, {3, 9, 4, 9, 4, 8}},     // 51 hexes, min scaled Jacobian 0.2449
    {0b01111101, {5, 9, 3, 9, 3, 9}},     // 51 hexes, min scaled Jacobian 0.2516
    {0b01111110, {3, 8, 3, 8, 3, 8}},     // 55 hexes, min scaled Jacobian 0.2742
    {0b01111111, {3, 9, 3, 9, 5, 8}},     // 67 hexes, min scaled Jacobian 0.2127
}};

constexpr std::int64_t kU = kTemplateUnits;

/// VTK corner i of the reference hex as bits dx + 2 dy + 4 dz (local corner numbering).
constexpr std::array<int, 8> kVtkCorner = {0, 1, 3, 2, 4, 5, 7, 6};

/// A symmetry of the cube: canonical axis j goes to local axis perm[j], mirrored when flip[j].
struct Symmetry {
  std::array<int, 3> perm{0, 1, 2};
  std::array<bool, 3> flip{false, false, false};

  [[nodiscard]] TemplatePoint apply(const TemplatePoint& c) const {
    TemplatePoint out{};
    for (int j = 0; j < 3; ++j) out[perm[j]] = static_cast<std::int16_t>(flip[j] ? kU - c[j] : c[j]);
    return out;
  }
  /// The local corner that canonical corner b goes to.
  [[nodiscard]] int corner(int b) const {
    int out = 0;
    for (int j = 0; j < 3; ++j) out |= ((b >> j & 1) != static_cast<int>(flip[j])) << perm[j];
    return out;
  }
  /// True when the map reverses orientation: an odd permutation or an odd number of flips, not both.
  [[nodiscard]] bool reflects() const {
    const int inversions = (perm[0] > perm[1]) + (perm[0] > perm[2]) + (perm[1] > perm[2]);
    return (inversions % 2 == 1) != ((flip[0] != flip[1]) != flip[2]);
  }
};

std::vector<Symmetry> all_symmetries() {
  std::vector<Symmetry> out;
  std::array<int, 3> p{0, 1, 2};
  do {
    for (int f = 0; f < 8; ++f) out.push_back({p, {(f & 4) != 0, (f & 2) != 0, (f & 1) != 0}});
  } while (std::next_permutation(p.begin(), p.end()));
  return out;
}

/// The symmetry taking canonical edge 0 (x axis at y = z = 0) onto local edge e = 4 a + sb + 2 sd.
Symmetry edge_symmetry(int e) {
  const int a = e / 4, sb = e % 2, sd = (e / 2) % 2;
  return {{a, (a + 1) % 3, (a + 2) % 3}, {false, sb == 1, sd == 1}};
}

/// The symmetry taking canonical face 4 (z = 0) onto local face f = 2 a + s.
Symmetry face_symmetry(int f) {
  const int a = f / 2, s = f % 2;
  return {{(a + 1) % 3, (a + 2) % 3, a}, {false, false, s == 1}};
}

/// The corners of local face f as a mark byte.
std::uint8_t face_mask(int f) {
  std::uint8_t m = 0;
  for (int c : local_face_corners(f)) m = static_cast<std::uint8_t>(m | (1u << c));
  return m;
}

/// The split edges of a mark byte (bit e = local edge e).
std::uint16_t split_edges(std::uint8_t marks) {
  std::uint16_t out = 0;
  for (int e = 0; e < 12; ++e) {
    const auto c = local_edge_corners(e);
    if ((marks >> c[0] & 1) && (marks >> c[1] & 1)) out = static_cast<std::uint16_t>(out | (1u << e));
  }
  return out;
}

/// The marks that end a split edge: the only marks a template depends on.
std::uint8_t split_ends(std::uint8_t marks) {
  std::uint8_t out = 0;
  const std::uint16_t split = split_edges(marks);
  for (int e = 0; e < 12; ++e)
    if (split >> e & 1)
      for (int c : local_edge_corners(e)) out = static_cast<std::uint8_t>(out | (1u << c));
  return out;
}

/// The split edges of a mark byte that lie on local face f.
std::vector<int> face_split_edges(std::uint8_t marks, int f) {
  std::vector<int> out;
  const std::uint8_t fm = face_mask(f);
  const std::uint16_t split = split_edges(marks);
  for (int e = 0; e < 12; ++e) {
    const auto c = local_edge_corners(e);
    if ((split >> e & 1) && (fm >> c[0] & 1) && (fm >> c[1] & 1)) out.push_back(e);
  }
  return out;
}

/// The place of the CORNER template whose split edges meet at local corner c on the face through c
/// normal to axis a: canonical corner 0 goes to c, canonical z to axis a, canonical x to the primary
/// axis (the lower of the other two), canonical y to the remaining one.
Symmetry corner_symmetry(int c, int a) {
  const int b = a == 0 ? 1 : 0, d = 3 - a - b;
  return {{b, d, a}, {(c >> b & 1) != 0, (c >> d & 1) != 0, (c >> a & 1) != 0}};
}

/// Exact trilinear map of point u (template units of the reference cube) into hex x (VTK order).
TemplatePoint trilinear(const Hex& x, const TemplatePoint& u) {
  std::array<std::int64_t, 3> acc{};
  for (int i = 0; i < 8; ++i) {
    const int b = kVtkCorner[i];
    std::int64_t w = 1;
    for (int a = 0; a < 3; ++a) w *= (b >> a & 1) ? u[a] : kU - u[a];
    for (int a = 0; a < 3; ++a) acc[a] += w * x[i][a];
  }
  TemplatePoint out{};
  for (int a = 0; a < 3; ++a) {
    if (acc[a] % (kU * kU * kU) != 0)
      throw std::logic_error("refinement templates: a mapped template node is off the template lattice");
    out[a] = static_cast<std::int16_t>(acc[a] / (kU * kU * kU));
  }
  return out;
}

/// Twice the triple product of the principal axes (positive for a positively oriented hex).
std::int64_t orientation(const Hex& h) {
  std::array<std::array<std::int64_t, 3>, 3> ax{};
  for (int a = 0; a < 3; ++a) {
    ax[0][a] = h[1][a] - h[0][a] + h[2][a] - h[3][a] + h[5][a] - h[4][a] + h[6][a] - h[7][a];
    ax[1][a] = h[3][a] - h[0][a] + h[2][a] - h[1][a] + h[7][a] - h[4][a] + h[6][a] - h[5][a];
    ax[2][a] = h[4][a] - h[0][a] + h[5][a] - h[1][a] + h[6][a] - h[2][a] + h[7][a] - h[3][a];
  }
  return ax[0][0] * (ax[1][1] * ax[2][2] - ax[1][2] * ax[2][1]) -
         ax[0][1] * (ax[1][0] * ax[2][2] - ax[1][2] * ax[2][0]) +
         ax[0][2] * (ax[1][0] * ax[2][1] - ax[1][1] * ax[2][0]);
}

/// A canonical table in template units.
std::vector<Hex> scaled(std::span<const SmallHex> table, int den) {
  std::vector<Hex> out;
  for (const SmallHex& h : table) {
    Hex x{};
    for (int i = 0; i < 8; ++i)
      for (int a = 0; a < 3; ++a) x[i][a] = static_cast<std::int16_t>(h[i][a] * (kU / den));
    out.push_back(x);
  }
  return out;
}

/// `hexes` mapped by `s`, the bottom and top faces of each hex swapped when `s` reflects (which
/// restores positive orientation).
std::vector<Hex> mapped(const std::vector<Hex>& hexes, const Symmetry& s) {
  std::vector<Hex> out;
  for (const Hex& h : hexes) {
    Hex m{};
    for (int i = 0; i < 8; ++i) m[i] = s.apply(h[s.reflects() ? (i + 4) % 8 : i]);
    out.push_back(m);
  }
  return out;
}

struct Tables {
  std::array<std::vector<TemplatePoint>, kNumLeafPatterns> nodes;
  std::array<std::vector<std::array<std::uint8_t, 8>>, kNumLeafPatterns> hexes;
  std::array<LeafTemplate, kNumLeafPatterns> templates;
  std::array<std::optional<LeafPattern>, 256> classes;
  std::array<std::uint8_t, kNumCompositePatterns> composite_marks{};  ///< by composite ordinal
  std::array<std::int16_t, 256> composite_ordinal{};                  ///< by split ends, -1: none
};

bool zyx_less(const TemplatePoint& p, const TemplatePoint& q) {
  return std::tie(p[2], p[1], p[0]) < std::tie(q[2], q[1], q[0]);
}

/// Stores `hexes` as the template of `code`: distinct nodes sorted by (z, y, x), hexes as indices.
void fill(Tables& t, int code, const std::vector<Hex>& hexes) {
  std::vector<TemplatePoint>& nodes = t.nodes[code];
  for (const Hex& h : hexes) {
    if (orientation(h) <= 0) throw std::logic_error("refinement templates: a hex is not positively oriented");
    nodes.insert(nodes.end(), h.begin(), h.end());
  }
  std::sort(nodes.begin(), nodes.end(), zyx_less);
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  if (nodes.size() > 256) throw std::logic_error("refinement templates: more than 256 nodes in a template");
  for (const Hex& h : hexes) {
    std::array<std::uint8_t, 8> ids{};
    for (int i = 0; i < 8; ++i)
      ids[i] = static_cast<std::uint8_t>(std::lower_bound(nodes.begin(), nodes.end(), h[i], zyx_less) - nodes.begin());
    t.hexes[code].push_back(ids);
  }
  t.templates[code] = {t.nodes[code], t.hexes[code]};
}

/// The core box of the composite for split ends `ends`, in template units ({lo, hi} per axis): the
/// table's box of its representative under the axis-keeping mirrors, mirrored onto `ends`.
std::array<std::array<std::int64_t, 2>, 3> core_box(std::uint8_t ends) {
  for (int f = 0; f < 8; ++f) {
    const Symmetry s{{0, 1, 2}, {(f & 1) != 0, (f & 2) != 0, (f & 4) != 0}};
    for (const CoreBox& c : kCompositeCores) {
      std::uint8_t image = 0;
      for (int b = 0; b < 8; ++b)
        if (c.marks >> b & 1) image = static_cast<std::uint8_t>(image | (1u << s.corner(b)));
      if (image != ends) continue;
      std::array<std::array<std::int64_t, 2>, 3> box{};
      for (int a = 0; a < 3; ++a) {
        const std::size_t i = 2 * static_cast<std::size_t>(a);
        const std::int64_t lo = c.box[i] * (kU / 12), hi = c.box[i + 1] * (kU / 12);
        box[a] = s.flip[a] ? std::array<std::int64_t, 2>{kU - hi, kU - lo} : std::array<std::int64_t, 2>{lo, hi};
      }
      return box;
    }
  }
  throw std::logic_error("refinement templates: a composite pattern has no core box");
}

/// The cap of local face f for split ends `ends`: the template its face pattern asks for (Regular,
/// EDGE, CORNER or FACE), placed so that its canonical face z = 0 is face f, mapped onto the frustum
/// between face f and the core box.
std::vector<Hex> cap(std::uint8_t ends, int f, const std::array<std::array<std::int64_t, 2>, 3>& core,
                     const std::array<std::vector<Hex>, 4>& canonical) {
  const int a = f / 2, s = f % 2;
  const std::vector<int> split = face_split_edges(ends, f);
  // The canonical template and the predicate its placement must satisfy.
  int which = 0;  // 0 whole, 1 edge, 2 corner, 3 face
  int corner = -1, primary = -1;
  if (split.size() == 1) which = 1;
  if (split.size() == 2) {
    which = 2;
    const auto c0 = local_edge_corners(split[0]), c1 = local_edge_corners(split[1]);
    corner = (c0[0] == c1[0] || c0[0] == c1[1]) ? c0[0] : c0[1];
    primary = std::min(split[0] / 4, split[1] / 4);
  }
  if (split.size() == 4) which = 3;
  Symmetry place;
  bool found = false;
  for (const Symmetry& sym : all_symmetries()) {
    if (sym.perm[2] != a || sym.flip[2] != (s == 1)) continue;  // canonical z = 0 onto face f
    if (which == 1) {
      const auto c = local_edge_corners(split[0]);
      const int p = sym.corner(0), q = sym.corner(1);
      if (!((p == c[0] && q == c[1]) || (p == c[1] && q == c[0]))) continue;
    }
    if (which == 2 && (sym.corner(0) != corner || sym.perm[0] != primary)) continue;
    place = sym;
    found = true;
    break;
  }
  if (!found) throw std::logic_error("refinement templates: no placement for a cap");
  // The frustum: the corners of face f stay, the others go to the core's corners on f's side.
  Hex frustum{};
  for (int i = 0; i < 8; ++i) {
    const int b = kVtkCorner[i];
    for (int k = 0; k < 3; ++k) {
      const int bit = b >> k & 1;
      frustum[i][k] = static_cast<std::int16_t>((b >> a & 1) == s ? bit * kU : core[k][k == a ? s : bit]);
    }
  }
  std::vector<Hex> out;
  for (const Hex& h : mapped(canonical[which], place)) {
    Hex m{};
    for (int i = 0; i < 8; ++i) m[i] = trilinear(frustum, h[i]);
    out.push_back(m);
  }
  return out;
}

/// The COMPOSITE template for split ends `ends`: the core hex and the six caps.
/// A core hex `core` and, between each face and the core, the cap that split ends `ends` ask for.
std::vector<Hex> cored(std::uint8_t ends, const std::array<std::array<std::int64_t, 2>, 3>& core,
                       const std::array<std::vector<Hex>, 4>& canonical) {
  std::vector<Hex> out(1);
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k) out[0][i][k] = static_cast<std::int16_t>(core[k][kVtkCorner[i] >> k & 1]);
  for (int f = 0; f < 6; ++f) {
    const std::vector<Hex> c = cap(ends, f, core, canonical);
    out.insert(out.end(), c.begin(), c.end());
  }
  return out;
}

std::vector<Hex> composite(std::uint8_t ends, const std::array<std::vector<Hex>, 4>& canonical) {
  return cored(ends, core_box(ends), canonical);
}

/// The PILLOW template: the core [1/4, 3/4]^3 and six whole caps (one hex per face).
std::vector<Hex> pillow(const std::array<std::vector<Hex>, 4>& canonical) {
  std::array<std::array<std::int64_t, 2>, 3> core{};
  for (auto& c : core) c = {kU / 4, 3 * kU / 4};
  return cored(0, core, canonical);
}

/// The pattern of a mark byte (see the header for the rules); composites get their index only.
std::optional<LeafPattern> classify(std::uint8_t m) {
  const std::uint16_t split = split_edges(m);
  const std::uint8_t ends = split_ends(m);
  const int n = std::popcount(split);
  if (n == 0) return LeafPattern{};
  if (n == 1) return LeafPattern{TemplateKind::Edge, static_cast<std::int16_t>(std::countr_zero(split))};
  for (int f = 0; f < 6; ++f)
    if (ends == face_mask(f) && n == 4) return LeafPattern{TemplateKind::Face, static_cast<std::int16_t>(f)};
  if (n == 2 && std::popcount(ends) == 3) {
    const int e0 = std::countr_zero(split), e1 = 15 - std::countl_zero(split);
    const auto c0 = local_edge_corners(e0), c1 = local_edge_corners(e1);
    const int corner = (c0[0] == c1[0] || c0[0] == c1[1]) ? c0[0] : c0[1];
    const int a = 3 - e0 / 4 - e1 / 4;
    return LeafPattern{TemplateKind::Corner, static_cast<std::int16_t>(3 * corner + a)};
  }
  if (ends == 0xff) return std::nullopt;
  return LeafPattern{TemplateKind::Composite, static_cast<std::int16_t>(ends)};
}

int code_of(const Tables& t, LeafPattern p) {
  switch (p.kind) {
    case TemplateKind::Regular:
      return 0;
    case TemplateKind::Edge:
      return 1 + p.index;
    case TemplateKind::Face:
      return 13 + p.index;
    case TemplateKind::Corner:
      return 19 + p.index;
    case TemplateKind::Composite:
      return 43 + t.composite_ordinal[static_cast<std::uint8_t>(p.index)];
    case TemplateKind::Pillow:
      return kNumLeafPatterns - 1;
  }
  return 0;
}

Tables build_tables() {
  Tables x;
  // Classification, and the composites' split ends in increasing order.
  x.composite_ordinal.fill(-1);
  std::vector<std::uint8_t> ends;
  for (int m = 0; m < 256; ++m) {
    x.classes[m] = classify(static_cast<std::uint8_t>(m));
    if (x.classes[m] && x.classes[m]->kind == TemplateKind::Composite)
      ends.push_back(static_cast<std::uint8_t>(x.classes[m]->index));
  }
  std::sort(ends.begin(), ends.end());
  ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
  if (ends.size() != kNumCompositePatterns) throw std::logic_error("refinement templates: composite count");
  for (std::size_t i = 0; i < ends.size(); ++i) {
    x.composite_marks[i] = ends[i];
    x.composite_ordinal[ends[i]] = static_cast<std::int16_t>(i);
  }
  // The templates.
  const std::array<std::vector<Hex>, 4> canonical = {scaled({&kUnitCube, 1}, 1), scaled(kCanonicalEdge, 12),
                                                     scaled(kCanonicalCorner, 24), scaled(kCanonicalFace, 12)};
  fill(x, 0, canonical[0]);
  for (int e = 0; e < 12; ++e) fill(x, 1 + e, mapped(canonical[1], edge_symmetry(e)));
  for (int f = 0; f < 6; ++f) fill(x, 13 + f, mapped(canonical[3], face_symmetry(f)));
  for (int c = 0; c < 8; ++c)
    for (int a = 0; a < 3; ++a) fill(x, 19 + 3 * c + a, mapped(canonical[2], corner_symmetry(c, a)));
  for (std::size_t i = 0; i < ends.size(); ++i) fill(x, 43 + static_cast<int>(i), composite(ends[i], canonical));
  fill(x, kNumLeafPatterns - 1, pillow(canonical));
  return x;
}

const Tables& tables() {
  static const Tables t = build_tables();
  return t;
}

}  // namespace

std::uint8_t LeafPattern::code() const { return static_cast<std::uint8_t>(code_of(tables(), *this)); }

LeafPattern LeafPattern::from_code(std::uint8_t code) {
  if (code == 0) return {};
  if (code < 13) return {TemplateKind::Edge, static_cast<std::int16_t>(code - 1)};
  if (code < 19) return {TemplateKind::Face, static_cast<std::int16_t>(code - 13)};
  if (code < 43) return {TemplateKind::Corner, static_cast<std::int16_t>(code - 19)};
  if (code == kNumLeafPatterns - 1) return {TemplateKind::Pillow, -1};
  return {TemplateKind::Composite, static_cast<std::int16_t>(tables().composite_marks[code - 43])};
}

int template_hex_count(LeafPattern pattern) { return static_cast<int>(tables().hexes[pattern.code()].size()); }

std::optional<LeafPattern> classify_marks(std::uint8_t marks) { return tables().classes[marks]; }

std::array<int, 2> local_edge_corners(int e) {
  const int a = e / 4, b = (a + 1) % 3, d = (a + 2) % 3;
  const int base = ((e % 2) << b) | (((e / 2) % 2) << d);
  return {base, base | (1 << a)};
}

std::array<int, 4> local_face_corners(int f) {
  const int a = f / 2, b = (a + 1) % 3, d = (a + 2) % 3;
  const int base = (f % 2) << a;
  return {base, base | (1 << b), base | (1 << b) | (1 << d), base | (1 << d)};
}

const LeafTemplate& leaf_template(LeafPattern pattern) { return tables().templates[pattern.code()]; }

}  // namespace hexembed
