/// @file
/// Reading inputs that may be gzip-compressed (LAMMPS writes `.data.gz`): known by their first
/// bytes, not their name, and inflated in this process with zlib (no external program), stopped
/// as soon as the output passes a bound, so a small file that decompresses to gigabytes is
/// refused by name instead of filling the memory. Several gzip members one after another (what
/// `cat a.gz b.gz` makes) are read as one file, as gzip does. Needs zlib: gapstiff::dem links it.
#pragma once

#include <zlib.h>

#include <algorithm>
#include <climits>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

#include "gapstiff/errors.hpp"
#include "gapstiff/io/read_file.hpp"

namespace gapstiff::io {

/// True when `bytes` start with gzip's magic number (1f 8b).
inline bool is_gzip(std::string_view bytes) noexcept {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

namespace detail {

/// A zlib stream set up for gzip members, ended with its owner.
class Inflater {
 public:
  Inflater() {
    if (inflateInit2(&z_, 16 + MAX_WBITS) != Z_OK) throw run_error("zlib cannot start inflating");
  }
  Inflater(const Inflater&) = delete;
  Inflater& operator=(const Inflater&) = delete;
  ~Inflater() { inflateEnd(&z_); }
  z_stream& stream() noexcept { return z_; }

 private:
  z_stream z_{};
};

/// zlib's reason, in words a reader of the message can act on.
inline std::string inflate_reason(int code, const z_stream& z) {
  if (code == Z_DATA_ERROR && z.msg != nullptr) {
    const std::string msg = z.msg;
    if (msg == "incorrect data check") return "its CRC does not match the data (corrupt)";
    if (msg == "incorrect length check") return "its length field does not match the data";
    return "corrupt gzip data: " + msg;
  }
  if (code == Z_MEM_ERROR) return "out of memory while inflating";
  return "zlib error " + std::to_string(code) + (z.msg != nullptr ? ": " + std::string(z.msg) : "");
}

}  // namespace detail

/// Decompresses gzip data read from `source` (named in messages). Throws input_error when they are
/// not gzip data, are corrupt or truncated, hold other bytes after the last member (zero padding
/// is allowed, as gzip allows it), or decompress to more than `max_bytes`.
inline std::string gunzip(std::string_view compressed, const std::string& source,
                          std::size_t max_bytes = default_max_input_bytes) {
  if (!is_gzip(compressed)) throw input_error(source, "is not gzip data (no gzip magic number)");
  detail::Inflater inflater;
  z_stream& z = inflater.stream();
  std::string out;
  std::string chunk(std::size_t{1} << 16, '\0');
  std::size_t offset = 0;  // of the next input byte not yet handed to zlib
  for (;;) {
    if (z.avail_in == 0 && offset < compressed.size()) {
      const std::size_t n = std::min<std::size_t>(compressed.size() - offset, UINT_MAX);
      // zlib's interface takes non-const input but never writes it
      z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data() + offset));
      z.avail_in = static_cast<uInt>(n);
      offset += n;
    }
    z.next_out = reinterpret_cast<Bytef*>(chunk.data());
    z.avail_out = static_cast<uInt>(chunk.size());
    const int code = inflate(&z, Z_NO_FLUSH);
    const std::size_t produced = chunk.size() - z.avail_out;
    if (out.size() + produced > max_bytes) {
      throw input_error(
          source, "decompresses to more than the " + byte_count(max_bytes) + " an input may have");
    }
    out.append(chunk.data(), produced);
    if (code == Z_STREAM_END) {
      const std::size_t rest_at = offset - z.avail_in;
      const std::string_view rest = compressed.substr(rest_at);
      if (rest.empty()) return out;
      if (is_gzip(rest)) {  // the next member
        if (inflateReset(&z) != Z_OK) throw run_error("zlib cannot restart inflating");
        continue;
      }
      if (rest.find_first_not_of('\0') == std::string_view::npos) return out;
      throw input_error(source, "has " + std::to_string(rest.size()) +
                                    " bytes after the end of its gzip data, which are not gzip");
    }
    if (code == Z_BUF_ERROR && z.avail_in == 0 && offset == compressed.size()) {
      throw input_error(source, "is a truncated gzip file (its data end before the gzip stream)");
    }
    if (code != Z_OK && code != Z_BUF_ERROR) {
      throw input_error(source, "could not be decompressed: " + detail::inflate_reason(code, z));
    }
  }
}

/// Reads the whole of `path`, decompressing it when it is gzip-compressed (by its first bytes,
/// not its name); `max_bytes` bounds both the file and its decompressed contents.
inline std::string read_file_decompressed(const std::string& path,
                                          std::size_t max_bytes = default_max_input_bytes) {
  std::string bytes = read_file(path, max_bytes);
  if (!is_gzip(bytes)) return bytes;
  return gunzip(bytes, path, max_bytes);
}

}  // namespace gapstiff::io
