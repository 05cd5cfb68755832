#pragma once
/// @file errors.hpp
/// The exceptions hexembed throws. The library never exits the process; the CLI maps them to exit
/// codes (InvalidInput, IOError, ResourceError -> 2; TopologyError -> 1; Cancelled -> 130).

#include <stdexcept>
#include <string>

namespace hexembed {

/// The input (a file's content, an option, a model) is unusable: garbled, open, non-manifold, NaN,
/// an absurd resolution. The message names the file or entity.
class InvalidInput : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A file cannot be read or written (missing, permission, disk full).
class IOError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A topological invariant does not hold (a stage could not embed an entity, a collision, ...).
class TopologyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The job needs more memory (or another resource) than the machine has; thrown before allocating.
class ResourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A progress hook asked the running stage to stop.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

}  // namespace hexembed
