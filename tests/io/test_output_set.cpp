// Several outputs of one run: all of them in place after commit(), none of them (and no
// temporary file) when any one cannot be written; a staged file never published leaves nothing.
#include <catch2/catch.hpp>
#include <gapstiff/io/output_set.hpp>
#include <string>

#include "temp_dir.hpp"

using gapstiff::io::OutputSet;
using gapstiff::io::StagedFile;

TEST_CASE("an output set commits every file with its exact contents", "[io][output-set]") {
  const gapstiff_test::TempDir dir;
  gapstiff_test::write_bytes(dir / "b.csv", "previous b\n");
  OutputSet set;
  CHECK(set.empty());
  set.add(dir / "a.json", "{}\n");
  set.add(dir / "b.csv", std::string("x,y\n1,2\n\0end", 13));
  set.add(dir / "c.svg", "");
  CHECK(set.paths() == std::vector<std::string>{dir / "a.json", dir / "b.csv", dir / "c.svg"});
  CHECK(gapstiff_test::read_bytes(dir / "b.csv") == "previous b\n");  // nothing before commit
  set.commit();
  CHECK(gapstiff_test::read_bytes(dir / "a.json") == "{}\n");
  CHECK(gapstiff_test::read_bytes(dir / "b.csv") == std::string("x,y\n1,2\n\0end", 13));
  CHECK(gapstiff_test::read_bytes(dir / "c.svg").empty());
  CHECK(dir.names() == std::vector<std::string>{"a.json", "b.csv", "c.svg"});
}

TEST_CASE("one output that cannot be written leaves every destination as it was",
          "[io][output-set]") {
  const gapstiff_test::TempDir dir;
  gapstiff_test::write_bytes(dir / "a.json", "the previous a\n");
  for (int place = 0; place < 3; ++place) {
    OutputSet set;
    const std::string bad = dir / "no-such-folder/x.csv";
    for (int k = 0; k < 3; ++k) {
      if (k == place) {
        set.add(bad, "x");
      } else {
        set.add(dir / ("out" + std::to_string(k)), "new");
      }
    }
    set.add(dir / "a.json", "new a\n");
    CAPTURE(place);
    CHECK_THROWS_WITH(set.commit(), "cannot create a temporary file for '" + bad +
                                        "': No such file or directory");
    CHECK(dir.names() == std::vector<std::string>{"a.json"});  // no output, no temporary
    CHECK(gapstiff_test::read_bytes(dir / "a.json") == "the previous a\n");
  }
}

TEST_CASE("a staged file not published removes its temporary", "[io][output-set]") {
  const gapstiff_test::TempDir dir;
  {
    StagedFile s(dir / "never.csv", "contents");
    s.name();  // even with a name
    CHECK(dir.names().size() == 1);
    CHECK(dir.names().front().rfind("never.csv.tmp-", 0) == 0);
  }
  CHECK(dir.names().empty());
  {
    StagedFile s(dir / "kept.csv", "contents");
    StagedFile moved(std::move(s));
    moved.publish();
    moved.publish();  // once is enough; again is a no-op
  }
  CHECK(dir.names() == std::vector<std::string>{"kept.csv"});
  CHECK(gapstiff_test::read_bytes(dir / "kept.csv") == "contents");
}
