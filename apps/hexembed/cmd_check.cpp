// `hexembed check`: the independent verifier on a mesh file, optionally against its CAD model.

#include "commands.hpp"

#include "hexembed/brep/query.hpp"
#include "hexembed/cad/import.hpp"
#include "hexembed/io/msh.hpp"
#include "hexembed/verify/verify.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <optional>

namespace hexembed::cli {

int run_check(const CheckCommand& cmd, const CommonOptions& /*common*/) {
  const HexMesh mesh = read_msh(cmd.mesh);
  VerifyOptions vo;
  vo.min_scaled_jacobian = cmd.min_sj;
  vo.tolerance_cells = cmd.tol_cells;
  vo.max_distance_cells = cmd.max_dist_cells;
  vo.match_by_geometry = true;
  VerifyReport vr;
  if (!cmd.cad.empty()) {
    const BRep brep = import_model(cmd.cad);
    const BRepQuery query(brep);
    vr = verify_against_brep(mesh, brep, query, vo);
  } else {
    vr = verify_mesh(mesh, vo);
  }
  std::string out;
  constexpr std::size_t kShown = 40;
  for (std::size_t i = 0; i < vr.failures.size() && i < kShown; ++i) out += "FAIL " + vr.failures[i] + "\n";
  if (vr.failures.size() > kShown) out += fmt::format("FAIL ... and {} more\n", vr.failures.size() - kShown);
  if (cmd.json) out += nlohmann::json(vr.figures).dump() + "\n";
  auto fig = [&](const char* k, double dflt) {
    auto it = vr.figures.find(k);
    return it == vr.figures.end() ? dflt : it->second;
  };
  out += fmt::format("{} hexes={} minSJ={:.3f} inverted={}\n",
                     vr.ok() ? std::string("PASS") : fmt::format("FAIL({})", vr.failures.size()), fig("hexes", 0),
                     fig("min_scaled_jacobian", 0.0), fig("inverted", 0));
  std::fputs(out.c_str(), stdout);
  return vr.ok() ? 0 : 1;
}

}  // namespace hexembed::cli
