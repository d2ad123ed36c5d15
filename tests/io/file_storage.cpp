#include "kintraj/io/file_storage.hpp"

#include <fstream>
#include <functional>
#include <string>

#include <catch2/catch.hpp>

#include "test_support.hpp"

using kintraj::io::check_flow_depth;
using kintraj::io::check_xml_tags;
using kintraj::io::check_yaml_top_level_map;
using kintraj::io::detect_file_storage_format;
using kintraj::io::file_storage_format;
using kintraj::testing_support::temp_dir;

namespace {

/// The text cv::FileStorage writes to a file named `w<ext>` (the format by the extension)
/// when `fill` writes the keys.
std::string written_by_opencv(const std::string& ext, const std::function<void(cv::FileStorage&)>& fill) {
  temp_dir tmp;
  const auto path = tmp / ("w" + ext);
  {
    cv::FileStorage fs(path.string(), cv::FileStorage::WRITE);
    fill(fs);
  }
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("the FileStorage format is told from the first bytes, as OpenCV does", "[io]") {
  CHECK(detect_file_storage_format("%YAML:1.0\n---\na: 1\n") == file_storage_format::yaml);
  CHECK(detect_file_storage_format("\xEF\xBB\xBF%YAML:1.0\n") == file_storage_format::yaml);
  CHECK(detect_file_storage_format("<?xml version=\"1.0\"?>") == file_storage_format::xml);
  CHECK(detect_file_storage_format("{ \"a\": 1 }") == file_storage_format::json);
  CHECK_FALSE(detect_file_storage_format("a: 1\n").has_value());
  CHECK_FALSE(detect_file_storage_format(" %YAML:1.0\n").has_value());
  CHECK_FALSE(detect_file_storage_format("").has_value());
  // The same decision as OpenCV's own: what it refuses, we refuse.
  for (const char* text : {"a: 1\n", " %YAML:1.0\na: 1\n", "<opencv_storage/>"}) {
    cv::FileStorage fs;
    CHECK_THROWS_AS(fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY), cv::Exception);
  }
}

TEST_CASE("the YAML top-level check accepts what OpenCV writes", "[io]") {
  // A map with nested maps and indented sequences, comments, directives, markers.
  CHECK_FALSE(check_yaml_top_level_map("%YAML:1.0\n---\nfx: 525.\nfy: -1.\n").has_value());
  CHECK_FALSE(check_yaml_top_level_map("a: 1\nb:\n   - 1\n   -\n      c: 2\n# comment\n...\n").has_value());
  CHECK_FALSE(check_yaml_top_level_map("  a: 1\n  b:\n    - x\n").has_value());
  CHECK_FALSE(check_yaml_top_level_map("a: 1\r\nb: [ 1, 2 ]\r\n---\nc: 3\n").has_value());
  CHECK_FALSE(check_yaml_top_level_map("").has_value());
  // What a file written by OpenCV itself looks like passes too.
  const std::string text = written_by_opencv(".yml", [](cv::FileStorage& fs) {
    fs << "k" << 1 << "seq" << "[" << 1 << 2 << "]" << "map" << "{" << "list" << "[" << "{" << "x" << 1 << "}" << "]" << "}";
  });
  CHECK_FALSE(check_yaml_top_level_map(text).has_value());
}

TEST_CASE("the YAML top-level check finds what is not one map of keys, with its line", "[io]") {
  auto problem = [](std::string_view text) {
    const auto p = check_yaml_top_level_map(text);
    REQUIRE(p.has_value());
    return *p;
  };
  // The two inputs fuzz_camera found: OpenCV 4.6 loops forever on each.
  CHECK(problem("%YAML:1.\n---f: .\ny: -\n").line == 2);
  CHECK(problem("%YAML:1.\n----d\n-\n").what.find("document marker") != std::string::npos);
  CHECK(problem("a: 1\nb: 2\n- c\n").line == 3);
  CHECK(problem("a: 1\nb: 2\n- c\n").what.find("sequence item") != std::string::npos);
  CHECK(problem("...\n-x\n").line == 2);  // the other way into the same loop
  CHECK(problem("  a: 1\n -\n").what.find("less than the first key (line 1)") != std::string::npos);
  CHECK(problem("  a: 1\nb: 2\n").line == 2);
  CHECK(problem("a: 1\r- b\r").line == 2);  // a lone CR ends a line as well
  CHECK(problem("a: 1\r\nb: 2\r\n- c\r\n").line == 3);  // and CRLF is one line end, not two
  CHECK(problem("a: 1\n\"b\": 2\n").line == 2);
  CHECK(problem("- 1\n- 2\n").line == 1);  // a sequence root
  CHECK(problem("[ 1, 2 ]\n").line == 1);
  CHECK(problem("--- # fine\n---x: 1\n").line == 2);
}

TEST_CASE("the XML tag check accepts what OpenCV writes", "[io]") {
  CHECK_FALSE(check_xml_tags("<?xml version=\"1.0\"?>\n<opencv_storage>\n<fx>525.</fx>\n</opencv_storage>\n").has_value());
  CHECK_FALSE(check_xml_tags("<?xml version = '1.0' ?><a b=\"x>y\" c='\"'/><!-- <a b= --><!x>text > more").has_value());
  CHECK_FALSE(check_xml_tags("").has_value());
  CHECK_FALSE(check_xml_tags("\r\n\t<a\r\n b\t=\n\"1\"\n></a>").has_value());
  // A file written by OpenCV itself (a matrix with its type_id attribute, a sequence, a map).
  const std::string text = written_by_opencv(".xml", [](cv::FileStorage& fs) {
    fs.writeComment("a comment");
    fs << "k" << 1 << "m" << cv::Mat::eye(2, 2, CV_64F) << "seq" << "[" << 1 << "two" << "]" << "map" << "{" << "x" << 1.5 << "}";
  });
  REQUIRE(text.find("type_id=\"opencv-matrix\"") != std::string::npos);
  CHECK_FALSE(check_xml_tags(text).has_value());
}

TEST_CASE("the XML tag check finds unclosed tags and unquoted attributes, with their line", "[io]") {
  auto problem = [](std::string_view text) {
    const auto p = check_xml_tags(text);
    REQUIRE(p.has_value());
    return *p;
  };
  // The inputs fuzz_camera found (CI, 2026-12-23): OpenCV 4.6 reads a null pointer on each.
  CHECK(problem("<?xml on=").what.find("not in quotes") != std::string::npos);
  CHECK(problem("<?xml veiocy=").line == 1);
  CHECK(problem("<?xml version=\"1.0\"?>\n<opencv_storage>\n<a b=\n\n").line == 3);  // the attribute's line
  CHECK(problem("<?xml on =\r\n").what.find("not in quotes") != std::string::npos);
  CHECK(problem("<?xml version=\"1.0\"?>\n<opencv_storage b=").line == 2);
  CHECK(problem("<a b=1>").what.find("not in quotes") != std::string::npos);
  CHECK(problem("<a b>").what.find("without '='") != std::string::npos);
  CHECK(problem("<a b=\"1>").what.find("quote is never closed") != std::string::npos);
  CHECK(problem("<?xml version=\"1.0\"?>\r\n<a").line == 2);
  CHECK(problem("<a>\r<b").what.find("never closed by '>'") != std::string::npos);
  CHECK(problem("<a>\r<b").line == 2);
  CHECK(problem("<a>\n<!-- x").what.find("comment") != std::string::npos);
  CHECK(problem("<!DOCTYPE x").what.find("directive") != std::string::npos);
  CHECK(problem("<a>< b>").what.find("tag name") != std::string::npos);
  CHECK(problem("<a \"b\"=\"1\">").what.find("unexpected '\"'") != std::string::npos);
}

TEST_CASE("nesting deeper than max_file_storage_depth is refused before OpenCV recurses into it", "[io]") {
  using kintraj::io::max_file_storage_depth;
  using kintraj::io::max_yaml_indent;
  const auto n = static_cast<std::size_t>(max_file_storage_depth);
  auto repeat = [](std::string_view s, std::size_t k) {
    std::string r;
    for (std::size_t i = 0; i < k; ++i) r += s;
    return r;
  };
  // At the bound: accepted; one more: refused, at the line of the bracket too deep.
  CHECK_FALSE(check_flow_depth("a: " + repeat("[", n) + repeat("]", n) + "\n").has_value());
  CHECK_FALSE(check_flow_depth(repeat("[]", 10 * n)).has_value());  // depth, not count
  const auto flow = check_flow_depth("a: 1\nb: " + repeat("{c: ", n) + "\n" + repeat("[", 1));
  REQUIRE(flow.has_value());
  CHECK(flow->line == 3);
  CHECK(flow->what.find("deeper than 256") != std::string::npos);
  const std::string head = "<?xml version=\"1.0\"?>\n<opencv_storage>\n";
  CHECK_FALSE(check_xml_tags(head + repeat("<a>", n - 1) + repeat("<b/>", 3 * n) + repeat("</a>", n - 1) + "</opencv_storage>").has_value());
  CHECK_FALSE(check_xml_tags(head + repeat("<a>x</a>", 3 * n) + "</opencv_storage>").has_value());
  const auto xml = check_xml_tags(head + repeat("<a>", n) + "\n<a>");
  REQUIRE(xml.has_value());
  CHECK(xml->what.find("nested deeper than 256") != std::string::npos);
  CHECK(xml->line == 3);  // <opencv_storage> is level 1, so the 256th <a> is too deep
  // YAML block nesting: bounded by the indentation.
  CHECK_FALSE(check_yaml_top_level_map("a:\n" + std::string(max_yaml_indent, ' ') + "b: 1\n").has_value());
  const auto deep = check_yaml_top_level_map("a:\n" + std::string(max_yaml_indent + 1, ' ') + "b: 1\n");
  REQUIRE(deep.has_value());
  CHECK(deep->line == 2);
  // Through open_file_storage: 30,000 nested elements (OpenCV 4.6 itself overflows its stack).
  temp_dir tmp;
  std::ofstream(tmp / "deep.xml", std::ios::binary) << head << repeat("<a>", 30000);
  CHECK_THROWS_WITH(kintraj::io::open_file_storage(tmp / "deep.xml", "test file"),
                    Catch::Contains("deep.xml, line 3") && Catch::Contains("nested deeper"));
  std::ofstream(tmp / "deep.json", std::ios::binary) << "{\"a\": " << repeat("[", 30000);
  CHECK_THROWS_WITH(kintraj::io::open_file_storage(tmp / "deep.json", "test file"), Catch::Contains("deep.json, line 1"));
}

TEST_CASE("open_file_storage reads YAML, XML and JSON by content", "[io]") {
  temp_dir tmp;
  const auto p = tmp / "f.yaml";
  auto write = [&](const std::string& text) { std::ofstream(p, std::ios::binary | std::ios::trunc) << text; };
  write("%YAML:1.0\n---\nfx: 525.\n");
  CHECK(static_cast<double>(kintraj::io::open_file_storage(p, "test file")["fx"]) == 525.);
  write("\xEF\xBB\xBF%YAML:1.0\nfx: 7\n");  // a byte-order mark, no '---'
  CHECK(static_cast<int>(kintraj::io::open_file_storage(p, "test file")["fx"]) == 7);
  write("<?xml version=\"1.0\"?>\n<opencv_storage>\n<fx>3.5</fx>\n</opencv_storage>\n");
  CHECK(static_cast<double>(kintraj::io::open_file_storage(p, "test file")["fx"]) == 3.5);
  write("{\n  \"fx\": 2.5\n}\n");
  CHECK(static_cast<double>(kintraj::io::open_file_storage(p, "test file")["fx"]) == 2.5);
}

TEST_CASE("open_file_storage fails naming the file and the problem", "[io]") {
  temp_dir tmp;
  const auto p = tmp / "f.yaml";
  auto write = [&](const std::string& text) { std::ofstream(p, std::ios::binary | std::ios::trunc) << text; };
  CHECK_THROWS_WITH(kintraj::io::open_file_storage(tmp / "none.yaml", "test file"),
                    Catch::Contains("none.yaml") && Catch::Contains("test file not found"));
  CHECK_THROWS_WITH(kintraj::io::open_file_storage(tmp.path(), "test file"), Catch::Contains("not found"));
  write("");
  CHECK_THROWS_WITH(kintraj::io::open_file_storage(p, "test file"), Catch::Contains("f.yaml") && Catch::Contains("empty"));
  write(std::string("%YAML:1.0\nfx: 1\n\0\n", 18));
  CHECK_THROWS_WITH(kintraj::io::open_file_storage(p, "test file"), Catch::Contains("NUL byte at offset 16"));
  write("fx: 1\n");
  CHECK_THROWS_WITH(kintraj::io::open_file_storage(p, "test file"), Catch::Contains("f.yaml") && Catch::Contains("must begin with %YAML"));
  write("%YAML:1.0\nfx: 1\n- 2\n");
  CHECK_THROWS_WITH(kintraj::io::open_file_storage(p, "test file"),
                    Catch::Contains("f.yaml, line 3") && Catch::Contains("sequence item"));
  write("<?xml version=\"1.0\"?>\n<opencv_storage>\n<fx a=\n");  // OpenCV 4.6 itself crashes on this
  CHECK_THROWS_WITH(kintraj::io::open_file_storage(p, "test file"),
                    Catch::Contains("f.yaml, line 3") && Catch::Contains("not in quotes"));
  write("%YAML:1.0\nfy: { :a1}\n");  // OpenCV 4.6 lets std::length_error out of this one
  CHECK_THROWS_AS(kintraj::io::open_file_storage(p, "test file"), kintraj::file_error);
  CHECK_THROWS_WITH(kintraj::io::open_file_storage(p, "test file"), Catch::Contains("f.yaml") && Catch::Contains("cannot parse test file"));
  write("<opencv_storage><fx>1</opencv_storage>");
  CHECK_THROWS_WITH(kintraj::io::open_file_storage(p, "test file"), Catch::Contains("f.yaml"));
  write("{ \"fx\": ");
  CHECK_THROWS_WITH(kintraj::io::open_file_storage(p, "test file"), Catch::Contains("f.yaml"));
}
