/// @file step_text.cpp
/// `check_step_text`: checks of a STEP file's text before OpenCASCADE parses it (see step_text.hpp).
#include "hexembed/cad/step_text.hpp"

#include "hexembed/cad/occt_brep.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace hexembed {

namespace {

using occt::fail;

/// An entity on a cycle of "#n = ...(#k...)" references in the STEP text (0: none), `ids` the sorted
/// defined entity numbers. OpenCASCADE's load check already recurses without end on one (an
/// ORIENTED_EDGE referring to itself) inside ReadFile, so this runs on the text first. Strings and
/// comments are skipped here, as the lexer delimits them: a name like 'Bolt #3' is no reference.
std::uint64_t text_reference_cycle(const std::string& text, const std::vector<std::uint64_t>& ids) {
  const std::size_t n = text.size();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;  // (from, to) as indices into ids
  auto index_of = [&](std::uint64_t id) -> std::int64_t {
    const auto it = std::lower_bound(ids.begin(), ids.end(), id);
    return it != ids.end() && *it == id ? it - ids.begin() : -1;
  };
  std::int64_t current = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '\'') {
      // As OpenCASCADE's lexer (step.lex): a string ends at a quote followed by blanks, CR or LF
      // and then ')' or ','; any other quote belongs to the string.
      for (++i; i < n; ++i) {
        if (text[i] != '\'') continue;
        std::size_t k = i + 1;
        while (k < n && (text[k] == ' ' || text[k] == '\n' || text[k] == '\r')) ++k;
        if (k < n && (text[k] == ')' || text[k] == ',')) break;
      }
    } else if (c == '/' && i + 1 < n && text[i + 1] == '*') {
      const std::size_t end = text.find("*/", i + 2);
      i = end == std::string::npos ? n : end + 1;
    } else if (c == '#' && i + 1 < n && std::isdigit(static_cast<unsigned char>(text[i + 1]))) {
      std::size_t j = i + 1;
      std::uint64_t id = 0;
      for (; j < n && std::isdigit(static_cast<unsigned char>(text[j])) && id < (1ull << 40); ++j)
        id = id * 10 + static_cast<std::uint64_t>(text[j] - '0');
      std::size_t k = j;
      while (k < n && (text[k] == ' ' || text[k] == '\t')) ++k;  // step.lex: #[0-9]+/[ \t]*=
      const std::int64_t idx = index_of(id);
      if (k < n && text[k] == '=') {
        current = idx;
      } else if (current >= 0 && idx >= 0) {
        edges.emplace_back(static_cast<std::uint32_t>(current), static_cast<std::uint32_t>(idx));
      }
      i = j - 1;
    }
  }
  // Adjacency in CSR form, then an iterative depth-first search with three colours.
  const std::size_t m = ids.size();
  std::vector<std::uint32_t> start(m + 1, 0), adj(edges.size());
  for (const auto& e : edges) ++start[e.first + 1];
  for (std::size_t v = 0; v < m; ++v) start[v + 1] += start[v];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const auto& e : edges) adj[fill[e.first]++] = e.second;
  }
  std::vector<char> colour(m, 0);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> stack;  // (vertex, next edge)
  for (std::uint32_t root = 0; root < m; ++root) {
    if (colour[root] != 0) continue;
    colour[root] = 1;
    stack.emplace_back(root, start[root]);
    while (!stack.empty()) {
      auto& [v, next] = stack.back();
      if (next == start[v + 1]) {
        colour[v] = 2;
        stack.pop_back();
        continue;
      }
      const std::uint32_t w = adj[next++];
      if (colour[w] == 1) return ids[w];
      if (colour[w] == 0) {
        colour[w] = 1;
        stack.emplace_back(w, start[w]);
      }
    }
  }
  return 0;
}

}  // namespace


void check_step_text(const std::string& text, const std::string& source) {
  const std::size_t tail = text.size() > 4096 ? text.size() - 4096 : 0;
  if (text.find("END-ISO-10303-21", tail) == std::string::npos)
    fail(source, "truncated STEP file (no END-ISO-10303-21 at the end)");
  std::vector<std::uint64_t> ids;
  const std::size_t n = text.size();
  for (std::size_t i = text.find('#'); i != std::string::npos && i + 1 < n; i = text.find('#', i + 1)) {
    if (!std::isdigit(static_cast<unsigned char>(text[i + 1]))) continue;
    std::size_t j = i + 1;
    std::uint64_t id = 0;
    bool big = false;
    for (; j < n && std::isdigit(static_cast<unsigned char>(text[j])); ++j) {
      id = id * 10 + static_cast<std::uint64_t>(text[j] - '0');
      big |= id > 2147483647u;
    }
    std::size_t k = j;
    while (k < n && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
    if (big)
      fail(source, "garbled STEP file: entity number " + text.substr(i, std::min<std::size_t>(j - i, 24)) + " out of range");
    if (k < n && text[k] == '=') ids.push_back(id);
    i = j - 1;
  }
  std::sort(ids.begin(), ids.end());
  const auto dup = std::adjacent_find(ids.begin(), ids.end());
  if (dup != ids.end()) fail(source, "garbled STEP file: entity #" + std::to_string(*dup) + " is defined twice");
  if (const std::uint64_t c = text_reference_cycle(text, ids); c != 0)
    fail(source, "garbled STEP file: entity #" + std::to_string(c) + " refers to itself (a reference cycle)");
}

}  // namespace hexembed
