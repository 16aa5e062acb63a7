/// @file
/// Output paths checked before any work is done: the refusal of an output that would replace an
/// input, or another output, and of one that cannot be a file (a folder, a folder that does not
/// exist). Files are compared by what they are, not by how they are spelled: an existing file by
/// its device and inode (so `./a.csv`, a hard link or a symbolic link to the input all count), a
/// file still to be made by its folder's device and inode and its name.
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gapstiff/errors.hpp"

namespace gapstiff::io {

/// A file named on the command line: what it is for ("--json", "the input") and its path.
struct NamedPath {
  std::string role;
  std::string path;
};

namespace detail {

/// The identity of a path: its device and inode when it exists, else its folder's and its name.
struct FileIdentity {
  dev_t device = 0;
  ino_t inode = 0;
  std::string name{};  ///< empty for an existing file

  [[nodiscard]] bool operator==(const FileIdentity& o) const {
    return device == o.device && inode == o.inode && name == o.name;
  }
};

/// The folder of `path` ("." for a bare name).
inline std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}

/// The identity of `path`, or nothing when it cannot be told (then writing or reading it will
/// report the system's reason by name).
inline std::optional<FileIdentity> identity(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) return FileIdentity{st.st_dev, st.st_ino, {}};
  const auto slash = path.find_last_of('/');
  const std::string folder = folder_of(path);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  if (name.empty() || ::stat(folder.c_str(), &st) != 0) return std::nullopt;
  return FileIdentity{st.st_dev, st.st_ino, name};
}

}  // namespace detail

/// Throws input_error (source: the output's role) when an output is the same file as an input or
/// as an earlier output, naming both, e.g. "--json: error: 'a.csv' is the same file as the input
/// 'a.csv': the run would replace it". Outputs with an empty path are skipped (not asked for).
inline void refuse_overlapping_files(const std::vector<NamedPath>& inputs,
                                     const std::vector<NamedPath>& outputs) {
  std::vector<std::pair<const NamedPath*, detail::FileIdentity>> seen;
  for (const NamedPath& in : inputs) {
    if (auto id = detail::identity(in.path)) seen.emplace_back(&in, *id);
  }
  const std::size_t input_count = seen.size();
  for (const NamedPath& out : outputs) {
    if (out.path.empty()) continue;
    const auto id = detail::identity(out.path);
    if (!id) continue;
    for (std::size_t k = 0; k < seen.size(); ++k) {
      if (!(seen[k].second == *id)) continue;
      const NamedPath& other = *seen[k].first;
      throw input_error(out.role, "'" + out.path + "' is the same file as " + other.role + " '" +
                                      other.path + "'" +
                                      (k < input_count ? ": the run would replace its input"
                                                       : ": two outputs cannot share a file"));
    }
    seen.emplace_back(&out, *id);
  }
}

/// Throws input_error (source: the output's role) when an output cannot be a file: it is a
/// folder, its folder does not exist or is not a folder, or its folder cannot be written, e.g.
/// "--residuals: error: 'out' is a folder; an output must be a file". Empty paths are skipped.
inline void refuse_unwritable_outputs(const std::vector<NamedPath>& outputs) {
  for (const NamedPath& out : outputs) {
    if (out.path.empty()) continue;
    struct stat st {};
    if (out.path.back() == '/' || (::stat(out.path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))) {
      throw input_error(out.role, "'" + out.path + "' is a folder; an output must be a file");
    }
    const std::string folder = detail::folder_of(out.path);
    if (::stat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
      throw input_error(out.role, "'" + out.path + "': the folder '" + folder +
                                      "' does not exist (create it first)");
    }
    if (::access(folder.c_str(), W_OK) != 0) {
      throw input_error(out.role, "'" + out.path + "': cannot write into the folder '" + folder +
                                      "' (" + std::strerror(errno) + ")");
    }
  }
}

/// Both checks: refuse_unwritable_outputs, then refuse_overlapping_files.
inline void check_output_paths(const std::vector<NamedPath>& inputs,
                               const std::vector<NamedPath>& outputs) {
  refuse_unwritable_outputs(outputs);
  refuse_overlapping_files(inputs, outputs);
}

}  // namespace gapstiff::io
