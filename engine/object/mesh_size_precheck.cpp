#include "object/mesh_size_precheck.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <functional>
#include <iterator>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.hpp"

namespace frogger {
namespace {

constexpr int kMaxJsonDepth = 64;

std::string count_text(std::uint64_t n) { return std::to_string(n); }

void require_at_most(std::uint64_t declared, std::uint64_t limit, const std::string& source,
                     const std::string& what, const std::string& why) {
  require(declared <= limit, source + ": declares " + count_text(declared) + " " + what +
                                 ", more than " + why + " (" + count_text(limit) + ")");
}

// Splits off whitespace-separated tokens of one line.
std::vector<std::string_view> tokens_of(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])) != 0) ++i;
    const std::size_t start = i;
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])) == 0) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

std::optional<std::uint64_t> parse_count(std::string_view token) {
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error != std::errc() || end != token.data() + token.size()) return std::nullopt;
  return value;
}

// Reads the line starting at `pos`, advancing `pos` past its end.
std::string_view next_line(std::string_view bytes, std::size_t& pos) {
  const std::size_t end = std::min(bytes.find('\n', pos), bytes.size());
  std::string_view line = bytes.substr(pos, end - pos);
  pos = end < bytes.size() ? end + 1 : end;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

std::uint64_t count_occurrences(std::string_view bytes, std::string_view word) {
  std::uint64_t count = 0;
  for (std::size_t at = bytes.find(word); at != std::string_view::npos;
       at = bytes.find(word, at + word.size())) {
    ++count;
  }
  return count;
}

void precheck_stl(std::string_view bytes, const std::string& source, const MeshSizeLimits& limits) {
  // Binary when the size matches the triangle count at byte 80 (what assimp also tests).
  if (bytes.size() >= 84) {
    std::uint32_t triangles = 0;
    std::memcpy(&triangles, bytes.data() + 80, sizeof(triangles));
    const std::uint64_t expected = 84 + 50 * static_cast<std::uint64_t>(triangles);
    if (expected == bytes.size()) {
      require_at_most(triangles, limits.max_triangles, source, "triangles", "max_triangles");
      return;
    }
    const bool ascii = bytes.substr(0, 5) == "solid";
    if (!ascii) {
      require(expected <= bytes.size(),
              source + ": binary STL declares " + count_text(triangles) + " triangles but has " +
                  count_text(bytes.size()) + " bytes (needs " + count_text(expected) + ")");
    }
  }
  // ASCII: every corner is a "vertex" line.
  const std::uint64_t corners = count_occurrences(bytes, "vertex");
  require_at_most(corners, limits.max_vertices, source, "vertices", "max_vertices");
  require_at_most(corners / 3, limits.max_triangles, source, "triangles", "max_triangles");
}

void precheck_obj(std::string_view bytes, const std::string& source, const MeshSizeLimits& limits) {
  std::uint64_t vertices = 0;
  std::uint64_t triangles = 0;
  for (std::size_t pos = 0; pos < bytes.size();) {
    const std::string_view line = next_line(bytes, pos);
    std::size_t i = 0;
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i + 1 >= line.size() || !std::isspace(static_cast<unsigned char>(line[i + 1]))) continue;
    if (line[i] == 'v') {
      ++vertices;
    } else if (line[i] == 'f') {
      const std::size_t corners = tokens_of(line.substr(i + 1)).size();
      if (corners >= 3) triangles += corners - 2;
    }
  }
  require_at_most(vertices, limits.max_vertices, source, "vertices", "max_vertices");
  require_at_most(triangles, limits.max_triangles, source, "triangles", "max_triangles");
}

bool is_ply_scalar_type(std::string_view type) {
  static constexpr std::string_view kTypes[] = {
      "char",  "uchar", "short", "ushort", "int",    "uint",   "float",   "double",
      "int8",  "uint8", "int16", "uint16", "int32",  "uint32", "float32", "float64"};
  return std::find(std::begin(kTypes), std::end(kTypes), type) != std::end(kTypes);
}

bool is_ply_integer_type(std::string_view type) {
  return is_ply_scalar_type(type) && type != "float" && type != "double" && type != "float32" &&
         type != "float64";
}

// The PLY header must follow the format's grammar exactly: "ply", one "format <ascii |
// binary_little_endian | binary_big_endian> 1.0" line, then comment / obj_info / element /
// property lines and "end_header", in printable ASCII. assimp's PLY reader accepts (and on some
// malformed headers loops without end on) anything else, so nothing else reaches it.
void precheck_ply(std::string_view bytes, const std::string& source, const MeshSizeLimits& limits) {
  const std::string where = source + ": PLY header";
  std::size_t pos = 0;
  require(tokens_of(next_line(bytes, pos)) == std::vector<std::string_view>{"ply"},
          where + " must start with a line 'ply'");
  bool ascii = false;
  bool has_format = false;
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::uint64_t properties = 0;
  };
  std::vector<Element> elements;
  bool ended = false;
  int line_number = 1;
  while (pos < bytes.size() && !ended) {
    const std::string_view line = next_line(bytes, pos);
    ++line_number;
    const std::string at = where + " line " + std::to_string(line_number);
    for (const char c : line) {
      const auto u = static_cast<unsigned char>(c);
      require(u == '\t' || (u >= 0x20 && u < 0x7f), at + " has a byte that is not printable ASCII");
    }
    const std::vector<std::string_view> t = tokens_of(line);
    if (t.empty()) continue;
    const std::string keyword(t[0].substr(0, 32));
    if (t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "format") {
      require(!has_format, at + ": a second 'format' line");
      require(elements.empty(), at + ": 'format' must come before the elements");
      require(t.size() == 3 && (t[1] == "ascii" || t[1] == "binary_little_endian" ||
                                t[1] == "binary_big_endian") && t[2] == "1.0",
              at + ": format must be 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
      has_format = true;
      ascii = t[1] == "ascii";
    } else if (t[0] == "element") {
      require(has_format, at + ": 'element' before the 'format' line");
      require(t.size() == 3, at + ": an element line is 'element <name> <count>'");
      const std::optional<std::uint64_t> count = parse_count(t[2]);
      require(count.has_value(), source + ": PLY element '" + std::string(t[1].substr(0, 32)) +
                                     "' has no valid count ('" + std::string(t[2].substr(0, 32)) +
                                     "')");
      elements.push_back({std::string(t[1].substr(0, 64)), *count, 0});
    } else if (t[0] == "property") {
      require(!elements.empty(), at + ": 'property' before any 'element'");
      const bool list = t.size() == 5 && t[1] == "list" && is_ply_integer_type(t[2]) &&
                        is_ply_scalar_type(t[3]);
      const bool scalar = t.size() == 3 && is_ply_scalar_type(t[1]);
      require(list || scalar, at + ": a property line is 'property <type> <name>' or "
                                   "'property list <integer type> <type> <name>'");
      ++elements.back().properties;
    } else if (t[0] == "end_header") {
      require(t.size() == 1, at + ": 'end_header' takes nothing after it");
      ended = true;
    } else {
      throw InputError(at + ": unknown keyword '" + keyword + "'");
    }
  }
  require(ended, where + " has no end_header");
  require(has_format, where + " has no 'format' line");
  require(!elements.empty(), where + " declares no elements");
  const std::uint64_t body = bytes.size() - pos;
  for (const Element& element : elements) {
    // Every element takes at least one byte per property in binary, two ("0 ") in ASCII, and
    // even an element without properties is refused beyond one per body byte (a CPU bomb).
    const std::uint64_t per_element = std::max<std::uint64_t>(1, element.properties) * (ascii ? 2 : 1);
    require(element.count <= body / per_element,
            source + ": PLY header declares " + count_text(element.count) + " '" + element.name +
                "' elements, more than its " + count_text(body) + " bytes of data can hold");
    if (element.name == "vertex") {
      require_at_most(element.count, limits.max_vertices, source, "vertices", "max_vertices");
    } else if (element.name == "face") {
      require_at_most(element.count, limits.max_triangles, source, "faces", "max_triangles");
    }
  }
}

void precheck_off(std::string_view bytes, const std::string& source, const MeshSizeLimits& limits) {
  // Keyword line ("OFF", "COFF", "NOFF", ... possibly followed by the counts), then the counts
  // "V F E" on the first line that is neither empty nor a comment.
  std::size_t pos = 0;
  std::vector<std::string_view> counts;
  bool keyword = false;
  while (pos < bytes.size() && counts.empty()) {
    std::vector<std::string_view> t = tokens_of(next_line(bytes, pos));
    if (t.empty() || t[0].front() == '#') continue;
    if (!keyword) {
      keyword = true;
      if (t[0].size() >= 3 && t[0].substr(t[0].size() - 3) == "OFF") {
        t.erase(t.begin());
        if (t.empty()) continue;
      }
    }
    counts = t;
  }
  if (counts.size() < 2) return;  // assimp reports the malformed header
  const std::optional<std::uint64_t> vertices = parse_count(counts[0]);
  const std::optional<std::uint64_t> faces = parse_count(counts[1]);
  if (!vertices || !faces) return;
  const std::uint64_t body = bytes.size() - pos;
  // A vertex line holds at least three numbers ("0 0 0": 5 bytes and a separator), a face at
  // least its corner count and one index ("1 0": 3 bytes and a separator).
  require(*vertices <= body / 6 && *faces <= body / 4,
          source + ": OFF header declares " + count_text(*vertices) + " vertices and " +
              count_text(*faces) + " faces, more than its " + count_text(body) +
              " bytes of data can hold");
  require_at_most(*vertices, limits.max_vertices, source, "vertices", "max_vertices");
  require_at_most(*faces, limits.max_triangles, source, "faces", "max_triangles");
  // assimp's OFF reader clamps an out-of-range face index to the last vertex (a silently
  // different mesh): refuse those here. Vertex lines come first, then "n i_1 ... i_n" faces.
  std::uint64_t vertex_lines = 0;
  std::uint64_t face = 0;
  while (pos < bytes.size() && face < *faces) {
    const std::vector<std::string_view> t = tokens_of(next_line(bytes, pos));
    if (t.empty() || t[0].front() == '#') continue;
    if (vertex_lines < *vertices) {
      ++vertex_lines;
      continue;
    }
    const std::optional<std::uint64_t> corners = parse_count(t[0]);
    if (!corners) return;  // not an OFF face line: assimp reports it
    for (std::size_t k = 1; k < t.size() && k <= *corners; ++k) {
      const std::optional<std::uint64_t> index = parse_count(t[k]);
      require(!index || *index < *vertices,
              source + ": OFF face " + count_text(face) + " refers to vertex " +
                  std::string(t[k].substr(0, 20)) + ", the file has " + count_text(*vertices));
    }
    ++face;
  }
}

// Deepest nesting of arrays and objects, counted outside strings.
int json_depth(std::string_view text) {
  int depth = 0;
  int deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > kMaxJsonDepth) return deepest;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

// Every "uri" anywhere in the document must be a data: URI.
void refuse_external_uris(const nlohmann::json& node, const std::string& source) {
  if (node.is_object()) {
    for (const auto& [key, value] : node.items()) {
      if (key == "uri" && value.is_string()) {
        std::string uri = value.get<std::string>();
        if (uri.rfind("data:", 0) == 0) continue;
        if (uri.size() > 120) uri = uri.substr(0, 120) + "...";
        throw InputError(source + ": refers to the external file '" + uri +
                         "'; external references are refused (files are never read for a "
                         "request): embed the data (GLB, or data: URIs)");
      }
      refuse_external_uris(value, source);
    }
  } else if (node.is_array()) {
    for (const nlohmann::json& item : node) refuse_external_uris(item, source);
  }
}

void for_each_entry(const nlohmann::json& document, const char* key,
                    const std::function<void(const nlohmann::json&)>& visit) {
  if (!document.is_object() || !document.contains(key)) return;
  const nlohmann::json& list = document.at(key);
  if (list.is_array()) {
    for (const nlohmann::json& item : list) visit(item);
  } else if (list.is_object()) {  // glTF 1.0: dictionaries
    for (const auto& [name, item] : list.items()) visit(item);
  }
}

void precheck_gltf_json(std::string_view text, std::uint64_t total_bytes, const std::string& source,
                        const MeshSizeLimits& limits) {
  require(json_depth(text) <= kMaxJsonDepth,
          source + ": glTF JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  const nlohmann::json document = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  require(!document.is_discarded() && document.is_object(),
          source + ": glTF JSON is malformed (not a JSON object)");
  refuse_external_uris(document, source);
  const std::uint64_t max_elements = std::max<std::uint64_t>(limits.max_vertices, 3 * limits.max_triangles);
  for_each_entry(document, "buffers", [&](const nlohmann::json& buffer) {
    if (!buffer.is_object() || !buffer.contains("byteLength")) return;
    const nlohmann::json& length = buffer.at("byteLength");
    // Every byte of a buffer lies inside the upload (GLB chunk or data: URI).
    require(length.is_number_unsigned() && length.get<std::uint64_t>() <= total_bytes,
            source + ": a glTF buffer's byteLength exceeds the " + count_text(total_bytes) +
                " bytes uploaded");
  });
  for_each_entry(document, "accessors", [&](const nlohmann::json& accessor) {
    if (!accessor.is_object() || !accessor.contains("count")) return;
    const nlohmann::json& count = accessor.at("count");
    require(count.is_number_unsigned() && count.get<std::uint64_t>() <= max_elements,
            source + ": a glTF accessor's count is not a count or exceeds " +
                count_text(max_elements) + " (max_vertices / 3 max_triangles)");
  });
}

std::uint32_t read_u32(std::string_view bytes, std::size_t at) {
  std::uint32_t value = 0;
  std::memcpy(&value, bytes.data() + at, sizeof(value));
  return value;
}

void precheck_glb(std::string_view bytes, const std::string& source, const MeshSizeLimits& limits) {
  require(bytes.size() >= 20 && bytes.substr(0, 4) == "glTF",
          source + ": not a GLB file (no 'glTF' header)");
  const std::uint32_t length = read_u32(bytes, 8);
  require(length <= bytes.size(), source + ": GLB header declares " + count_text(length) +
                                      " bytes, the upload has " + count_text(bytes.size()));
  const std::uint32_t json_length = read_u32(bytes, 12);
  // After the 12-byte header: version 1 has contentLength and contentFormat, version 2 the
  // JSON chunk's length and type; either way the JSON starts at byte 20.
  constexpr std::size_t json_start = 20;
  require(json_length <= bytes.size() - json_start,
          source + ": GLB JSON chunk runs past the end of the file");
  precheck_gltf_json(bytes.substr(json_start, json_length), bytes.size(), source, limits);
}

}  // namespace

void precheck_mesh_size(std::string_view bytes, const std::string& format,
                        const std::string& source, const MeshSizeLimits& limits) {
  if (format == "stl") precheck_stl(bytes, source, limits);
  else if (format == "obj") precheck_obj(bytes, source, limits);
  else if (format == "ply") precheck_ply(bytes, source, limits);
  else if (format == "off") precheck_off(bytes, source, limits);
  else if (format == "glb") precheck_glb(bytes, source, limits);
  else if (format == "gltf") {
    // A .gltf upload may also be binary (assimp detects GLB by its magic).
    if (bytes.substr(0, 4) == "glTF") precheck_glb(bytes, source, limits);
    else precheck_gltf_json(bytes, bytes.size(), source, limits);
  }
}

}  // namespace frogger
