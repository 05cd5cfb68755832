#pragma once
/// @file commands.hpp
/// The hexembed command line: one function per subcommand, each returning the process exit code
/// (0 ok, 1 meshing/check failed with diagnostics, 2 bad input or usage). Library exceptions are
/// mapped to exit codes in main.cpp.

#include "hexembed/pipeline/options.hpp"

#include <string>
#include <vector>

namespace hexembed::cli {

/// Options shared by every subcommand.
struct CommonOptions {
  bool quiet = false;  ///< no progress bar, no informational lines (errors still go to stderr)
  int threads = 0;     ///< 0 = all cores
};

/// `hexembed mesh INPUT -o OUT [-o OUT2 ...]`: the options of the mesh (`options`, whose defaults
/// are the command's; method, stage and sheets as the names `parse_method` and the others take)
/// and of the outputs.
struct MeshCommand {
  std::string input;
  std::vector<std::string> outputs;
  MeshOptions options;
  std::string method = "embed";   ///< embed | inout-inside | inout-intersect
  std::string stage = "final";    ///< base | final
  std::string pillow = "curves";  ///< curves | surfaces | none
  bool binary = false;
  std::string report;
  bool write_failed = false;  ///< also write the mesh when embedding failed (for inspection)
  double time_limit = 0.0;    ///< seconds; 0 = none (run_limits.hpp)
  std::string overlaps = "error";             ///< error | subtract (ImportOptions::overlaps)
  std::vector<std::string> overlap_priority;  ///< solid names keeping overlaps, first first
};

/// `hexembed info INPUT`.
struct InfoCommand {
  std::string input;
  bool json = false;
  double feature_angle = 30.0;
  std::string overlaps = "error";             ///< error | subtract (ImportOptions::overlaps)
  std::vector<std::string> overlap_priority;  ///< solid names keeping overlaps, first first
};

/// `hexembed check MESH [--cad MODEL]`.
struct CheckCommand {
  std::string mesh;
  std::string cad;
  double min_sj = -1e300;
  double tol_cells = 1.0;
  double max_dist_cells = 0.0;
  bool json = false;
};

int run_mesh(const MeshCommand& cmd, const CommonOptions& common);
int run_info(const InfoCommand& cmd, const CommonOptions& common);
int run_check(const CheckCommand& cmd, const CommonOptions& common);

}  // namespace hexembed::cli
