// The CSV tokenizer used by the example programs: quoting, line ends, comments, BOM, and the
// errors that name file, line and column.
#include <catch2/catch.hpp>
#include <gapstiff/io/csv.hpp>

using gapstiff::io::parse_csv;
using gapstiff::io::parse_number;

TEST_CASE("CSV: header, rows, quotes, CRLF, comments and a BOM", "[io][csv]") {
  const auto t = parse_csv(
      "\xEF\xBB\xBF# made by hand\r\n e , \"psi_a\",label\r\n0.5,0.1,\"a, \"\"quoted\"\" "
      "label\"\r\n"
      "\r\n# another comment\n0.6 ,0.2,plain\n",
      "t.csv");
  REQUIRE(t.header == std::vector<std::string>{"e", "psi_a", "label"});
  REQUIRE(t.header_line == 2);
  REQUIRE(t.rows.size() == 2);
  CHECK(t.rows[0].fields[2] == "a, \"quoted\" label");
  CHECK(t.rows[0].line == 3);
  CHECK(t.rows[1].line == 6);
  CHECK(parse_number(t, t.rows[1], 0) == 0.6);
  CHECK(t.column("psi_a") == 1);
  CHECK(t.column("nope") == -1);
}

TEST_CASE("CSV: every malformed input names file, line and column", "[io][csv][errors]") {
  CHECK_THROWS_WITH(parse_csv("", "f.csv"), "f.csv: error: empty file: expected a header row");
  CHECK_THROWS_WITH(parse_csv("# only a comment\n", "f.csv"),
                    "f.csv: error: empty file: expected a header row");
  CHECK_THROWS_WITH(parse_csv("e,e\n", "f.csv"), "f.csv:1:2: error: duplicate column 'e'");
  CHECK_THROWS_WITH(parse_csv("e,,x\n", "f.csv"), "f.csv:1:2: error: empty column name");
  CHECK_THROWS_WITH(parse_csv("e,psi_a\n0.5\n", "f.csv"),
                    "f.csv:2: error: expected 2 fields (as the header), found 1");
  CHECK_THROWS_WITH(parse_csv("e,psi_a\n0.5,\"open\n", "f.csv"),
                    "f.csv:2:2: error: unterminated quoted field");
  CHECK_THROWS_WITH(parse_csv("e\n\"0.5\"x\n", "f.csv"),
                    "f.csv:2:1: error: text after the closing quote of a field");
  const auto t = parse_csv("e,psi_a\nabc,nan\n1e999,\n", "f.csv");
  CHECK_THROWS_WITH(parse_number(t, t.rows[0], 0),
                    "f.csv:2:1: error: not a number in column 'e': 'abc'");
  CHECK_THROWS_WITH(parse_number(t, t.rows[0], 1),
                    "f.csv:2:2: error: not a finite number in column 'psi_a': 'nan'");
  CHECK_THROWS_WITH(parse_number(t, t.rows[1], 0),
                    "f.csv:3:1: error: not a finite number in column 'e': '1e999'");
  CHECK_THROWS_WITH(parse_number(t, t.rows[1], 1),
                    "f.csv:3:2: error: empty cell in column 'psi_a'");
  CHECK_THROWS_WITH(gapstiff::io::read_csv("/no/such/file.csv"),
                    Catch::StartsWith("/no/such/file.csv: error: cannot open"));
}
