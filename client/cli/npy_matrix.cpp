#include "npy_matrix.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "common/error.hpp"

namespace frogger::cli {
namespace {

static_assert(std::endian::native == std::endian::little, "the .npy reader copies little-endian values as is");

constexpr std::string_view kMagic("\x93NUMPY", 6);
constexpr std::size_t kMaxHeader = 1u << 16;  // numpy writes < 4 KiB; anything huge is hostile

// The value text after "'key':" in the header dict, up to the next top-level ',' or '}'
// (a shape tuple's commas are inside parentheses).
std::string_view dict_value(std::string_view header, std::string_view key, const std::string& source) {
  const std::string quoted = "'" + std::string(key) + "'";
  const std::size_t at = header.find(quoted);
  require(at != std::string_view::npos, source + ": .npy header has no " + quoted);
  std::size_t start = header.find(':', at + quoted.size());
  require(start != std::string_view::npos, source + ": .npy header: " + quoted + " has no value");
  ++start;
  while (start < header.size() && header[start] == ' ') ++start;
  std::size_t end = start;
  int depth = 0;
  while (end < header.size()) {
    const char c = header[end];
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (depth == 0 && (c == ',' || c == '}')) break;
    ++end;
  }
  require(depth == 0 && end < header.size(), source + ": .npy header: " + quoted + " is not terminated");
  std::string_view value = header.substr(start, end - start);
  while (!value.empty() && value.back() == ' ') value.remove_suffix(1);
  return value;
}

std::vector<std::size_t> parse_shape(std::string_view text, const std::string& source) {
  require(text.size() >= 2 && text.front() == '(' && text.back() == ')',
          source + ": .npy shape '" + std::string(text) + "' is not a tuple");
  text = text.substr(1, text.size() - 2);
  std::vector<std::size_t> shape;
  std::size_t at = 0;
  while (at < text.size()) {
    while (at < text.size() && (text[at] == ' ' || text[at] == ',')) ++at;
    if (at == text.size()) break;
    std::size_t value = 0;
    std::size_t digits = 0;
    while (at < text.size() && text[at] >= '0' && text[at] <= '9') {
      require(value <= (std::numeric_limits<std::size_t>::max() - 9) / 10, source + ": .npy shape overflows");
      value = value * 10 + static_cast<std::size_t>(text[at] - '0');
      ++at;
      ++digits;
    }
    require(digits > 0 && (at == text.size() || text[at] == ',' || text[at] == ' '),
            source + ": .npy shape '(" + std::string(text) + ")' is not a tuple of sizes");
    shape.push_back(value);
  }
  return shape;
}

}  // namespace

Eigen::MatrixXd parse_npy_matrix(std::string_view bytes, const std::string& source) {
  require(bytes.size() >= 10 && bytes.substr(0, 6) == kMagic, source + ": not a .npy file (bad magic)");
  const auto major = static_cast<unsigned char>(bytes[6]);
  require(major >= 1 && major <= 3, source + ": .npy version " + std::to_string(major) + " is not supported");
  std::size_t header_length = 0;
  std::size_t offset = 0;
  if (major == 1) {
    header_length = static_cast<unsigned char>(bytes[8]) | (static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    offset = 10;
  } else {
    require(bytes.size() >= 12, source + ": .npy header is truncated");
    for (int i = 0; i < 4; ++i) {
      header_length |= static_cast<std::size_t>(static_cast<unsigned char>(bytes[8 + static_cast<std::size_t>(i)])) << (8 * i);
    }
    offset = 12;
  }
  require(header_length <= kMaxHeader && header_length <= bytes.size() - offset,
          source + ": .npy header length " + std::to_string(header_length) + " exceeds the file");
  const std::string_view header = bytes.substr(offset, header_length);
  const std::string_view data = bytes.substr(offset + header_length);

  const std::string_view descr = dict_value(header, "descr", source);
  const bool is_double = descr == "'<f8'";
  require(is_double || descr == "'<f4'",
          source + ": .npy dtype " + std::string(descr) + " is not supported (float64 '<f8' or float32 '<f4')");
  const std::string_view fortran = dict_value(header, "fortran_order", source);
  require(fortran == "False", source + ": .npy in Fortran order is not supported (save a C-order array)");
  const std::vector<std::size_t> shape = parse_shape(dict_value(header, "shape", source), source);
  require(shape.size() == 1 || shape.size() == 2,
          source + ": .npy array has " + std::to_string(shape.size()) + " dimensions, expected 1 or 2");
  const std::size_t rows = shape.size() == 2 ? shape[0] : 1;
  const std::size_t columns = shape.back();
  require(rows >= 1 && columns >= 1, source + ": .npy array is empty");
  const std::size_t width = is_double ? 8 : 4;
  // rows × columns × width must equal the data size exactly (checked without overflow).
  require(columns <= data.size() / width && rows <= data.size() / width / columns &&
              rows * columns * width == data.size(),
          source + ": .npy data holds " + std::to_string(data.size()) + " bytes, not the " +
              std::to_string(rows) + " x " + std::to_string(columns) + " values of its header");
  Eigen::MatrixXd matrix(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(columns));
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns; ++c) {
      const char* at = data.data() + (r * columns + c) * width;
      double value = 0.0;
      if (is_double) {
        std::memcpy(&value, at, 8);
      } else {
        float single = 0.0f;
        std::memcpy(&single, at, 4);
        value = single;
      }
      matrix(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = value;
    }
  }
  return matrix;
}

}  // namespace frogger::cli
