#include "test_support.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <sys/wait.h>
#include <unistd.h>

namespace hexembed::test {

namespace fs = std::filesystem;

fs::path shared_dir() {
  if (const char* env = std::getenv("HEXEMBED_SHARED_DIR")) {
    if (fs::is_directory(env)) return fs::path(env);
  }
  fs::path p = HEXEMBED_SHARED_DIR;
  if (fs::is_directory(p / "models")) return fs::weakly_canonical(p);
  return {};
}

fs::path shared_model(const std::string& relative) {
  const fs::path d = shared_dir();
  if (d.empty()) return {};
  fs::path p = d / "models" / relative;
  return fs::exists(p) ? p : fs::path();
}

fs::path temp_dir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("hexembed_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

int run_command(const std::string& command, std::string* output) {
  std::string cmd = command + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> buf{};
  std::string out;
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool have_python_oracles() {
  static const bool ok = run_command("/usr/bin/python3 -c 'import gmsh, numpy, scipy'") == 0;
  return ok;
}

fs::path hexcheck_path() {
  const fs::path d = shared_dir();
  if (d.empty()) return {};
  fs::path p = d / "tools" / "hexcheck.py";
  return fs::exists(p) ? p : fs::path();
}

int run_hexcheck(const fs::path& mesh, const fs::path& cad, const std::string& options, std::string* output) {
  return run_command("/usr/bin/python3 " + hexcheck_path().string() + " " + mesh.string() +
                         (cad.empty() ? "" : " --cad " + cad.string()) + (options.empty() ? "" : " " + options),
                     output);
}

}  // namespace hexembed::test
