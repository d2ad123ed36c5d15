#ifndef KINTRAJ_IO_FILE_STORAGE_HPP
#define KINTRAJ_IO_FILE_STORAGE_HPP

/// \file
/// Reading OpenCV FileStorage files (camera.yaml, models) without hanging on bad input.
///
/// OpenCV 4.6's YAML reader (persistence_yml.cpp, `YAMLParser::parse`) loops forever when,
/// after the root collection or a `...` marker, the next thing at the top level is a `-` that
/// does not start `---`: the loop that skips to the next document has no branch that moves
/// past it (found by fuzz_camera).  Every file kintraj reads through FileStorage is a map at
/// the top level, so `open_file_storage` first checks, line by line, that YAML text has that
/// shape (`check_yaml_top_level_map`) and refuses, with the line number, what does not,
/// before OpenCV sees the text.
///
/// OpenCV 4.6's XML reader (persistence_xml.cpp, `XMLParser::parseTag`) reads a null pointer
/// (SIGSEGV) when a tag's attribute has `=` and then only white space up to the end of the
/// text (`<?xml on=`, found by fuzz_camera in CI).  XML text is therefore first checked to
/// be a sequence of closed comments and closed tags whose attributes are `name="value"`
/// (`check_xml_tags`), the syntax OpenCV writes and the only one it reads.
///
/// All three readers recurse once per nesting level and overflow the stack on deep enough
/// nesting (30,000 nested XML elements, a 90 KB file, crash OpenCV 4.6); nesting is bounded
/// by `max_file_storage_depth` (`check_flow_depth`, `check_xml_tags`) and YAML indentation
/// by `max_yaml_indent`.

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iterator>
#include <new>
#include <optional>
#include <string>
#include <string_view>

#include <opencv2/core.hpp>

#include "kintraj/core/error.hpp"
#include "kintraj/io/atomic_file.hpp"

namespace kintraj::io {

/// The text formats cv::FileStorage reads, as it tells them apart from the content.
enum class file_storage_format { yaml, xml, json };

/// The format of FileStorage text as OpenCV 4.6 reads it (persistence.cpp, `Impl::open`):
/// after an optional UTF-8 byte-order mark the text must begin with `%YAML`, `{` (JSON) or
/// `<?xml`; nullopt for anything else, which OpenCV refuses ("Unsupported file storage format").
inline std::optional<file_storage_format> detect_file_storage_format(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  if (text.starts_with("%YAML")) return file_storage_format::yaml;
  if (text.starts_with("{")) return file_storage_format::json;
  if (text.starts_with("<?xml")) return file_storage_format::xml;
  return std::nullopt;
}

/// A problem found in FileStorage text (YAML, XML or JSON): 1-based line and what is wrong.
struct text_problem {
  long line = 0;
  std::string what;
};

/// Deepest nesting read from a FileStorage file: `[`/`{` collections (YAML flow style, JSON)
/// and XML elements.  kintraj's own files nest 4 levels deep.  OpenCV 4.6's readers recurse
/// once per level and overflow the stack (SIGSEGV) somewhere past 20,000 levels (an XML file
/// of 30,000 nested `<a>`, 90 KB, crashes it).
inline constexpr int max_file_storage_depth = 256;
/// Deepest YAML block indentation read (columns): block nesting recurses in OpenCV too, and
/// costs time quadratic in the depth (5,000 levels: 10 s); OpenCV writes 3 columns a level.
inline constexpr std::size_t max_yaml_indent = 1024;

/// The 1-based line of byte `at` of `text`: lines end at `\n`, `\r\n` or a lone `\r`.
/// Computed only for a problem found, so one pass over the text at most.
inline long line_of(std::string_view text, std::size_t at) {
  long line = 1;
  for (std::size_t i = 0; i < at && i < text.size(); ++i)
    if (text[i] == '\n' || (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n'))) ++line;
  return line;
}

/// Checks that the `[`/`{` nesting of YAML or JSON text stays within `max_file_storage_depth`
/// (brackets counted wherever they are, quoted or not: a bound, not a parser).  Returns the
/// line of the first bracket too deep, or nullopt.
inline std::optional<text_problem> check_flow_depth(std::string_view text) {
  int depth = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '[' || c == '{') {
      if (++depth > max_file_storage_depth)
        return text_problem{line_of(text, i), "nested deeper than " + std::to_string(max_file_storage_depth) + " levels of [ or {"};
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return std::nullopt;
}

/// Checks, line by line, that YAML text is one block map of keys at its top level, the shape
/// of every file kintraj reads and of what cv::FileStorage writes:
///  - blank lines, `#` comments and `%` directives may come anywhere;
///  - `---` / `...` markers may come anywhere, alone on their line (or before a comment);
///  - the first other line starts with a key (a letter or `_`) and sets the root indentation;
///  - no later line is indented less than that, and each line indented exactly that much
///    starts with a key.
/// Lines end at `\n`, `\r\n` or `\r`, as OpenCV reads them.  Returns the first offending line, or
/// nullopt.  A precondition, not a parser: OpenCV still reports every other error.
/// Why: after the root collection, OpenCV 4.6's top-level loop skips three characters and
/// never moves past a `-` that follows (e.g. "%YAML:1.0\n---f: .\ny: -\n" or
/// "%YAML:1.0\n----d\n-\n", both found by fuzz_camera, hang it).
inline std::optional<text_problem> check_yaml_top_level_map(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // UTF-8 byte-order mark
  auto key_start = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  long line = 0;
  long root_line = 0;
  std::size_t root_indent = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find_first_of("\r\n", pos), text.size());
    const std::string_view l = text.substr(pos, end - pos);
    ++line;
    // "\r\n" ends one line (the empty text between the two would be blank anyway): numbered
    // as `line_of` numbers them.
    pos = end + (end + 1 < text.size() && text[end] == '\r' && text[end + 1] == '\n' ? 2 : 1);
    const std::size_t indent = l.find_first_not_of(' ');
    if (indent == std::string_view::npos) continue;  // blank
    const std::string_view body = l.substr(indent);
    if (indent > max_yaml_indent)
      return text_problem{line, "indented " + std::to_string(indent) + " columns, more than the " + std::to_string(max_yaml_indent) +
                                    " read"};
    if (body[0] == '#' || body[0] == '%') continue;
    if (body.starts_with("---") || body.starts_with("...")) {
      const auto rest = body.find_first_not_of(" \t", 3);
      if (rest != std::string_view::npos && (body[rest] != '#' || rest == 3))
        return text_problem{line, "content after the document marker '" + std::string(body.substr(0, 3)) +
                                      "'; put it on the next line"};
      continue;
    }
    if (root_line == 0) {
      if (!key_start(body[0])) return text_problem{line, "the top level must be a map of keys (a key starts with a letter or '_')"};
      root_line = line;
      root_indent = indent;
      continue;
    }
    if (indent < root_indent)
      return text_problem{line, "indented less than the first key (line " + std::to_string(root_line) + ")"};
    if (indent == root_indent && !key_start(body[0]))
      return text_problem{line, body[0] == '-' ? "a sequence item ('-') at the top level; the file must hold a map of keys"
                                               : "expected a key at the top level (a letter or '_')"};
  }
  return std::nullopt;
}

/// Checks that XML text is, tag by tag, in the syntax cv::FileStorage writes and reads: text,
/// comments `<!-- ... -->` that are closed, and tags `<name attr="value" ...>` (also `</name>`,
/// `<name/>`, `<?xml ...?>` and `<!...>`) that are closed by `>`, whose attributes are a name,
/// `=` and a value in matching double or single quotes (spaces allowed around `=`).
/// Returns the first offending line, or nullopt.  A precondition, not a parser: OpenCV still
/// reports every other error (unknown tags, unbalanced nesting, bad values).
/// Why: OpenCV 4.6's `XMLParser::parseTag` dereferences a null pointer when an attribute's
/// `=` is followed by nothing but white space to the end of the text; it refuses unquoted
/// values anyway ("<a b=1>": "Attribute value should be put into single or double quotes").
inline std::optional<text_problem> check_xml_tags(std::string_view text) {
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  auto name_char = [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == ':' || c == '.';
  };
  auto line_at = [&](std::size_t at) { return line_of(text, at); };
  std::size_t pos = 0;
  int depth = 0;  // open elements
  while ((pos = text.find('<', pos)) != std::string_view::npos) {
    const std::size_t open = pos;
    if (text.substr(pos).starts_with("<!--")) {
      const std::size_t end = text.find("-->", pos + 4);
      if (end == std::string_view::npos) return text_problem{line_at(open), "a comment '<!--' that is never closed by '-->'"};
      pos = end + 3;
      continue;
    }
    if (text.substr(pos).starts_with("<!")) {
      const std::size_t end = text.find('>', pos + 2);
      if (end == std::string_view::npos) return text_problem{line_at(open), "a '<!' directive that is never closed by '>'"};
      pos = end + 1;
      continue;
    }
    ++pos;
    const bool closing = pos < text.size() && text[pos] == '/', declaration = pos < text.size() && text[pos] == '?';
    if (closing || declaration) ++pos;
    if (pos >= text.size() || !name_char(text[pos])) return text_problem{line_at(open), "a '<' that does not start a tag name"};
    while (pos < text.size() && name_char(text[pos])) ++pos;
    bool empty = false;  // <name/> or <?...?>
    for (;;) {
      while (pos < text.size() && space(text[pos])) ++pos;
      if (pos >= text.size()) return text_problem{line_at(open), "a tag that is never closed by '>'"};
      if (text[pos] == '>') break;
      if ((text[pos] == '/' || text[pos] == '?') && pos + 1 < text.size() && text[pos + 1] == '>') {
        ++pos;
        empty = true;
        break;
      }
      if (!name_char(text[pos])) return text_problem{line_at(pos), std::string("unexpected '") + text[pos] + "' inside a tag"};
      const std::size_t attribute = pos;  // problems are reported at the attribute's line
      while (pos < text.size() && name_char(text[pos])) ++pos;
      while (pos < text.size() && space(text[pos])) ++pos;
      if (pos >= text.size() || text[pos] != '=')
        return text_problem{line_at(attribute), "an attribute without '=' and a quoted value"};
      ++pos;
      while (pos < text.size() && space(text[pos])) ++pos;
      if (pos >= text.size() || (text[pos] != '"' && text[pos] != '\''))
        return text_problem{line_at(attribute), "an attribute value that is not in quotes"};
      const std::size_t close = text.find(text[pos], pos + 1);
      if (close == std::string_view::npos) return text_problem{line_at(pos), "an attribute value whose quote is never closed"};
      pos = close + 1;
    }
    ++pos;  // past '>'
    if (closing)
      depth = std::max(depth - 1, 0);
    else if (!empty && !declaration && ++depth > max_file_storage_depth)
      return text_problem{line_at(open), "elements nested deeper than " + std::to_string(max_file_storage_depth) + " levels"};
  }
  return std::nullopt;
}

/// Largest FileStorage file read (bytes); kintraj's own files are far smaller.
inline constexpr std::uintmax_t max_file_storage_bytes = std::uintmax_t{1} << 30;

/// Opens `path` for reading as a cv::FileStorage file (YAML, XML or JSON, told by its first
/// bytes as OpenCV does).
/// `what` names the kind of file in messages ("camera file", "model file").  Throws
/// `file_error` naming the file when it is missing, unreadable, larger than
/// `max_file_storage_bytes`, empty, holds a NUL byte, does not begin as one of the three
/// formats, is YAML that is not one map of keys or XML whose tags are not closed with quoted
/// attributes, nests deeper than `max_file_storage_depth` (with the line), or does not parse.
inline cv::FileStorage open_file_storage(const std::filesystem::path& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw file_error(path, what + " not found");
  const auto bytes = std::filesystem::file_size(path, ec);
  if (ec) throw file_error(path, "cannot read " + what + ": " + ec.message());
  if (bytes > max_file_storage_bytes) throw file_error(path, "too large for a " + what + " (" + std::to_string(bytes) + " bytes)");
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in && !in.eof()) throw file_error(path, "cannot read " + what);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw file_error(path, what + " is empty");
  if (const auto nul = text.find('\0'); nul != std::string::npos)
    throw file_error(path, "not a text file (NUL byte at offset " + std::to_string(nul) + ")");
  const auto format = detect_file_storage_format(text);
  if (!format) throw file_error(path, "not an OpenCV FileStorage file: it must begin with %YAML, <?xml or {");
  if (*format == file_storage_format::yaml)
    if (const auto p = check_yaml_top_level_map(text)) throw file_error(path, p->line, p->what);
  const auto problem = *format == file_storage_format::xml ? check_xml_tags(text) : check_flow_depth(text);
  if (problem) throw file_error(path, problem->line, problem->what);
  const int flags = cv::FileStorage::READ | cv::FileStorage::MEMORY;
  cv::FileStorage fs;
  try {
    if (!fs.open(text, flags)) throw file_error(path, "cannot parse as an OpenCV FileStorage (YAML/XML/JSON) file");
  } catch (const cv::Exception& e) {
    throw file_error(path, "cannot parse " + what + ": " + e.err);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    // OpenCV 4.6's YAML reader lets std::length_error out on a flow map with an empty key
    // (`a: { :1}`, found by fuzz_camera): a parse failure like any other.
    throw file_error(path, "cannot parse " + what + " (OpenCV's reader failed: " + e.what() + ")");
  }
  return fs;
}

/// Writes a cv::FileStorage file through `output_file` (atomically): `fill` writes the keys
/// into a FileStorage held in memory (`WRITE | MEMORY`), whose text is then written through
/// the descriptor.  The format comes from the extension, as `cv::FileStorage(path, WRITE)`
/// chooses it: `.xml` XML, `.json` JSON, anything else YAML.  Refuses `-` (the format is
/// named by the extension) and compressed names (`.gz`), which the memory writer cannot make.
inline void write_file_storage(const std::filesystem::path& path, const std::function<void(cv::FileStorage&)>& fill) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".gz") throw file_error(path, "compressed FileStorage files are not written; drop the .gz");
  const int format = ext == ".xml" ? cv::FileStorage::FORMAT_XML
                     : ext == ".json" ? cv::FileStorage::FORMAT_JSON
                                      : cv::FileStorage::FORMAT_YAML;
  output_file out(path, standard_output::refused);
  std::string text;
  try {
    const char* name = format == cv::FileStorage::FORMAT_XML ? ".xml" : format == cv::FileStorage::FORMAT_JSON ? ".json" : ".yml";
    cv::FileStorage fs(name, cv::FileStorage::WRITE | cv::FileStorage::MEMORY | format);
    if (!fs.isOpened()) throw file_error(path, "cannot open an in-memory FileStorage");
    fill(fs);
    text = fs.releaseAndGetString();
  } catch (const cv::Exception& e) {
    throw file_error(path, std::string("cannot write: ") + e.err);
  }
  out.write(text);
  out.commit();
}

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_FILE_STORAGE_HPP
