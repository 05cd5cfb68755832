#pragma once
/// @file atomic_file.hpp
/// Writes a file all-or-nothing: the content goes to a temporary file in the target folder that is
/// renamed over the target only when complete, so a failed run leaves no partial output.

#include <filesystem>
#include <fstream>
#include <string>

namespace hexembed {

/// A file being written atomically. Write through `stream()`, then call `commit()`. If the object
/// is destroyed without `commit()` (an exception, a cancel), the temporary file is removed.
class AtomicFile {
 public:
  /// Opens `<dir>/.<name>.tmp.<pid>` for binary writing. Throws IOError if it cannot be created.
  explicit AtomicFile(std::filesystem::path target);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  /// The stream to write to.
  std::ofstream& stream() { return out_; }
  /// Path of the temporary file (for libraries that open files by name, e.g. Exodus).
  [[nodiscard]] const std::filesystem::path& temp_path() const { return temp_; }
  /// Target path.
  [[nodiscard]] const std::filesystem::path& target() const { return target_; }
  /// Flushes, closes and renames the temporary over the target. Throws IOError on failure.
  void commit();
  /// For writers that write `temp_path()` themselves: close the stream without writing through it.
  void close_stream();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace hexembed
