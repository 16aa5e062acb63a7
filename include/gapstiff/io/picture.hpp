/// @file
/// The one way a program writes a picture: a self-contained gnuplot script (its data in
/// datablocks) beside the picture as PICTURE.gp, and the picture gnuplot draws from that script
/// (gnuplot.hpp: no shell, the picture read from gnuplot's standard output). Both are staged in
/// the run's OutputSet, so they are written with the run's other outputs, all or none. Without
/// gnuplot the script alone is written (the data and how to draw them) and the caller says so.
#pragma once

#include <algorithm>
#include <cctype>
#include <optional>
#include <string>
#include <string_view>

#include "gapstiff/errors.hpp"
#include "gapstiff/io/gnuplot.hpp"
#include "gapstiff/io/output_set.hpp"

namespace gapstiff::io {

enum class PictureFormat { svg, png };

/// The format from a file name's extension (.svg or .png, any case), or nothing.
inline std::optional<PictureFormat> picture_format_of(const std::string& path) {
  auto ends = [&](std::string_view ext) {
    if (path.size() < ext.size()) return false;
    std::string tail = path.substr(path.size() - ext.size());
    std::transform(tail.begin(), tail.end(), tail.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return tail == ext;
  };
  if (ends(".svg")) return PictureFormat::svg;
  if (ends(".png")) return PictureFormat::png;
  return std::nullopt;
}

/// The format from a file name's extension, or throws input_error naming `option` and the file.
inline PictureFormat picture_format(const std::string& path, const std::string& option = "") {
  if (const auto f = picture_format_of(path)) return *f;
  const std::string why = "unknown picture format (use a .svg or .png file name)";
  if (option.empty()) throw input_error(path, why);
  throw input_error(option, "'" + path + "': " + why);
}

/// Where the picture's script (with its data) goes: PICTURE.gp.
inline std::string picture_script_path(const std::string& path) { return path + ".gp"; }

/// The terminal line for a picture of width x height (SVG units; a PNG has 1.5 x the pixels and
/// the font scaled with them), white background, enhanced text (sub/superscripts).
inline std::string gnuplot_terminal(PictureFormat format, int width, int height, int font_size) {
  if (format == PictureFormat::svg) {
    return "set terminal svg size " + std::to_string(width) + "," + std::to_string(height) +
           " dynamic enhanced font 'Helvetica," + std::to_string(font_size) +
           "' background rgb 'white'\n";
  }
  return "set terminal pngcairo size " + std::to_string(width * 3 / 2) + "," +
         std::to_string(height * 3 / 2) + " enhanced font 'Helvetica," +
         std::to_string(font_size * 3 / 2) + "' background rgb 'white'\n";
}

/// A gnuplot datablock $name holding `lines` (each ending in a newline).
inline std::string gnuplot_datablock(std::string_view name, std::string_view lines) {
  std::string s = "$" + std::string(name) + " << EOD\n";
  s += lines;
  if (!lines.empty() && lines.back() != '\n') s += '\n';
  return s + "EOD\n";
}

/// What stage_picture did, and the line that tells the user.
struct PictureOutcome {
  bool drawn = false;
  std::string message;
};

/// Stages PICTURE.gp (script(path): the script that draws into `path` when run by hand) and,
/// where gnuplot runs, the picture drawn from script("") (to gnuplot's standard output). Throws
/// output_error naming `path` when gnuplot runs but fails.
template <class Script>
PictureOutcome stage_picture(OutputSet& outputs, const std::string& path, Script&& script) {
  const std::string gp = picture_script_path(path);
  outputs.add(gp, script(path));
  PictureOutcome out;
  if (!gnuplot_available()) {
    out.message = "gnuplot (" + gnuplot_program() + ") not found: the picture " + path +
                  " was NOT drawn; its data and script are in " + gp + ": run `gnuplot " + gp +
                  "` once gnuplot is installed";
    return out;
  }
  outputs.add(path, render_gnuplot(script(std::string()), path));
  out.drawn = true;
  out.message = "picture: " + path + " (its data and gnuplot script: " + gp + ")";
  return out;
}

}  // namespace gapstiff::io
