// Regenerates the bundled example models (the project's own, made in code with OpenCASCADE):
//   build/examples/make_examples examples/
#include "hexembed/cad/generate.hpp"

#include <cstdio>
#include <exception>
#include <filesystem>

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : ".";
  try {
    for (const char* name : {"lbracket", "pyramid4", "cshape", "two_boxes"}) {
      const auto path = dir / (std::string(name) + ".step");
      hexembed::write_generated_step(name, path);
      std::printf("%s\n", path.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_examples: %s\n", e.what());
    return 2;
  }
  return 0;
}
