// `algvor demo`: a printed demonstration of the certified algebra on the paper's domain.
#pragma once

#include <iosfwd>

namespace algvor::cli {

/// Prints the demonstration to out; returns the process exit status (0, or 1 if a
/// certificate check failed, which would be a bug).
int run_demo(std::ostream& out);

} // namespace algvor::cli
