#include "hexembed/core/atomic_file.hpp"

#include "hexembed/core/errors.hpp"

#include <unistd.h>

#include <system_error>

namespace hexembed {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  fs::path dir = target_.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IOError(target_.string() + ": folder " + dir.string() + " does not exist");
  std::string name = ".";
  name += target_.filename().string();
  name += ".tmp.";
  name += std::to_string(::getpid());
  temp_ = dir / name;
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw IOError(target_.string() + ": cannot create a file in " + dir.string());
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    if (out_.is_open()) out_.close();
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicFile::close_stream() {
  if (out_.is_open()) out_.close();
}

void AtomicFile::commit() {
  if (out_.is_open()) {
    out_.flush();
    const bool ok = static_cast<bool>(out_);
    out_.close();
    if (!ok) throw IOError(target_.string() + ": write failed (disk full?)");
  }
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) throw IOError(target_.string() + ": cannot rename the finished file into place: " + ec.message());
  committed_ = true;
}

}  // namespace hexembed
