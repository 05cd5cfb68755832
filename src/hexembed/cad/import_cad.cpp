/// @file import_cad.cpp
/// `import_cad`: the OpenCASCADE readers (STEP with XCAF names, IGES with sewing, native BREP) that
/// produce the shape handed to the shared shape -> B-Rep path (occt_brep.hpp).

#include "hexembed/cad/import.hpp"
#include "hexembed/cad/occt_brep.hpp"
#include "hexembed/cad/sewing.hpp"
#include "hexembed/cad/step_text.hpp"
#include "hexembed/core/errors.hpp"
#include "hexembed/core/progress.hpp"

#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Reader.hxx>
#include <IGESData_GlobalSection.hxx>
#include <IGESData_IGESModel.hxx>
#include <Interface_Check.hxx>
#include <Interface_CheckIterator.hxx>
#include <Interface_EntityIterator.hxx>
#include <Interface_Graph.hxx>
#include <Interface_InterfaceModel.hxx>
#include <Interface_Static.hxx>
#include <STEPCAFControl_Controller.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_SequenceOfAsciiString.hxx>
#include <TCollection_AsciiString.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TDF_Label.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS_Compound.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <XSControl_WorkSession.hxx>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <iterator>
#include <mutex>
#include <streambuf>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace hexembed {

namespace fs = std::filesystem;

namespace {

using occt::fail;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// Some OpenCASCADE readers write diagnostics straight to std::cout/std::cerr (BRepTools::Read on a
/// damaged file: "File was not written with this version of the topology"). While a reader runs
/// (under the exchange mutex) the C++ standard streams are pointed at a sink.
class SilenceStdStreams {
 public:
  SilenceStdStreams()
      : out_(std::cout.rdbuf(&sink_)), err_(std::cerr.rdbuf(&sink_)), log_(std::clog.rdbuf(&sink_)) {}
  ~SilenceStdStreams() {
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
    std::clog.rdbuf(log_);
  }
  SilenceStdStreams(const SilenceStdStreams&) = delete;
  SilenceStdStreams& operator=(const SilenceStdStreams&) = delete;

 private:
  /// Accepts and discards everything.
  class Sink : public std::streambuf {
   protected:
    int_type overflow(int_type c) override { return traits_type::not_eof(c); }
    std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
  };
  Sink sink_;
  std::streambuf* out_;
  std::streambuf* err_;
  std::streambuf* log_;
};

/// A name from a STEP product or item, or "" for the placeholders writers put there.
std::string useful_name(const std::string& n) {
  if (n.empty() || n == "NONE" || n == "None" || n == "none") return {};
  if (n.rfind("Open CASCADE STEP translator", 0) == 0) return {};  // OpenCASCADE's default product name
  if (n.size() > 1 && n[0] == '#' && std::all_of(n.begin() + 1, n.end(), [](unsigned char c) { return std::isdigit(c); }))
    return {};  // an entity number used as a name
  return n;
}

std::string label_name(const TDF_Label& label) {
  Handle(TDataStd_Name) attr;
  if (!label.FindAttribute(TDataStd_Name::GetID(), attr)) return {};
  const TCollection_AsciiString utf8(attr->Get());  // replaceNonAscii = 0: UTF-8
  return useful_name(utf8.ToCString());
}

/// Length unit names as the STEP/IGES readers report them -> short form.
std::string short_unit(std::string u) {
  u = lower(u);
  if (u == "mm" || u == "millimetre" || u == "millimeter" || u == "milli metre") return "mm";
  if (u == "m" || u == "metre" || u == "meter") return "m";
  if (u == "cm" || u == "centimetre" || u == "centimeter") return "cm";
  if (u == "in" || u == "inch" || u == "inches") return "in";
  if (u == "ft" || u == "foot" || u == "feet") return "ft";
  return u;
}

/// OpenCASCADE's readers convert every length to its session unit, millimetres by default: the
/// coordinates we get are in mm whatever the file's unit; a different file unit becomes a warning.
void set_unit_from_file(ImportInfo& info, const std::string& file_unit) {
  info.length_unit = "mm";
  info.unit_to_metre = 0.001;
  const std::string u = short_unit(file_unit);
  if (!u.empty() && u != "mm") info.warnings.push_back("file length unit '" + file_unit + "' converted to mm");
}

/// Walks the XCAF label tree: every simple shape placed with its accumulated location goes into
/// `out`; names of parts (or instances) go to their solids, names of sub-shape labels to the faces.
void collect_xcaf(const TDF_Label& label, const TopLoc_Location& loc, const std::string& inherited, BRep_Builder& b,
                  TopoDS_Compound& out, occt::ShapeNames& names, int depth) {
  if (depth > 64) return;  // a cyclic or absurdly deep assembly
  TDF_Label ref = label;
  TopLoc_Location where = loc;
  std::string name = label_name(label);
  if (XCAFDoc_ShapeTool::IsReference(label)) {
    if (!XCAFDoc_ShapeTool::GetReferredShape(label, ref)) return;
    where = loc * XCAFDoc_ShapeTool::GetLocation(label);
    if (const std::string part = label_name(ref); !part.empty()) name = part;
  }
  if (name.empty()) name = inherited;
  if (XCAFDoc_ShapeTool::IsAssembly(ref)) {
    TDF_LabelSequence components;
    XCAFDoc_ShapeTool::GetComponents(ref, components);
    for (int i = 1; i <= components.Length(); ++i) collect_xcaf(components(i), where, name, b, out, names, depth + 1);
    return;
  }
  const TopoDS_Shape shape = XCAFDoc_ShapeTool::GetShape(ref);
  if (shape.IsNull()) return;
  const TopoDS_Shape placed = where.IsIdentity() ? shape : shape.Moved(where);
  b.Add(out, placed);
  if (!name.empty())
    for (TopExp_Explorer ex(placed, TopAbs_SOLID); ex.More(); ex.Next()) names.Bind(ex.Current(), name);
  TDF_LabelSequence subs;
  XCAFDoc_ShapeTool::GetSubShapes(ref, subs);
  for (int i = 1; i <= subs.Length(); ++i) {
    const std::string n = label_name(subs(i));
    const TopoDS_Shape sub = XCAFDoc_ShapeTool::GetShape(subs(i));
    if (n.empty() || sub.IsNull()) continue;
    const TopoDS_Shape s = where.IsIdentity() ? sub : sub.Moved(where);
    if (s.ShapeType() == TopAbs_FACE || s.ShapeType() == TopAbs_SOLID) names.Bind(s, n);
  }
}

/// "#12 (StepShape_AdvancedFace): <check message>" for the first geometric or topological entity the
/// STEP load check failed, or "".
std::string damaged_shape_entity(STEPControl_Reader& reader) {
  if (reader.WS().IsNull()) return {};
  Interface_CheckIterator checks = reader.WS()->ModelCheckList();
  for (checks.Start(); checks.More(); checks.Next()) {
    const Handle(Interface_Check)& c = checks.Value();
    if (c.IsNull() || c->NbFails() == 0 || c->Entity().IsNull()) continue;
    const std::string type = c->Entity()->DynamicType()->Name();
    if (type.rfind("StepShape_", 0) == 0 || type.rfind("StepGeom_", 0) == 0) {
      const Handle(TCollection_HAsciiString) label = reader.Model()->StringLabel(c->Entity());
      return (label.IsNull() ? std::string("an entity") : std::string(label->ToCString())) + " (" + type +
             "): " + c->CFail(1);
    }
  }
  return {};
}

/// The label ("#12") of an entity on a reference cycle of the STEP instance graph, or "". Real
/// files have none; OpenCASCADE's graph queries (XCAF's sub-shape name expansion) recurse on a
/// cycle until the stack overflows. Iterative depth-first search over the entities' references.
std::string reference_cycle(STEPControl_Reader& reader) {
  if (reader.WS().IsNull() || reader.Model().IsNull()) return {};
  const Interface_Graph& graph = reader.WS()->Graph();
  const int n = graph.Size();
  std::vector<char> state(static_cast<std::size_t>(n) + 1, 0);  // 0 new, 1 on the stack, 2 done
  std::vector<std::pair<int, std::vector<int>>> stack;
  auto refs = [&](int e) {
    std::vector<int> out;
    for (Interface_EntityIterator it = graph.Shareds(graph.Entity(e)); it.More(); it.Next()) {
      const int k = graph.EntityNumber(it.Value());
      if (k > 0) out.push_back(k);
    }
    return out;
  };
  for (int root = 1; root <= n; ++root) {
    if (state[static_cast<std::size_t>(root)] != 0) continue;
    state[static_cast<std::size_t>(root)] = 1;
    stack.emplace_back(root, refs(root));
    while (!stack.empty()) {
      auto& [e, next] = stack.back();
      if (next.empty()) {
        state[static_cast<std::size_t>(e)] = 2;
        stack.pop_back();
        continue;
      }
      const int k = next.back();
      next.pop_back();
      if (state[static_cast<std::size_t>(k)] == 1) {
        const Handle(TCollection_HAsciiString) label = reader.Model()->StringLabel(graph.Entity(k));
        return label.IsNull() ? std::string("an entity") : std::string(label->ToCString());
      }
      if (state[static_cast<std::size_t>(k)] == 0) {
        state[static_cast<std::size_t>(k)] = 1;
        stack.emplace_back(k, refs(k));
      }
    }
  }
  return {};
}

bool has_solid(const TopoDS_Shape& s) { return !s.IsNull() && TopExp_Explorer(s, TopAbs_SOLID).More(); }

/// STEP through XCAF (names), falling back to the plain reader when XCAF yields no solid.
void read_step(const fs::path& path, occt::ShapeInput& in) {
  const std::string& source = in.info.source;
  {
    std::ifstream text_in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(text_in)), std::istreambuf_iterator<char>());
    if (!text_in.good() && !text_in.eof()) throw IOError(source + ": read error");
    check_step_text(text, source);
  }
  std::string unit;
  {
    Handle(XCAFApp_Application) app = XCAFApp_Application::GetApplication();
    Handle(TDocStd_Document) doc;
    app->NewDocument("MDTV-XCAF", doc);
    STEPCAFControl_Controller::Init();  // registers the parameters, which the reader reads when made
    Interface_Static::SetIVal("read.stepcaf.subshapes.name", 1);
    Interface_Static::SetCVal("xstep.cascade.unit", "MM");
    STEPCAFControl_Reader reader;
    reader.SetNameMode(true);
    reader.SetColorMode(false);
    reader.SetLayerMode(false);
    reader.SetPropsMode(false);
    reader.SetGDTMode(false);
    reader.SetMatMode(false);
    reader.SetViewMode(false);
    if (reader.ReadFile(path.string().c_str()) != IFSelect_RetDone) {
      app->Close(doc);
      fail(source, "not a readable STEP file (the STEP parser reported errors)");
    }
    // The parser recovers from syntax errors and still reports success: a file with any is garbled.
    if (const Handle(Interface_InterfaceModel) model = reader.ChangeReader().Model(); !model.IsNull()) {
      const Handle(Interface_Check) global = model->GlobalCheck();
      if (!global.IsNull() && global->NbFails() > 0) {
        const std::string what = global->CFail(1);
        app->Close(doc);
        fail(source, "garbled STEP file: " + what);
      }
    }
    // Damaged geometry or topology entities (a wrong type or a missing reference): OpenCASCADE would
    // drop or crash on them. Fails on other entities (units without dimensions, as NIST files
    // have) are harmless for the shape.
    const std::string damaged = damaged_shape_entity(reader.ChangeReader());
    if (!damaged.empty()) {
      app->Close(doc);
      fail(source, "garbled STEP file: " + damaged);
    }
    const std::string cycle = reference_cycle(reader.ChangeReader());
    if (!cycle.empty()) {
      app->Close(doc);
      fail(source, "garbled STEP file: entity " + cycle + " refers to itself (a reference cycle)");
    }
    TColStd_SequenceOfAsciiString lengths, angles, solid_angles;
    reader.ChangeReader().FileUnits(lengths, angles, solid_angles);
    if (lengths.Length() > 0) unit = lengths(1).ToCString();
    const bool transferred = reader.Transfer(doc);
    if (transferred) {
      Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
      TDF_LabelSequence free_shapes;
      tool->GetFreeShapes(free_shapes);
      BRep_Builder b;
      TopoDS_Compound all;
      b.MakeCompound(all);
      for (int i = 1; i <= free_shapes.Length(); ++i)
        collect_xcaf(free_shapes(i), TopLoc_Location(), {}, b, all, in.names, 0);
      in.shape = all;
    }
    app->Close(doc);
  }
  if (!has_solid(in.shape)) {
    in.names.Clear();
    STEPControl_Reader reader;
    if (reader.ReadFile(path.string().c_str()) != IFSelect_RetDone)
      fail(source, "not a readable STEP file (the STEP parser reported errors)");
    if (reader.TransferRoots() == 0 || reader.NbShapes() == 0) fail(source, "the STEP file transfers no shape");
    in.shape = reader.OneShape();
  }
  // A shell (surface) model: faces without a solid are sewn like IGES surfaces.
  if (!has_solid(in.shape) && TopExp_Explorer(in.shape, TopAbs_FACE).More())
    in.shape = occt::sew_into_solids(in.shape, source, "STEP faces", in.info);
  if (!has_solid(in.shape)) fail(source, "the STEP file holds no solid");
  set_unit_from_file(in.info, unit);
}

/// IGES; a set of trimmed surfaces without a solid is sewn and closed into solids (sewing.hpp).
void read_iges(const fs::path& path, occt::ShapeInput& in) {
  const std::string& source = in.info.source;
  IGESControl_Controller::Init();
  Interface_Static::SetCVal("xstep.cascade.unit", "MM");
  IGESControl_Reader reader;
  if (reader.ReadFile(path.string().c_str()) != IFSelect_RetDone) fail(source, "not a readable IGES file");
  std::string unit;
  if (const Handle(IGESData_IGESModel) model = reader.IGESModel(); !model.IsNull()) {
    const Handle(TCollection_HAsciiString) u = model->GlobalSection().UnitName();
    if (!u.IsNull()) unit = u->ToCString();
  }
  if (reader.TransferRoots() == 0 || reader.NbShapes() == 0) fail(source, "the IGES file transfers no shape");
  TopoDS_Shape shape = reader.OneShape();
  if (!has_solid(shape)) shape = occt::sew_into_solids(shape, source, "IGES surfaces", in.info);
  in.shape = shape;
  set_unit_from_file(in.info, unit);
}

/// OpenCASCADE's native BREP (no unit).
void read_brep(const fs::path& path, occt::ShapeInput& in) {
  {
    // The text format starts with this banner (after an optional "DBRep_DrawableShape" line).
    std::ifstream head(path, std::ios::binary);
    std::string start(256, '\0');
    head.read(start.data(), static_cast<std::streamsize>(start.size()));
    start.resize(static_cast<std::size_t>(head.gcount()));
    if (start.find("CASCADE Topology V") == std::string::npos)
      fail(in.info.source, "not a BREP file (no 'CASCADE Topology' header)");
  }
  BRep_Builder b;
  TopoDS_Shape shape;
  if (!BRepTools::Read(shape, path.string().c_str(), b) || shape.IsNull())
    fail(in.info.source, "not a readable BREP file");
  if (!has_solid(shape)) fail(in.info.source, "the BREP file holds no solid");
  in.shape = shape;
}

}  // namespace

BRep import_cad(const fs::path& path, const ImportOptions& options) {
  occt::silence_messages();
  const std::string source = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IOError(source + ": no such file");
  if (!fs::is_regular_file(path, ec)) throw IOError(source + ": not a regular file");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw IOError(source + ": cannot be opened for reading");
  }
  if (fs::file_size(path, ec) == 0) fail(source, "empty file");

  occt::ShapeInput in;
  in.info.source = source;
  const std::string ext = lower(path.extension().string());
  report_progress(options.progress, "import", 0.0);
  void (*reader)(const fs::path&, occt::ShapeInput&) = nullptr;
  if (ext == ".step" || ext == ".stp") {
    in.info.format = "STEP";
    reader = read_step;
  } else if (ext == ".iges" || ext == ".igs") {
    in.info.format = "IGES";
    reader = read_iges;
  } else if (ext == ".brep" || ext == ".brp") {
    in.info.format = "BREP";
    reader = read_brep;
  } else {
    fail(source, "unknown CAD extension '" + ext + "' (expected .step .stp .iges .igs .brep .brp)");
  }
  {
    // Lock, stream sink and signal guard stay outside the region a signal may abandon.
    const std::lock_guard<std::mutex> lock(occt::exchange_mutex());
    const SilenceStdStreams quiet;
    const occt::SignalGuard guard;
    try {
      occt::catch_signals([&] { reader(path, in); });
    } catch (const Standard_Failure& e) {
      fail(source, std::string("OpenCASCADE could not read the file: ") + e.GetMessageString());
    }
  }
  return occt::shape_to_brep(std::move(in), options);
}

}  // namespace hexembed
