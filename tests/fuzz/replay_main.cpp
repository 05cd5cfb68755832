// Replay driver for a fuzz target without libFuzzer: feeds each seed file, then deterministic mutations
// of it (bit flips, truncations, byte insertions, duplicated chunks), to LLVMFuzzerTestOneInput.
// A target passes when no input crashes, hangs or leaks an exception other than the ones the reader
// documents (the target itself catches those). Usage: replay SEED_DIR [MUTATIONS_PER_SEED]
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SEED_DIR [MUTATIONS_PER_SEED]\n", argv[0]);
    return 2;
  }
  const int mutations = argc > 2 ? std::atoi(argv[2]) : 200;
  std::vector<std::filesystem::path> seeds;
  std::error_code ec;
  if (!std::filesystem::is_directory(argv[1], ec)) {
    std::fprintf(stderr, "%s: seed folder %s does not exist\n", argv[0], argv[1]);
    return 1;
  }
  for (const auto& e : std::filesystem::directory_iterator(argv[1]))
    if (e.is_regular_file()) seeds.push_back(e.path());
  std::sort(seeds.begin(), seeds.end());
  if (seeds.empty()) {
    std::fprintf(stderr, "%s: no seeds in %s\n", argv[0], argv[1]);
    return 1;
  }
  std::mt19937_64 rng(12345);
  std::size_t runs = 0;
  for (const auto& s : seeds) {
    std::ifstream in(s, std::ios::binary);
    const std::vector<std::uint8_t> seed((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(seed.data(), seed.size());
    ++runs;
    for (int m = 0; m < mutations; ++m) {
      std::vector<std::uint8_t> d = seed;
      const int edits = 1 + static_cast<int>(rng() % 8);
      for (int k = 0; k < edits; ++k) {
        const std::size_t n = d.size();
        switch (rng() % 5) {
          case 0:  // flip a bit
            if (n) d[rng() % n] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
            break;
          case 1:  // truncate
            if (n) d.resize(rng() % n);
            break;
          case 2:  // insert a random or special byte
            d.insert(d.begin() + static_cast<std::ptrdiff_t>(n ? rng() % n : 0),
                     static_cast<std::uint8_t>("\0\n -9e.,/\xff"[rng() % 10]));
            break;
          case 3:  // duplicate a chunk
            if (n > 2) {
              const std::size_t a = rng() % n, len = 1 + rng() % std::min<std::size_t>(64, n - a);
              std::vector<std::uint8_t> chunk(d.begin() + static_cast<std::ptrdiff_t>(a),
                                              d.begin() + static_cast<std::ptrdiff_t>(a + len));
              d.insert(d.begin() + static_cast<std::ptrdiff_t>(rng() % n), chunk.begin(), chunk.end());
            }
            break;
          default:  // overwrite a byte with a digit (numbers out of range)
            if (n) d[rng() % n] = static_cast<std::uint8_t>('0' + rng() % 10);
            break;
        }
      }
      LLVMFuzzerTestOneInput(d.data(), d.size());
      ++runs;
    }
  }
  std::printf("%zu inputs replayed without a crash\n", runs);
  return 0;
}
