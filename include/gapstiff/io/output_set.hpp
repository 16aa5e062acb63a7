/// @file
/// Several output files of one run committed all or none: every file is staged (written in full
/// and fsynced beside its destination, atomic_file.hpp), then every staged file is named, and only
/// then are they renamed into place one after the other. A failure while staging or naming any of
/// them removes every staged file and leaves every destination as it was. A SIGINT, SIGTERM or
/// SIGHUP while they are staged removes the staging files (signal_cleanup.hpp); one that arrives
/// while they are named and renamed waits until the last rename, so the set is committed all or
/// none.
#pragma once

#include <sys/stat.h>

#include <string>
#include <utility>
#include <vector>

#include "gapstiff/io/atomic_file.hpp"
#include "gapstiff/io/signal_cleanup.hpp"

namespace gapstiff::io {

/// The outputs of one run, held in memory until commit().
class OutputSet {
 public:
  /// Adds an output; nothing is written before commit().
  void add(std::string path, std::string contents) {
    files_.emplace_back(std::move(path), std::move(contents));
  }

  /// Whether no output was added.
  [[nodiscard]] bool empty() const noexcept { return files_.empty(); }

  /// The destinations, in the order added.
  [[nodiscard]] std::vector<std::string> paths() const {
    std::vector<std::string> out;
    out.reserve(files_.size());
    for (const auto& f : files_) out.push_back(f.first);
    return out;
  }

  /// Stages every output, names every staged file, then renames them into place. Throws
  /// output_error naming the file that failed; before any rename, a failure leaves no output and
  /// no temporary file.
  void commit() {
    std::vector<StagedFile> staged;
    staged.reserve(files_.size());
    for (const auto& f : files_) staged.emplace_back(f.first, f.second);
    for (const auto& f : files_) {
      struct stat st {};
      if (::stat(f.first.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
        throw output_error("cannot write '" + f.first + "': it is a folder");
      }
    }
    {
      const SignalDeferral no_signal_until_all_renamed;
      for (StagedFile& s : staged) s.name();
      for (StagedFile& s : staged) s.publish();
    }
    files_.clear();
  }

 private:
  std::vector<std::pair<std::string, std::string>> files_;
};

}  // namespace gapstiff::io
