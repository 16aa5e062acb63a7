/// @file
/// Atomic output files: write to a temporary file in the destination's folder, fsync it, then
/// rename it over the destination. A crash or a kill at any moment leaves either the previous
/// file or the complete new one, never a half-written file.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace gapstiff::io {

/// Thrown when an output file cannot be written; the message names the file and the reason.
class write_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
/// "gapstiff: cannot <action> '<path>': <strerror(errno)>".
inline write_error io_failure(const char* action, const std::string& path) {
  std::string m = "gapstiff: cannot ";
  m += action;
  m += " '";
  m += path;
  m += "': ";
  m += std::strerror(errno);
  return write_error{m};
}
}  // namespace detail

/// Writes `contents` to `path` atomically. On Linux the data goes to an unnamed file in the
/// destination's folder (O_TMPFILE), which is fsynced, given a temporary name (linkat) and
/// renamed over `path`: a process killed while writing leaves no file at all, only the
/// previous `path`; the temporary name exists for the two system calls of the publication only.
/// Elsewhere (or where the file system refuses O_TMPFILE) a named temporary file is written in
/// the same folder and renamed.
inline void write_file_atomically(const std::string& path, const std::string& contents) {
  std::random_device rd;
  std::string tmp = path;
  tmp += ".tmp-";
  tmp += std::to_string(::getpid());
  tmp += '-';
  tmp += std::to_string(rd());
  bool unnamed = false;
  int fd = -1;
#ifdef O_TMPFILE
  {
    const auto slash = path.find_last_of('/');
    const std::string dir =
        slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
    fd = ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0644);
    unnamed = fd >= 0;
  }
#endif
  if (fd < 0) fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw detail::io_failure("create a temporary file for", path);
  auto discard = [&] {
    if (!unnamed) ::unlink(tmp.c_str());
  };
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const write_error failure = detail::io_failure("write", path);
      ::close(fd);
      discard();
      throw failure;
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const write_error failure = detail::io_failure("flush", path);
    ::close(fd);
    discard();
    throw failure;
  }
  if (unnamed) {
    // Give the unnamed file its temporary name (it must be open for this).
    const std::string proc = "/proc/self/fd/" + std::to_string(fd);
    if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, tmp.c_str(), AT_SYMLINK_FOLLOW) != 0) {
      const write_error failure = detail::io_failure("name the temporary file for", path);
      ::close(fd);
      throw failure;
    }
  }
  if (::close(fd) != 0) {
    const write_error failure = detail::io_failure("close", path);
    ::unlink(tmp.c_str());
    throw failure;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const write_error failure = detail::io_failure("rename a temporary file onto", path);
    ::unlink(tmp.c_str());
    throw failure;
  }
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
