// gnuplot: string literals that gnuplot itself reads back as the exact text (quotes, line
// breaks, backslashes, control characters), pictures rendered from standard output, and a
// failing or missing gnuplot reported by name.
#include <stdlib.h>

#include <catch2/catch.hpp>
#include <gapstiff/io/gnuplot.hpp>
#include <string>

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
