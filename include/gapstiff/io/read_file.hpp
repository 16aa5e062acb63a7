/// @file
/// Whole-file reading for every input the library takes, its size checked against a bound before
/// it is read (gzip-compressed inputs: gzip_file.hpp). Every failure is an input_error naming the
/// file and the system's reason.
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <string>

#include "gapstiff/errors.hpp"
#include "gapstiff/io/process.hpp"  // detail::Fd

namespace gapstiff::io {

/// The default bound on the bytes of one input file (plain, or after decompression): 1 GiB.
inline constexpr std::size_t default_max_input_bytes = std::size_t{1} << 30;

/// "N bytes" with a binary unit for messages ("1 GiB", "64 MiB", "1000 bytes").
inline std::string byte_count(std::size_t n) {
  if (n >= (std::size_t{1} << 30) && n % (std::size_t{1} << 30) == 0) {
    return std::to_string(n >> 30) + " GiB";
  }
  if (n >= (std::size_t{1} << 20) && n % (std::size_t{1} << 20) == 0) {
    return std::to_string(n >> 20) + " MiB";
  }
  return std::to_string(n) + " bytes";
}

/// Reads the whole of `path`. Throws input_error naming it when it cannot be opened, is a
/// directory, is larger than `max_bytes`, or cannot be read.
inline std::string read_file(const std::string& path,
                             std::size_t max_bytes = default_max_input_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw input_error(path,
                      std::string("cannot open file for reading (") + std::strerror(errno) + ")");
  }
  const detail::Fd file(fd);
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    throw input_error(path, std::string("cannot read (") + std::strerror(errno) + ")");
  }
  if (S_ISDIR(st.st_mode)) throw input_error(path, "is a directory, not a file");
  if (S_ISREG(st.st_mode) && static_cast<std::size_t>(st.st_size) > max_bytes) {
    throw input_error(path, "is " + std::to_string(st.st_size) + " bytes, more than the " +
                                byte_count(max_bytes) + " an input may have");
  }
  std::string text;
  if (S_ISREG(st.st_mode)) text.reserve(static_cast<std::size_t>(st.st_size));
  std::string buffer(std::size_t{1} << 16, '\0');
  for (;;) {
    const ssize_t n = ::read(fd, buffer.data(), buffer.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw input_error(path, std::string("read error (") + std::strerror(errno) + ")");
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > max_bytes) {
      throw input_error(path, "is more than the " + byte_count(max_bytes) + " an input may have");
    }
    text.append(buffer.data(), static_cast<std::size_t>(n));
  }
  return text;
}

}  // namespace gapstiff::io
