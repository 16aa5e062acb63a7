// The signal set-up of a forked child that stands for a program: the default action for SIGINT
// and SIGTERM (Catch2 installs handlers of its own), then the staging-file cleanup handler
// (io/signal_cleanup.hpp), as a program installs it.
#pragma once

#include <csignal>

#include "gapstiff/io/signal_cleanup.hpp"

namespace gapstiff_test {

inline void program_signals() {
  ::signal(SIGINT, SIG_DFL);
  ::signal(SIGTERM, SIG_DFL);
  gapstiff::io::remove_registered_files_on_signals();
}

}  // namespace gapstiff_test
