/// @file overlaps.cpp
/// Interfering solids: the overlaps a general fuse reveals, and their resolution by boolean cuts
/// (see overlaps.hpp).
#include "hexembed/cad/overlaps.hpp"

#include "hexembed/core/errors.hpp"

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepGProp.hxx>
#include <GProp_GProps.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_ListOfShape.hxx>

#include <algorithm>
#include <cstdio>
#include <map>
#include <utility>

namespace hexembed::occt {

namespace {

double volume_of(const TopoDS_Shape& s) {
  GProp_GProps props;
  BRepGProp::VolumeProperties(s, props);
  return props.Mass();
}

std::string point_str(const gp_Pnt& p) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), "(%.6g, %.6g, %.6g)", p.X(), p.Y(), p.Z());
  return buf;
}

std::string volume_str(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

/// Rank of every solid: the named ones first in the order given, then the others in file order.
std::vector<std::size_t> priority_ranks(const std::vector<TopoDS_Shape>& solids, const ShapeNames& names,
                                        const std::vector<std::string>& priority, const std::string& source) {
  std::vector<std::size_t> rank(solids.size(), 0);
  std::vector<char> named(solids.size(), 0);
  std::size_t next = 0;
  for (const std::string& want : priority) {
    bool found = false;
    for (std::size_t i = 0; i < solids.size(); ++i) {
      const std::string* n = names.Seek(solids[i]);
      if (n == nullptr || *n != want || named[i]) continue;
      rank[i] = next++;
      named[i] = 1;
      found = true;
    }
    if (!found) {
      std::string known;
      for (std::size_t i = 0; i < solids.size(); ++i)
        if (const std::string* n = names.Seek(solids[i]); n != nullptr && !n->empty())
          known += (known.empty() ? "'" : ", '") + *n + "'";
      fail(source, "--overlap-priority: no solid is named '" + want + "' (" +
                       (known.empty() ? std::string("the solids have no names") : "named solids: " + known) + ")");
    }
  }
  for (std::size_t i = 0; i < solids.size(); ++i)
    if (!named[i]) rank[i] = next++;
  return rank;
}

}  // namespace

Fuse general_fuse(const std::vector<TopoDS_Shape>& solids, double fuzzy, const std::string& source) {
  Fuse f;
  f.builder = std::make_unique<BOPAlgo_Builder>();
  BOPAlgo_Builder& builder = *f.builder;
  for (const TopoDS_Shape& s : solids) builder.AddArgument(s);
  builder.SetFuzzyValue(fuzzy);
  builder.SetRunParallel(false);  // deterministic and the boolean core is not the bottleneck
  builder.SetNonDestructive(true);
  builder.SetUseOBB(true);
  builder.Perform();
  if (builder.HasErrors())
    fail(source, "imprinting the " + std::to_string(solids.size()) + " solids failed (OpenCASCADE BOPAlgo_Builder)");
  TopExp::MapShapes(builder.Shape(), TopAbs_SOLID, f.result);
  f.owners.resize(static_cast<std::size_t>(f.result.Extent()) + 1);
  f.pieces.resize(solids.size());
  for (std::size_t i = 0; i < solids.size(); ++i) {
    TopTools_ListOfShape images = builder.Modified(solids[i]);
    if (images.IsEmpty() && builder.Images().IsBound(solids[i])) images = builder.Images().Find(solids[i]);
    if (images.IsEmpty() && !builder.IsDeleted(solids[i])) images.Append(solids[i]);
    for (TopTools_ListOfShape::Iterator it(images); it.More(); it.Next()) {
      const int k = f.result.FindIndex(it.Value());
      if (k == 0) continue;
      f.owners[static_cast<std::size_t>(k)].push_back(i);
      f.pieces[i].push_back(k);
    }
  }
  return f;
}

std::vector<Overlap> find_overlaps(const Fuse& fuse) {
  std::map<std::pair<std::size_t, std::size_t>, std::pair<Overlap, double>> pairs;  // -> (overlap, largest piece)
  for (std::size_t k = 1; k < fuse.owners.size(); ++k) {
    const std::vector<std::size_t>& own = fuse.owners[k];
    if (own.size() < 2) continue;
    GProp_GProps props;
    BRepGProp::VolumeProperties(fuse.result(static_cast<int>(k)), props);
    const double v = props.Mass();
    for (std::size_t x = 0; x < own.size(); ++x)
      for (std::size_t y = x + 1; y < own.size(); ++y) {
        const auto key = std::minmax(own[x], own[y]);
        auto [it, fresh] = pairs.try_emplace({key.first, key.second});
        Overlap& o = it->second.first;
        o.a = key.first;
        o.b = key.second;
        o.volume += v;
        if (fresh || v > it->second.second) {
          it->second.second = v;
          o.where = props.CentreOfMass();
        }
      }
  }
  std::vector<Overlap> out;
  for (const auto& [key, value] : pairs) out.push_back(value.first);
  return out;
}

std::string overlap_message(const std::vector<TopoDS_Shape>& solids, const ShapeNames& names, const Overlap& o) {
  const double smaller = std::min(volume_of(solids[o.a]), volume_of(solids[o.b]));
  char pct[64];
  std::snprintf(pct, sizeof(pct), "%.3g", smaller > 0.0 ? 100.0 * o.volume / smaller : 0.0);
  return solid_label(names, solids[o.a], o.a) + " and " + solid_label(names, solids[o.b], o.b) +
         " overlap: their common volume is " + volume_str(o.volume) + " (" + pct + " % of the smaller) around " +
         point_str(o.where) + "; --overlaps subtract gives it to one of them";
}

void subtract_overlaps(std::vector<TopoDS_Shape>& solids, ShapeNames& names, const std::vector<Overlap>& overlaps,
                       const std::vector<std::string>& priority, double fuzzy, const std::string& source,
                       ImportInfo& info) {
  const std::vector<std::size_t> rank = priority_ranks(solids, names, priority, source);
  const std::vector<TopoDS_Shape> original = solids;
  std::vector<std::string> label(solids.size());
  for (std::size_t i = 0; i < solids.size(); ++i) label[i] = solid_label(names, original[i], i);
  // Per solid to cut: the overlapping solids that outrank it (their original shapes).
  std::vector<std::vector<const Overlap*>> cut_by(solids.size());
  for (const Overlap& o : overlaps) {
    const bool a_keeps = rank[o.a] < rank[o.b];
    cut_by[a_keeps ? o.b : o.a].push_back(&o);
  }
  for (std::size_t j = 0; j < solids.size(); ++j) {
    if (cut_by[j].empty()) continue;
    TopTools_ListOfShape object, tools;
    object.Append(original[j]);
    for (const Overlap* o : cut_by[j]) tools.Append(original[o->a == j ? o->b : o->a]);
    BRepAlgoAPI_Cut cut;
    cut.SetArguments(object);
    cut.SetTools(tools);
    cut.SetFuzzyValue(fuzzy);
    cut.SetRunParallel(false);
    cut.SetNonDestructive(true);
    cut.Build();
    if (!cut.IsDone() || cut.HasErrors())
      fail(source, "cutting " + label[j] + " by the solids it overlaps failed (OpenCASCADE BRepAlgoAPI_Cut)");
    std::vector<TopoDS_Shape> left;
    for (TopExp_Explorer ex(cut.Shape(), TopAbs_SOLID); ex.More(); ex.Next()) left.push_back(ex.Current());
    const std::string by = label[cut_by[j].front()->a == j ? cut_by[j].front()->b : cut_by[j].front()->a];
    if (left.empty())
      fail(source, label[j] + " lies inside " + by +
                       ": subtracting the overlap leaves nothing of it (give it the "
                       "priority with --overlap-priority, or remove one of them)");
    if (left.size() > 1)
      fail(source, "cutting " + label[j] + " by " + by + " leaves it in " + std::to_string(left.size()) +
                       " pieces (one volume must stay one solid)");
    // Names: the solid's, and its faces' through the cut's history.
    if (const std::string* n = names.Seek(original[j]); n != nullptr) names.Bind(left.front(), *n);
    TopTools_IndexedMapOfShape faces;
    TopExp::MapShapes(original[j], TopAbs_FACE, faces);
    for (int f = 1; f <= faces.Extent(); ++f) {
      const std::string* n = names.Seek(faces(f));
      if (n == nullptr) continue;
      const std::string name = *n;
      for (TopTools_ListOfShape::Iterator m(cut.Modified(faces(f))); m.More(); m.Next()) names.Bind(m.Value(), name);
    }
    solids[j] = left.front();
    for (const Overlap* o : cut_by[j]) {
      const std::size_t kept = o->a == j ? o->b : o->a;
      ResolvedOverlap r;
      r.kept = label[kept];
      r.cut = label[j];
      r.volume = o->volume;
      r.where = Vec3(o->where.X(), o->where.Y(), o->where.Z());
      info.resolved_overlaps.push_back(r);
      info.warnings.push_back(label[j] + " overlapped " + label[kept] + " (common volume " + volume_str(o->volume) +
                              " around " + point_str(o->where) + "): cut by it, the overlap stays with " + label[kept]);
    }
  }
}

}  // namespace hexembed::occt
