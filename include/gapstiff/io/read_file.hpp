/// @file
/// Whole-file reading for every input the library takes: a plain file (its size checked against
/// a bound before it is read), or a gzip-compressed one, decompressed by `gzip -dc` started
/// without a shell (process.hpp) and stopped as soon as its output passes the bound, so a small
/// file that decompresses to gigabytes is refused by name instead of filling the memory.
/// Every failure is an input_error naming the file and the system's (or gzip's) reason.
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>

#include "gapstiff/errors.hpp"
#include "gapstiff/io/process.hpp"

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

/// True when `bytes` start with gzip's magic number (1f 8b).
inline bool is_gzip(std::string_view bytes) noexcept {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

/// Decompresses gzip data (read from `source`, named in messages) with `gzip -dc`, the data fed
/// on its standard input (no shell, no file name handed on). Throws input_error when gzip refuses
/// them (corrupt, truncated) or when they decompress to more than `max_bytes`; run_error when
/// gzip cannot be started.
inline std::string gunzip(std::string compressed, const std::string& source,
                          std::size_t max_bytes = default_max_input_bytes) {
  ProgramOptions options;
  options.input = std::move(compressed);
  options.max_output = max_bytes;
  ProgramRun run = run_program({"gzip", "-dc"}, options);
  if (!run.started) {
    throw run_error("cannot decompress '" + source + "': gzip " + run.outcome());
  }
  if (run.output_limit_hit) {
    throw input_error(
        source, "decompresses to more than the " + byte_count(max_bytes) + " an input may have");
  }
  if (!run.ok()) {
    const std::string reason = run.error_summary();
    throw input_error(source, "gzip could not decompress it (" + run.outcome() +
                                  (reason.empty() ? std::string() : ": " + reason) + ")");
  }
  return std::move(run.output);
}

/// Reads the whole of `path`, decompressing it when it is gzip-compressed (by its first bytes,
/// not its name); `max_bytes` bounds both the file and its decompressed contents.
inline std::string read_file_decompressed(const std::string& path,
                                          std::size_t max_bytes = default_max_input_bytes) {
  std::string bytes = read_file(path, max_bytes);
  if (!is_gzip(bytes)) return bytes;
  return gunzip(std::move(bytes), path, max_bytes);
}

}  // namespace gapstiff::io
