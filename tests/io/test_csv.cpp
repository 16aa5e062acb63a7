// The one CSV reader: quoting, line ends, comments, a BOM, and every malformed input refused with
// the file, line and character column; whole-cell finite numbers; fields written back exactly.
#include <catch2/catch.hpp>
#include <gapstiff/io/csv.hpp>
#include <string>

using gapstiff::io::csv_field;
using gapstiff::io::csv_quoted;
using gapstiff::io::parse_csv;
using gapstiff::io::parse_number;

TEST_CASE("CSV: header, rows, quotes, CRLF, comments and a BOM", "[io][csv]") {
  const auto t = parse_csv(
      "\xEF\xBB\xBF# made by hand\r\n e , \"psi_a\",label\r\n0.5,0.1,\"a, \"\"quoted\"\" "
      "label\"\r\n"
      "\r\n  # an indented comment\n0.6 ,0.2,plain\n",
      "t.csv");
  REQUIRE(t.names() == std::vector<std::string_view>{"e", "psi_a", "label"});
  REQUIRE(t.header.line() == 2);
  REQUIRE(t.rows.size() == 2);
  CHECK(t.rows[0].cells[2].text == "a, \"quoted\" label");
  CHECK(t.rows[0].cells[2].quoted);
  CHECK(t.rows[0].line() == 3);
  CHECK(t.rows[1].line() == 6);
  CHECK(t.rows[1].cells[1].column == 6);  // character column, after "0.6 ,"
  CHECK(parse_number(t.rows[1].cells[0], t.source, "e") == 0.6);
  CHECK(t.column("psi_a") == 1u);
  CHECK_FALSE(t.column("nope").has_value());
  CHECK(t.header_end_column() == 19);  // after "label", which starts at 14
}

TEST_CASE("CSV: every malformed input names file, line and column", "[io][csv][errors]") {
  CHECK_THROWS_WITH(parse_csv("", "f.csv"), "f.csv:1:1: error: empty file (expected a header row)");
  CHECK_THROWS_WITH(parse_csv("# only a comment\n", "f.csv"),
                    "f.csv:1:1: error: no header row (the file has only comments or blank lines)");
  CHECK_THROWS_WITH(parse_csv("e,e\n1,2\n", "f.csv"),
                    "f.csv:1:3: error: duplicate column 'e' (already given as field 1)");
  CHECK_THROWS_WITH(parse_csv("e,,x\n1,2,3\n", "f.csv"),
                    "f.csv:1:3: error: empty column name in the header");
  CHECK_THROWS_WITH(parse_csv("e,psi_a\n", "f.csv"),
                    "f.csv:2:1: error: header only: no data rows after the header");
  CHECK_THROWS_WITH(parse_csv("e,psi_a\n0.5\n", "f.csv"),
                    "f.csv:2:4: error: expected 2 fields (as in the header), found 1");
  CHECK_THROWS_WITH(parse_csv("e,psi_a\n0.5,1,2\n", "f.csv"),
                    "f.csv:2:7: error: expected 2 fields (as in the header), found 3");
  CHECK_THROWS_WITH(parse_csv("e,psi_a\n0.5,\"open\n", "f.csv"),
                    "f.csv:2:5: error: unterminated quoted field");
  CHECK_THROWS_WITH(parse_csv("e\n\"0.5\"x\n", "f.csv"),
                    "f.csv:2:6: error: unexpected character after the closing quote of a quoted "
                    "field");
  CHECK_THROWS_WITH(parse_csv("e\n0\"5\n", "f.csv"),
                    "f.csv:2:2: error: quote inside an unquoted field (quote the whole field)");
  CHECK_THROWS_WITH(parse_csv("e,x\n0.5\r,1\n", "f.csv"),
                    "f.csv:2:1: error: stray carriage return inside a field");
  const auto t = parse_csv("e,psi_a\nabc,nan\n1e999,\n+2,inf\n", "f.csv");
  CHECK_THROWS_WITH(parse_number(t.rows[0].cells[0], "f.csv", "e"),
                    "f.csv:2:1: error: column 'e': not a number: \"abc\"");
  CHECK_THROWS_WITH(parse_number(t.rows[0].cells[1], "f.csv", "psi_a"),
                    "f.csv:2:5: error: column 'psi_a': not a finite number: \"nan\"");
  CHECK_THROWS_WITH(parse_number(t.rows[1].cells[0], "f.csv", "e"),
                    "f.csv:3:1: error: column 'e': number out of range: \"1e999\"");
  CHECK_THROWS_WITH(parse_number(t.rows[1].cells[1], "f.csv", "psi_a"),
                    "f.csv:3:7: error: column 'psi_a': empty cell");
  CHECK(parse_number(t.rows[2].cells[0], "f.csv", "e") == 2.0);
  CHECK_THROWS_WITH(gapstiff::io::read_csv("/no/such/file.csv"),
                    Catch::StartsWith("/no/such/file.csv: error: cannot open file"));
}

TEST_CASE("CSV fields are written so that the reader reads them back", "[io][csv]") {
  CHECK(csv_field("plain") == "plain");
  CHECK(csv_field("a,b") == "\"a,b\"");
  CHECK(csv_field("say \"hi\"") == "\"say \"\"hi\"\"\"");
  CHECK(csv_quoted("x") == "\"x\"");
  for (const std::string text : {"plain", "a,b", "say \"hi\"", " padded ", "#not a comment",
                                 "two\nlines", "cr\r", "", "\t"}) {
    const auto t =
        parse_csv("first,text\n" + csv_field(text) + "," + csv_field(text) + "\n", "w.csv");
    CAPTURE(text);
    REQUIRE(t.rows.size() == 1);
    CHECK(t.rows[0].cells[0].text == text);
    CHECK(t.rows[0].cells[1].text == text);
  }
}
