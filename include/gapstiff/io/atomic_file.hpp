/// @file
/// Atomic output files: the contents are written to a temporary file in the destination's folder
/// and fsynced (a `StagedFile`), then renamed over the destination. A crash or a kill at any
/// moment leaves either the previous file or the complete new one, never a half-written file.
/// Several files that belong together are committed all or none by `OutputSet`
/// (output_set.hpp), which stages every one of them before it renames any. A temporary file that
/// has a name is registered for removal on SIGINT, SIGTERM and SIGHUP (signal_cleanup.hpp: the
/// first StagedFile installs the handler where those signals have their default action).
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>

#include "gapstiff/errors.hpp"
#include "gapstiff/io/signal_cleanup.hpp"

namespace gapstiff::io {

namespace detail {
/// "cannot <action> '<path>': <strerror(errno)>".
inline output_error io_failure(const char* action, const std::string& path) {
  return output_error(std::string("cannot ") + action + " '" + path + "': " + std::strerror(errno));
}
}  // namespace detail

/// A file's complete new contents, written and fsynced beside its destination but not yet in
/// place. On Linux the data go to an unnamed file in the destination's folder (O_TMPFILE): a
/// process killed before publish() leaves nothing behind; the file gets a temporary name only for
/// the two system calls of its publication (name(), then rename). Elsewhere (or where the file
/// system refuses O_TMPFILE) a named temporary file is written in the same folder. Destroyed
/// without publish(), it removes its temporary file: the destination is untouched.
class StagedFile {
 public:
  /// Writes `contents` to a temporary file beside `path`; throws output_error naming `path`.
  StagedFile(std::string path, std::string_view contents) : path_(std::move(path)) {
    remove_registered_files_on_signals();
    std::random_device rd;
    temporary_ = path_ + ".tmp-" + std::to_string(::getpid()) + '-' + std::to_string(rd());
#ifdef O_TMPFILE
    {
      const auto slash = path_.find_last_of('/');
      const std::string dir =
          slash == std::string::npos ? "." : (slash == 0 ? "/" : path_.substr(0, slash));
      fd_ = ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0644);
      named_ = fd_ < 0;
    }
#endif
    if (fd_ < 0) {
      cleanup_ = RemoveOnSignal(temporary_);
      fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
      named_ = true;
    }
    if (fd_ < 0) {
      named_ = false;
      throw detail::io_failure("create a temporary file for", path_);
    }
    const char* data = contents.data();
    std::size_t left = contents.size();
    while (left > 0) {
      const ssize_t n = ::write(fd_, data, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        throw failure("write");
      }
      data += n;
      left -= static_cast<std::size_t>(n);
    }
    if (::fsync(fd_) != 0) throw failure("flush");
  }
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  StagedFile(StagedFile&& other) noexcept
      : path_(std::move(other.path_)),
        temporary_(std::move(other.temporary_)),
        fd_(std::exchange(other.fd_, -1)),
        named_(std::exchange(other.named_, false)),
        published_(std::exchange(other.published_, true)),
        cleanup_(std::move(other.cleanup_)) {}
  StagedFile& operator=(StagedFile&&) = delete;
  ~StagedFile() { discard(); }

  /// The destination.
  [[nodiscard]] const std::string& path() const noexcept { return path_; }

  /// Gives the unnamed temporary file its temporary name (a no-op for a named one); throws
  /// output_error. After name() only the rename of publish() remains, which cannot run short of
  /// space.
  void name() {
    if (fd_ >= 0 && !named_) {
      cleanup_ = RemoveOnSignal(temporary_);
      const std::string proc = "/proc/self/fd/" + std::to_string(fd_);
      if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, temporary_.c_str(), AT_SYMLINK_FOLLOW) != 0) {
        throw detail::io_failure("name the temporary file for", path_);
      }
      named_ = true;
    }
    if (fd_ >= 0) {
      const int fd = std::exchange(fd_, -1);
      if (::close(fd) != 0) throw failure("close");
    }
  }

  /// Renames the staged contents over the destination; throws output_error naming it.
  void publish() {
    if (published_) return;
    name();
    if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
      throw failure("rename a temporary file onto");
    }
    published_ = true;
    cleanup_.clear();
  }

 private:
  /// Removes the temporary file (if any) and closes it.
  void discard() noexcept {
    if (published_) return;
    if (fd_ >= 0) ::close(std::exchange(fd_, -1));
    if (named_) ::unlink(temporary_.c_str());
    named_ = false;
    cleanup_.clear();
  }
  output_error failure(const char* action) {
    output_error e = detail::io_failure(action, path_);
    discard();
    return e;
  }

  std::string path_;
  std::string temporary_;
  int fd_ = -1;
  bool named_ = false;  ///< the temporary file has a name (temporary_) to remove or rename
  bool published_ = false;
  RemoveOnSignal cleanup_;  ///< the temporary file's name, removed on a signal while it has one
};

/// Writes `contents` to `path` atomically (a StagedFile published at once); throws output_error.
inline void write_file_atomically(const std::string& path, std::string_view contents) {
  StagedFile(path, contents).publish();
}

/// A stream whose contents reach `path` only on commit(): build the text, then commit() writes it
/// atomically. Destroyed without commit() (an exception, an early return), it writes nothing.
class AtomicOutput {
 public:
  explicit AtomicOutput(std::string path) : path_(std::move(path)) {}
  std::ostream& stream() { return buffer_; }
  void commit() { write_file_atomically(path_, buffer_.str()); }
  [[nodiscard]] const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
  std::ostringstream buffer_;
};

}  // namespace gapstiff::io
