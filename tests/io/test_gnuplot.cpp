// gnuplot: string literals that gnuplot itself reads back as the exact text (quotes, line
// breaks, backslashes, control characters), pictures rendered from standard output, and a
// failing or missing gnuplot reported by name; a picture staged with its script (or the script
// alone without gnuplot).
#include <stdlib.h>

#include <catch2/catch.hpp>
#include <gapstiff/io/gnuplot.hpp>
#include <gapstiff/io/output_set.hpp>
#include <gapstiff/io/picture.hpp>
#include <string>
#include <vector>

using Catch::Contains;
using Catch::StartsWith;
using namespace gapstiff::io;

TEST_CASE("gnuplot string literals", "[io][gnuplot]") {
  CHECK(gnuplot_string("fit.svg") == "'fit.svg'");
  CHECK(gnuplot_string("O'Brien") == "'O''Brien'");
  CHECK(gnuplot_string("back\\slash") == "'back\\slash'");
  CHECK(gnuplot_string("a\nb\"c") == "\"a\\nb\\\"c\"");
  CHECK(gnuplot_string("\x01") == "\"\\001\"");
  CHECK(gnuplot_set_output("") == "set output\n");
  CHECK(gnuplot_set_output("a b.svg") == "set output 'a b.svg'\n");
  if (!gnuplot_available()) {
    WARN("gnuplot not found: the literals are not read back by gnuplot");
    return;
  }
  // gnuplot prints each literal back (to its standard error): the text, exactly.
  for (const std::string text : {"plain", "O'Brien", "a'b;c d", "line\nbreak", "tab\there",
                                 "back\\slash", "quote\"d", "ctl\x01x", "\\n literal"}) {
    ProgramOptions o;
    o.input = "print " + gnuplot_string(text) + "\n";
    const auto run = run_program({gnuplot_program(), "/dev/stdin"}, o);
    CAPTURE(text);
    REQUIRE(run.ok());
    CHECK(run.error == text + "\n");
  }
}

TEST_CASE("a picture is rendered from gnuplot's standard output", "[io][gnuplot]") {
  if (!gnuplot_available()) {
    WARN("gnuplot not found: not rendered");
    return;
  }
  const std::string svg = render_gnuplot(
      "set terminal svg\n" + gnuplot_set_output("") + "plot x\nunset output\n", "t.svg");
  CHECK_THAT(svg, StartsWith("<?xml"));
  CHECK_THAT(svg, Contains("</svg>"));
  CHECK_THROWS_WITH(render_gnuplot("set terminal svg\nplot x\nnot_a_command\n", "bad.svg"),
                    StartsWith("gnuplot failed to draw 'bad.svg' (exit status 1: "
                               "\"/dev/stdin\" line 3: invalid command)"));
  CHECK_THROWS_WITH(render_gnuplot("set terminal svg\n", "empty.svg"),
                    Contains("gnuplot failed to draw 'empty.svg'"));
}

TEST_CASE("a missing gnuplot is named with what to do", "[io][gnuplot]") {
  const char* old = std::getenv("GAPSTIFF_GNUPLOT");
  const std::string saved = old != nullptr ? old : "";
  ::setenv("GAPSTIFF_GNUPLOT", "/nonexistent/gnuplot", 1);
  CHECK(gnuplot_program() == "/nonexistent/gnuplot");
  CHECK_FALSE(gnuplot_available());
  CHECK_THROWS_WITH(render_gnuplot("plot x\n", "fit.svg"),
                    "cannot draw 'fit.svg': gnuplot (/nonexistent/gnuplot) not started: No such "
                    "file or directory; install it (Debian: apt-get install gnuplot-nox) or set "
                    "GAPSTIFF_GNUPLOT to its path");
  if (old != nullptr) {
    ::setenv("GAPSTIFF_GNUPLOT", saved.c_str(), 1);
  } else {
    ::unsetenv("GAPSTIFF_GNUPLOT");
  }
}

TEST_CASE("a picture's format is its extension", "[io][picture]") {
  CHECK(picture_format_of("a.svg") == PictureFormat::svg);
  CHECK(picture_format_of("dir.png/A.PNG") == PictureFormat::png);
  CHECK_FALSE(picture_format_of("a.pdf").has_value());
  CHECK_FALSE(picture_format_of("svg").has_value());
  CHECK_THROWS_WITH(
      picture_format("a.pdf", "--plot"),
      "--plot: error: 'a.pdf': unknown picture format (use a .svg or .png file name)");
  CHECK(gnuplot_datablock("D", "1 2\n3 4") == "$D << EOD\n1 2\n3 4\nEOD\n");
}

TEST_CASE("a picture is staged with its script, and without gnuplot the script alone",
          "[io][picture]") {
  const auto script = [](const std::string& to) {
    return "set terminal svg\n" + gnuplot_set_output(to) + "plot x\n";
  };
  const char* old = std::getenv("GAPSTIFF_GNUPLOT");
  const std::string saved = old != nullptr ? old : "";
  ::setenv("GAPSTIFF_GNUPLOT", "/nonexistent/gnuplot", 1);
  OutputSet missing;
  const PictureOutcome none = stage_picture(missing, "p.svg", script);
  if (old != nullptr) {
    ::setenv("GAPSTIFF_GNUPLOT", saved.c_str(), 1);
  } else {
    ::unsetenv("GAPSTIFF_GNUPLOT");
  }
  CHECK_FALSE(none.drawn);
  CHECK(missing.paths() == std::vector<std::string>{"p.svg.gp"});
  CHECK(none.message ==
        "gnuplot (/nonexistent/gnuplot) not found: the picture p.svg was NOT drawn; its data and "
        "script are in p.svg.gp: run `gnuplot p.svg.gp` once gnuplot is installed");
  if (!gnuplot_available()) {
    WARN("gnuplot not found: no picture drawn");
    return;
  }
  OutputSet found;
  const PictureOutcome drawn = stage_picture(found, "p.svg", script);
  CHECK(drawn.drawn);
  CHECK(found.paths() == std::vector<std::string>{"p.svg.gp", "p.svg"});
}
