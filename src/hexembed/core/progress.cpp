#include "hexembed/core/progress.hpp"

#include "hexembed/core/errors.hpp"

namespace hexembed {

void report_progress(const ProgressFn& progress, std::string_view stage, double fraction) {
  if (progress && !progress(stage, fraction)) throw Cancelled();
}

}  // namespace hexembed
