// parse_npy_matrix (client/cli/npy_matrix.hpp) on .npy bytes written here the way numpy.save
// lays them out (magic, version, little-endian header length, a padded dict header, raw C-order
// data), and on hostile variants of them: each is refused with its reason, never read past.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "npy_matrix.hpp"

namespace {

using frogger::InputError;
using frogger::cli::parse_npy_matrix;
using ::testing::HasSubstr;

// numpy.save's layout: the header dict padded with spaces and a final '\n' so that the data
// starts at a multiple of 64 bytes (version 1: 10-byte preamble, version 2/3: 12 bytes).
std::string npy(const std::string& dict, const std::string& data, int version = 1) {
  const std::size_t preamble = version == 1 ? 10 : 12;
  std::string header = dict;
  while ((preamble + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string out("\x93NUMPY", 6);
  out += static_cast<char>(version);
  out += '\0';
  const std::size_t length = header.size();
  out += static_cast<char>(length & 0xFF);
  out += static_cast<char>((length >> 8) & 0xFF);
  if (version != 1) {
    out += static_cast<char>((length >> 16) & 0xFF);
    out += static_cast<char>((length >> 24) & 0xFF);
  }
  return out + header + data;
}

template <typename T>
std::string raw(const std::vector<T>& values) {
  std::string out(values.size() * sizeof(T), '\0');
  std::memcpy(out.data(), values.data(), out.size());
  return out;
}

std::string refusal(const std::string& bytes) {
  try {
    parse_npy_matrix(bytes, "c.npy");
  } catch (const InputError& error) {
    return error.what();
  }
  return "accepted";
}

TEST(NpyMatrix, ReadsFloat64AndFloat32RowMajor) {
  const std::vector<double> values{0.5, -1.0, 2.0, 3.25, 4.0, -5.5};
  const Eigen::MatrixXd m =
      parse_npy_matrix(npy("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }", raw(values)), "c.npy");
  ASSERT_EQ(m.rows(), 2);
  ASSERT_EQ(m.cols(), 3);
  EXPECT_EQ(m(0, 0), 0.5);
  EXPECT_EQ(m(0, 2), 2.0);
  EXPECT_EQ(m(1, 0), 3.25);  // C order: the second row starts with the fourth value
  EXPECT_EQ(m(1, 2), -5.5);
  const Eigen::MatrixXd f = parse_npy_matrix(
      npy("{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2), }", raw(std::vector<float>{1.5f, -0.25f}), 2),
      "c.npy");
  EXPECT_EQ(f(0, 1), -0.25);
  // A 1-D array of n values is one row.
  const Eigen::MatrixXd row =
      parse_npy_matrix(npy("{'descr': '<f8', 'fortran_order': False, 'shape': (3,), }", raw(std::vector<double>{1, 2, 3})),
                       "c.npy");
  EXPECT_EQ(row.rows(), 1);
  EXPECT_EQ(row(0, 2), 3.0);
}

TEST(NpyMatrix, RefusesWhatItCannotReadWithTheReason) {
  const std::string six = raw(std::vector<double>(6, 1.0));
  EXPECT_THAT(refusal("not a numpy file at all"), HasSubstr("bad magic"));
  EXPECT_THAT(refusal(npy("{'descr': '<i8', 'fortran_order': False, 'shape': (2, 3), }", six)),
              HasSubstr("dtype '<i8' is not supported"));
  EXPECT_THAT(refusal(npy("{'descr': '>f8', 'fortran_order': False, 'shape': (2, 3), }", six)),
              HasSubstr("dtype '>f8'"));
  EXPECT_THAT(refusal(npy("{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3), }", six)),
              HasSubstr("Fortran order"));
  EXPECT_THAT(refusal(npy("{'descr': '<f8', 'fortran_order': False, 'shape': (1, 2, 3), }", six)),
              HasSubstr("3 dimensions"));
  EXPECT_THAT(refusal(npy("{'descr': '<f8', 'fortran_order': False, 'shape': (0, 3), }", "")),
              HasSubstr("empty"));
  // The header promises more values than the bytes hold (or fewer): refused, nothing read.
  EXPECT_THAT(refusal(npy("{'descr': '<f8', 'fortran_order': False, 'shape': (1000000000, 3), }", six)),
              HasSubstr("not the 1000000000 x 3 values"));
  EXPECT_THAT(refusal(npy("{'descr': '<f8', 'fortran_order': False, 'shape': (1, 3), }", six)),
              HasSubstr("48 bytes"));
  EXPECT_THAT(refusal(npy("{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999999999999999, 3), }", six)),
              HasSubstr("overflows"));
  EXPECT_THAT(refusal(npy("{'descr': '<f8', 'fortran_order': False, }", six)), HasSubstr("no 'shape'"));
  EXPECT_THAT(refusal(npy("{'descr': '<f8', 'fortran_order': False, 'shape': 6, }", six)), HasSubstr("not a tuple"));
  // A header length beyond the file, and a truncated preamble.
  std::string lying = npy("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }", six);
  lying[8] = '\xFF';
  lying[9] = '\x7F';
  EXPECT_THAT(refusal(lying), HasSubstr("exceeds the file"));
  EXPECT_THAT(refusal(std::string("\x93NUMPY\x01\x00", 8)), HasSubstr("bad magic"));
  std::string version9 = npy("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }", six);
  version9[6] = 9;
  EXPECT_THAT(refusal(version9), HasSubstr("version 9"));
}

}  // namespace
