#include "hexembed/grid/refinement_templates.hpp"

#include <algorithm>
#include <tuple>
#include <vector>

namespace hexembed {

namespace {

using Hex = std::array<TemplatePoint, 8>;

// The canonical EDGE template: split edge along x at y = z = 0 (local edge 0). With a1, a2 the edge's
// third points, p1, p2 the transition points on face y = 0 and q1, q2 those on face z = 0 (half height
// above a1, a2), r1, r2 the interior points: H1 under the edge, H2/H3 at its ends, H4 against y = 1,
// H5 against z = 1. Twelfths; VTK order, positive orientation.
constexpr std::array<Hex, 5> kCanonicalEdge = {{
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
constexpr std::array<Hex, 13> kCanonicalFace = {{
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

constexpr Hex kUnitCube = {
    {{0, 0, 0}, {12, 0, 0}, {12, 12, 0}, {0, 12, 0}, {0, 0, 12}, {12, 0, 12}, {12, 12, 12}, {0, 12, 12}}};

/// A symmetry of the cube: canonical axis j goes to local axis perm[j], mirrored when flip[j].
struct Symmetry {
  std::array<int, 3> perm{0, 1, 2};
  std::array<bool, 3> flip{false, false, false};

  [[nodiscard]] TemplatePoint apply(const TemplatePoint& c) const {
    TemplatePoint out{};
    for (int j = 0; j < 3; ++j) out[perm[j]] = static_cast<std::int8_t>(flip[j] ? kTemplateUnits - c[j] : c[j]);
    return out;
  }
  /// True when the map reverses orientation. The permutations used are cyclic (determinant +1), so
  /// the sign is that of the flips.
  [[nodiscard]] bool reflects() const { return (flip[0] != flip[1]) != flip[2]; }
};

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

struct Tables {
  std::array<std::vector<TemplatePoint>, kNumLeafPatterns> nodes;
  std::array<std::vector<std::array<std::uint8_t, 8>>, kNumLeafPatterns> hexes;
  std::array<LeafTemplate, kNumLeafPatterns> templates;
  std::array<std::optional<LeafPattern>, 256> classes;
};

bool zyx_less(const TemplatePoint& p, const TemplatePoint& q) {
  return std::tie(p[2], p[1], p[0]) < std::tie(q[2], q[1], q[0]);
}

/// Maps `canonical` by `s`, swaps the bottom and top faces of each hex when `s` reflects (which
/// restores positive orientation), and indexes the nodes.
void fill(Tables& t, int code, std::span<const Hex> canonical, const Symmetry& s) {
  std::vector<Hex> mapped;
  for (const Hex& h : canonical) {
    Hex m{};
    for (int i = 0; i < 8; ++i) m[i] = s.apply(h[s.reflects() ? (i + 4) % 8 : i]);
    mapped.push_back(m);
  }
  std::vector<TemplatePoint>& nodes = t.nodes[code];
  for (const Hex& h : mapped) nodes.insert(nodes.end(), h.begin(), h.end());
  std::sort(nodes.begin(), nodes.end(), zyx_less);
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  for (const Hex& h : mapped) {
    std::array<std::uint8_t, 8> ids{};
    for (int i = 0; i < 8; ++i)
      ids[i] = static_cast<std::uint8_t>(std::lower_bound(nodes.begin(), nodes.end(), h[i], zyx_less) - nodes.begin());
    t.hexes[code].push_back(ids);
  }
  t.templates[code] = {t.nodes[code], t.hexes[code]};
}

/// The pattern of every mark byte (see the header for the rules).
void classify_all(Tables& t) {
  for (int m = 0; m < 256; ++m) {
    int split = 0, last = -1;
    std::uint16_t split_mask = 0;
    for (int e = 0; e < 12; ++e) {
      const auto c = local_edge_corners(e);
      if ((m >> c[0] & 1) && (m >> c[1] & 1)) {
        ++split;
        last = e;
        split_mask = static_cast<std::uint16_t>(split_mask | (1u << e));
      }
    }
    if (split == 0) {
      t.classes[m] = LeafPattern{};
    } else if (split == 1) {
      t.classes[m] = LeafPattern{TemplateKind::Edge, static_cast<std::int8_t>(last)};
    } else if (split == 4) {
      for (int f = 0; f < 6; ++f) {
        std::uint8_t face_marks = 0;
        for (int c : local_face_corners(f)) face_marks = static_cast<std::uint8_t>(face_marks | (1u << c));
        if (m == face_marks) t.classes[m] = LeafPattern{TemplateKind::Face, static_cast<std::int8_t>(f)};
      }
    }
  }
}

const Tables& tables() {
  static const Tables t = [] {
    Tables x;
    fill(x, 0, std::span<const Hex>(&kUnitCube, 1), Symmetry{});
    for (int e = 0; e < 12; ++e) fill(x, 1 + e, kCanonicalEdge, edge_symmetry(e));
    for (int f = 0; f < 6; ++f) fill(x, 13 + f, kCanonicalFace, face_symmetry(f));
    classify_all(x);
    return x;
  }();
  return t;
}

}  // namespace

std::uint8_t LeafPattern::code() const {
  switch (kind) {
    case TemplateKind::Regular:
      return 0;
    case TemplateKind::Edge:
      return static_cast<std::uint8_t>(1 + index);
    case TemplateKind::Face:
      return static_cast<std::uint8_t>(13 + index);
  }
  return 0;
}

LeafPattern LeafPattern::from_code(std::uint8_t code) {
  if (code == 0) return {};
  if (code < 13) return {TemplateKind::Edge, static_cast<std::int8_t>(code - 1)};
  return {TemplateKind::Face, static_cast<std::int8_t>(code - 13)};
}

int template_hex_count(TemplateKind kind) {
  switch (kind) {
    case TemplateKind::Regular:
      return 1;
    case TemplateKind::Edge:
      return static_cast<int>(kCanonicalEdge.size());
    case TemplateKind::Face:
      return static_cast<int>(kCanonicalFace.size());
  }
  return 1;
}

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
