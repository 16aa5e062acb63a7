/// @file
/// A series run on disk, as gapstiff-dem-series does it: the cases of one shard (`k/N`: the
/// cases i with i % N == k - 1), each written atomically to <parts>/<case>.csv when it finishes
/// (a rerun skips finished cases), the fine matrices prepared once and shared through checkpoints
/// in the parts folder (a shard preparing one holds <checkpoint>.lock; the others wait for its
/// result), and the merge of the finished parts into one CSV (series_table.hpp reads each part
/// back, so a part of another layout is refused rather than mixed in).
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "gapstiff/dem/checkpoint.hpp"
#include "gapstiff/dem/series.hpp"
#include "gapstiff/dem/series_table.hpp"
#include "gapstiff/dem/specimen.hpp"
#include "gapstiff/dem/state.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/io/atomic_file.hpp"
#include "gapstiff/io/file_lock.hpp"
#include "gapstiff/io/read_file.hpp"

namespace gapstiff::dem {

/// One shard of a series: k of N (1 <= k <= N).
struct Shard {
  int k = 1, n = 1;

  /// "k/N"; input_error naming `source` when it is not that.
  static Shard parse(const std::string& text, const std::string& source = "shard") {
    const auto slash = text.find('/');
    Shard s;
    std::size_t used_k = 0, used_n = 0;
    try {
      if (slash == std::string::npos) throw std::invalid_argument("no slash");
      s.k = std::stoi(text.substr(0, slash), &used_k);
      s.n = std::stoi(text.substr(slash + 1), &used_n);
    } catch (const std::exception&) {
      throw input_error(source, "expected k/N, got '" + text + "'");
    }
    if (used_k != slash || used_n != text.size() - slash - 1)
      throw input_error(source, "expected k/N, got '" + text + "'");
    if (s.n < 1 || s.k < 1 || s.k > s.n) throw input_error(source, "need 1 <= k <= N, got " + text);
    return s;
  }
  /// Whether case number i (in the selection's order) is this shard's.
  [[nodiscard]] bool owns(std::size_t i) const {
    return static_cast<int>(i % static_cast<std::size_t>(n)) == k - 1;
  }
};

/// This shard's cases, ordered so that shards start on different matrices (dense, medium, loose
/// rotated by the shard number) and prepare them in parallel.
inline std::vector<CaseSpec> shard_cases(const std::vector<CaseSpec>& selected, Shard shard) {
  std::vector<CaseSpec> mine;
  for (std::size_t i = 0; i < selected.size(); ++i)
    if (shard.owns(i)) mine.push_back(selected[i]);
  const std::vector<std::string> order{"dense", "medium", "loose"};
  auto rank = [&](const CaseSpec& c) {
    const auto pos = std::find(order.begin(), order.end(), c.matrix) - order.begin();
    return (pos - (shard.k - 1) % 3 + 3) % 3;
  };
  std::stable_sort(mine.begin(), mine.end(),
                   [&](const CaseSpec& a, const CaseSpec& b) { return rank(a) < rank(b); });
  return mine;
}

/// Everything a series run needs besides the cases.
struct SeriesSettings {
  std::size_t fines = 2000;  ///< initial fines of each matrix
  std::uint64_t seed = 1;
  bool target_e = false;  ///< prepare each matrix to the paper's e (secant search over mu_prep)
  std::map<std::string, MatrixSpec> matrices = default_matrices();
  ProtocolSettings protocol;
  ProbeSettings probes;
  std::string command;  ///< the command line, recorded in the files' comments
};

/// The part file of a case.
inline std::filesystem::path part_path(const std::filesystem::path& parts, const CaseSpec& c) {
  return parts / (c.name + ".csv");
}

/// The most bytes of one series file (a part or a merged table: about 1 kB per state).
inline constexpr std::size_t max_series_file_bytes = std::size_t{64} << 20;

/// The whole file at `path` (input_error when it cannot be read or passes
/// max_series_file_bytes).
inline std::string read_series_file(const std::filesystem::path& path) {
  return io::read_file(path.string(), max_series_file_bytes);
}

/// The fine matrices of a series, each prepared once per (density, fines, seed, mu_prep or target
/// e) and kept as a checkpoint in the parts folder, where other shards and reruns load it.
class MatrixCache {
 public:
  using Log = std::function<void(const std::string&)>;

  MatrixCache(std::filesystem::path parts, SeriesSettings settings, Log log = {})
      : parts_(std::move(parts)), settings_(std::move(settings)), log_(std::move(log)) {}

  /// The checkpoint of a matrix density.
  [[nodiscard]] std::filesystem::path checkpoint_path(const std::string& matrix) const {
    const MatrixSpec& ms = settings_.matrices.at(matrix);
    std::ostringstream key;
    key << "matrix-" << matrix << "-n" << settings_.fines << "-seed" << settings_.seed << "-"
        << (settings_.target_e ? "e" + std::to_string(ms.paper_e50)
                               : "mu" + std::to_string(ms.mu_prep))
        << ".ckpt";
    return parts_ / key.str();
  }

  /// Whether another process is preparing the matrix now: its lock is there and its checkpoint
  /// not yet (a lock whose owner is gone counts too until get() breaks it).
  [[nodiscard]] bool preparing_elsewhere(const std::string& matrix) const {
    if (cache_.count(matrix) != 0) return false;
    const std::filesystem::path ck = checkpoint_path(matrix);
    return !std::filesystem::exists(ck) && std::filesystem::exists(ck.string() + ".lock");
  }

  /// The matrix, from memory, from its checkpoint, or prepared now (and checkpointed).
  const FinesSpecimen& get(const std::string& matrix) {
    auto it = cache_.find(matrix);
    if (it == cache_.end()) it = cache_.emplace(matrix, load_or_prepare(matrix)).first;
    return it->second;
  }

 private:
  void log(const std::string& line) const {
    if (log_) log_(line);
  }

  /// Waits while another process prepares the checkpoint (it holds <checkpoint>.lock, which
  /// records its pid: a lock whose owner is gone is broken, io/file_lock.hpp); returns the lock
  /// when this process took it (and must prepare), nothing when the checkpoint exists.
  [[nodiscard]] std::optional<io::FileLock> take_lock_or_wait(const std::filesystem::path& ck,
                                                              const std::string& matrix) const {
    const std::string lock = ck.string() + ".lock";
    std::string logged;  // the wait is logged once per owner
    for (;;) {
      if (std::filesystem::exists(ck)) return std::nullopt;
      if (auto held = io::FileLock::try_take(lock)) {
        if (!std::filesystem::exists(ck)) return held;
        return std::nullopt;  // made by the previous owner just before it released the lock
      }
      const auto owner = io::FileLock::owner_of(lock);
      std::string waiting = "matrix ";
      waiting += matrix;
      waiting += ": waiting for another shard (";
      waiting += lock;
      if (owner) {
        waiting += ", pid ";
        waiting += std::to_string(owner->pid);
        waiting += " on ";
        waiting += owner->host;
      }
      waiting += ')';
      if (waiting != logged) log(waiting);
      logged = waiting;
      std::this_thread::sleep_for(std::chrono::seconds(5));
    }
  }

  [[nodiscard]] FinesSpecimen load_or_prepare(const std::string& matrix) const {
    const MatrixSpec& ms = settings_.matrices.at(matrix);
    const std::filesystem::path ck = checkpoint_path(matrix);
    std::optional<io::FileLock> lock = take_lock_or_wait(ck, matrix);
    FinesSpecimen f;
    if (std::filesystem::exists(ck)) {
      f.sim = load_checkpoint(ck.string());
      f.mu_prep = f.sim.material.friction;
      f.void_ratio = phase_volumes(f.sim).void_ratio();
      f.equilibrium.converged = true;
      std::ostringstream m;
      m << "matrix " << matrix << ": loaded " << ck.string() << " (mu_prep " << f.mu_prep << ", e "
        << f.void_ratio << ")";
      log(m.str());
      return f;
    }
    log("matrix " + matrix + ": preparing " + std::to_string(settings_.fines) + " fines (" +
        (settings_.target_e ? "target e = " + std::to_string(ms.paper_e50)
                            : "mu_prep = " + std::to_string(ms.mu_prep)) +
        ")");
    const ProtocolSettings& ps = settings_.protocol;
    f = settings_.target_e
            ? prepare_fines_to_void_ratio(settings_.fines, ms.paper_e50, ps, settings_.seed)
            : prepare_fines(settings_.fines, ms.mu_prep, ps, settings_.seed);
    if (!f.equilibrium.converged) {
      std::ostringstream m;
      m << "warning: matrix " << matrix << " did not reach the equilibrium tolerance ("
        << f.equilibrium.unbalanced << ")";
      log(m.str());
    }
    save_checkpoint(f.sim, ck.string());
    if (lock) lock->release();
    return f;
  }

  std::filesystem::path parts_;
  SeriesSettings settings_;
  Log log_;
  std::map<std::string, FinesSpecimen> cache_;
};

/// The text of a case's part file: two comment lines (the case and seed, the command), the
/// header and one row per state.
inline std::string series_part_text(const CaseSpec& c, const SeriesSettings& s, double mu_prep,
                                    const std::vector<StateResult>& states) {
  std::ostringstream part;
  part << "# case " << c.name << " seed " << s.seed << "\n# command: " << s.command << "\n"
       << series_header() << "\n";
  for (std::size_t k = 0; k < states.size(); ++k)
    part << series_row({c, s.fines, s.seed, mu_prep, s.protocol.density_scale,
                        s.protocol.probe_strain, states[k], k})
         << "\n";
  return part.str();
}

/// The cases without a part file yet (all of them with `force`), in order; `skipped` is called
/// with each case left out and its file.
template <class Skipped>
std::vector<CaseSpec> pending_cases(const std::vector<CaseSpec>& cases,
                                    const std::filesystem::path& parts, bool force,
                                    Skipped&& skipped) {
  std::vector<CaseSpec> todo;
  for (const auto& c : cases) {
    if (!force && std::filesystem::exists(part_path(parts, c))) {
      skipped(c, part_path(parts, c));
      continue;
    }
    todo.push_back(c);
  }
  return todo;
}

/// Runs the cases, each on its matrix from `matrices`, writing each case's part file when it
/// finishes: in order, except that a case whose matrix another shard is preparing waits until no
/// other case can run (so shards that share matrices work side by side instead of waiting).
/// `on_state(case number in todo, case, state)` follows every state; a case whose run fails
/// (gapstiff::run_error) loses only itself: `on_failure(case, message)`, and the count of failed
/// cases is returned.
template <class OnState, class OnFailure>
std::size_t run_series_cases(const std::vector<CaseSpec>& todo, const SeriesSettings& s,
                             const std::filesystem::path& parts, MatrixCache& matrices,
                             OnState&& on_state, OnFailure&& on_failure) {
  std::filesystem::create_directories(parts);
  std::size_t failed = 0;
  std::vector<char> done(todo.size(), 0);
  for (std::size_t n = 0; n < todo.size(); ++n) {
    std::size_t ci = 0;
    while (done[ci]) ++ci;  // the first case left: it waits if no other can run now
    for (std::size_t k = ci; k < todo.size(); ++k)
      if (!done[k] && !matrices.preparing_elsewhere(todo[k].matrix)) {
        ci = k;
        break;
      }
    done[ci] = 1;
    const CaseSpec& c = todo[ci];
    const FinesSpecimen& m = matrices.get(c.matrix);
    try {
      const std::vector<StateResult> states =
          run_case(c, m, s.protocol, s.probes, s.seed,
                   [&](const StateResult& state) { on_state(ci, c, state); });
      io::write_file_atomically(part_path(parts, c).string(),
                                series_part_text(c, s, m.mu_prep, states));
    } catch (const run_error& e) {
      ++failed;
      on_failure(c, std::string(e.what()));
    }
  }
  return failed;
}

/// The merged file's totals as one comment line: the steps of each stage over all rows (each
/// matrix counted once) and the rows' wall times summed (the process time of the states; shards
/// run side by side, so the run's wall time is shorter). Rows of the earlier layout (no steps)
/// count as zero steps.
inline std::string series_totals_comment(const std::vector<SeriesTable>& tables) {
  const auto column = series_column_index;
  const std::size_t stages[] = {column("steps_insertion"), column("steps_reequilibration"),
                                column("steps_servo"), column("steps_settle"),
                                column("steps_probe")};
  std::uint64_t sums[5] = {0, 0, 0, 0, 0}, matrices = 0;
  double wall = 0.0;
  std::set<std::string> matrix_seen;
  const std::size_t i_matrix = column("matrix"), i_steps_matrix = column("steps_matrix"),
                    i_wall = column("wall_s");
  auto count = [](const std::string& f) -> std::uint64_t { return f.empty() ? 0 : std::stoull(f); };
  for (const auto& t : tables)
    for (const auto& row : t.rows) {
      for (std::size_t k = 0; k < 5; ++k) sums[k] += count(row.at(stages[k]));
      if (matrix_seen.insert(row.at(i_matrix)).second) matrices += count(row.at(i_steps_matrix));
      wall += std::stod(row.at(i_wall));
    }
  std::ostringstream o;
  o << "# steps over all rows: matrix " << matrices << " (" << matrix_seen.size()
    << (matrix_seen.size() == 1 ? " matrix" : " matrices") << "), insertion " << sums[0]
    << ", re-equilibration " << sums[1] << ", servo " << sums[2] << ", settle " << sums[3]
    << ", probe " << sums[4] << "; the rows' wall_s summed " << std::fixed << std::setprecision(0)
    << wall << " s (process time of the states, matrices "
    << "not included)";
  return o.str();
}

/// What a merge found: rows written and cases without a part file.
struct MergeResult {
  std::size_t rows = 0, missing = 0;
};

/// Merges the part files of the selected cases (in the selection's order) into `out`,
/// atomically: a header of comments (the merging command, seed, fines, date, material, and the
/// commands that made the parts), the table's header and every part's rows. Every part is read
/// and checked (read_series_csv) before `out` is written; a merge that finds no part at all is
/// refused (input_error naming the parts folder) and leaves `out` as it was.
inline MergeResult merge_series_parts(const std::vector<CaseSpec>& selected,
                                      const std::filesystem::path& parts, const std::string& out,
                                      const SeriesSettings& s) {
  std::vector<SeriesTable> tables;
  std::set<std::string> made_by;
  MergeResult result;
  for (const auto& c : selected) {
    const auto f = part_path(parts, c);
    if (!std::filesystem::exists(f)) {
      ++result.missing;
      continue;
    }
    tables.push_back(read_series_csv(read_series_file(f), f.string()));
    for (const auto& line : tables.back().comments)
      if (line.rfind("# command: ", 0) == 0) made_by.insert(line.substr(11));
  }
  if (tables.empty()) {
    throw input_error(parts.string(), "holds none of the " + std::to_string(selected.size()) +
                                          " selected cases' part files (e.g. '" +
                                          part_path(parts, selected.front()).filename().string() +
                                          "'): nothing to merge, '" + out + "' is left as it was");
  }
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  const Material& mat = s.protocol.material;
  std::ostringstream o;
  o << "# gapstiff-dem-series: the paper's Table 1 regenerated with the gapstiff DEM kernel\n"
    << "# merged by: " << s.command << "\n# seed: " << s.seed << "  initial fines: " << s.fines
    << "  merged: " << date << "\n"
    << "# material: M = " << mat.shear_modulus << " Pa, nu = " << mat.poisson
    << ", rho = " << mat.density << " kg/m3 x density_scale " << s.protocol.density_scale
    << "; probe friction " << mat.friction << "\n";
  for (const auto& m : made_by) o << "# made by: " << m << "\n";
  o << series_totals_comment(tables) << "\n";
  o << series_header() << "\n";
  for (const auto& t : tables)
    for (const auto& row : t.rows) {
      o << series_row(row) << "\n";
      ++result.rows;
    }
  io::write_file_atomically(out, o.str());
  return result;
}

}  // namespace gapstiff::dem
