#pragma once
/// @file test_support.hpp
/// Helpers shared by the test executables: paths to the shared corpus, temporary folders, and the
/// independent oracles (gmsh's Python module, hexcheck.py) run through /usr/bin/python3.

#include <filesystem>
#include <string>

namespace hexembed::test {

/// ../shared (models/, tools/) or an empty path when absent.
std::filesystem::path shared_dir();
/// A model under ../shared/models (e.g. "paper/pyramid4.step"); empty path when absent.
std::filesystem::path shared_model(const std::string& relative);
/// A fresh empty temporary folder for one test (removed at exit of the process).
std::filesystem::path temp_dir(const std::string& name);
/// Runs a shell command; returns its exit status and fills `output` with stdout+stderr.
int run_command(const std::string& command, std::string* output = nullptr);
/// True when /usr/bin/python3 can import gmsh, numpy and scipy (what hexcheck.py needs).
bool have_python_oracles();
/// Path of ../shared/tools/hexcheck.py (empty when absent).
std::filesystem::path hexcheck_path();
/// Runs hexcheck.py on `mesh` against the CAD model `cad` with extra `options` (e.g. "--min-sj 0.2")
/// through /usr/bin/python3; returns its exit status and fills `output` with what it printed. With an
/// empty `cad` (a triangle-mesh model, which hexcheck cannot import) it judges the mesh's topology
/// and ownership alone.
int run_hexcheck(const std::filesystem::path& mesh, const std::filesystem::path& cad, const std::string& options = "",
                 std::string* output = nullptr);

}  // namespace hexembed::test
