// parse_npy_matrix (client/cli/npy_matrix.hpp) on .npy bytes written here the way numpy.save
// lays them out (magic, version, little-endian header length, a padded dict header, raw C-order
// data), and on hostile variants of them: each is refused with its reason, never read past.
// read_npz_matrices (npz_archive.hpp) on zip archives written here with minizip's writer, stored
// and deflated as numpy.savez / savez_compressed make them, and on broken ones.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "npy_matrix.hpp"
#include "npz_archive.hpp"

#include <minizip/zip.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <utility>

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

// A zip archive of (entry name, bytes) at `path`; `method` Z_DEFLATED or 0 (stored).
void write_zip(const std::string& path, const std::vector<std::pair<std::string, std::string>>& entries, int method) {
  zipFile zip = zipOpen64(path.c_str(), APPEND_STATUS_CREATE);
  ASSERT_NE(zip, nullptr);
  for (const auto& [name, bytes] : entries) {
    zip_fileinfo info{};
    ASSERT_EQ(zipOpenNewFileInZip64(zip, name.c_str(), &info, nullptr, 0, nullptr, 0, nullptr, method,
                                    method == 0 ? 0 : Z_DEFAULT_COMPRESSION, 0),
              ZIP_OK);
    ASSERT_EQ(zipWriteInFileInZip(zip, bytes.data(), static_cast<unsigned>(bytes.size())), ZIP_OK);
    ASSERT_EQ(zipCloseFileInZip(zip), ZIP_OK);
  }
  ASSERT_EQ(zipClose(zip, nullptr), ZIP_OK);
}

std::string refusal_npz(const std::string& path) {
  try {
    frogger::cli::read_npz_matrices(path, "c.npz");
  } catch (const InputError& error) {
    return error.what();
  }
  return "(accepted)";
}

TEST(NpzArchive, ReadsStoredAndDeflatedArchivesByName) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("frogger_npz_" + std::to_string(static_cast<long>(getpid())));
  std::filesystem::create_directories(dir);
  std::string six(6 * 8, '\0');
  for (int i = 0; i < 6; ++i) {
    const double value = 0.5 * i - 1.0;
    std::memcpy(six.data() + 8 * i, &value, 8);
  }
  const std::string two_by_three = npy("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }", six);
  const std::string row = npy("{'descr': '<f8', 'fortran_order': False, 'shape': (6,), }", six);
  for (const int method : {0, Z_DEFLATED}) {
    const std::string path = (dir / ("a" + std::to_string(method) + ".npz")).string();
    write_zip(path, {{"candidates.npy", two_by_three}, {"other.npy", row}}, method);
    const auto arrays = frogger::cli::read_npz_matrices(path, "c.npz");
    ASSERT_EQ(arrays.size(), 2u);
    const Eigen::MatrixXd& c = arrays.at("candidates");
    ASSERT_EQ(c.rows(), 2);
    ASSERT_EQ(c.cols(), 3);
    EXPECT_EQ(c(1, 2), 1.5);  // value 5 of the C-order data
    EXPECT_EQ(arrays.at("other").cols(), 6);
    EXPECT_EQ(frogger::cli::npz_candidates(path, "c.npz"), c);
  }
  // One array under numpy's positional name is the candidates; two others are ambiguous.
  const std::string single = (dir / "single.npz").string();
  write_zip(single, {{"arr_0.npy", two_by_three}}, Z_DEFLATED);
  EXPECT_EQ(frogger::cli::npz_candidates(single, "c.npz").rows(), 2);
  const std::string two = (dir / "two.npz").string();
  write_zip(two, {{"a.npy", row}, {"b.npy", row}}, 0);
  try {
    frogger::cli::npz_candidates(two, "c.npz");
    ADD_FAILURE() << "accepted an archive without 'candidates'";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("no array 'candidates' (it holds a, b)"));
  }
  // Broken archives: not a zip, an entry that is not .npy, a bad array inside, no entries.
  const std::string text = (dir / "text.npz").string();
  std::ofstream(text) << "PK not a zip at all";
  EXPECT_THAT(refusal_npz(text), HasSubstr("not a .npz (zip) archive"));
  const std::string readme = (dir / "readme.npz").string();
  write_zip(readme, {{"README.txt", "hello"}}, 0);
  EXPECT_THAT(refusal_npz(readme), HasSubstr("entry 'README.txt' is not a .npy array"));
  const std::string bad = (dir / "bad.npz").string();
  write_zip(bad, {{"candidates.npy", "not an npy"}}, Z_DEFLATED);
  EXPECT_THAT(refusal_npz(bad), HasSubstr("entry 'candidates.npy': not a .npy file (bad magic)"));
  // A deflated entry whose bytes were damaged after writing fails its CRC or inflation.
  const std::string damaged = (dir / "damaged.npz").string();
  write_zip(damaged, {{"candidates.npy", two_by_three + std::string(4000, 'x')}}, Z_DEFLATED);
  {
    std::fstream file(damaged, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(60);
    file.write("\xff\xff\xff\xff", 4);
  }
  EXPECT_THAT(refusal_npz(damaged), ::testing::AnyOf(HasSubstr("damaged"), HasSubstr("bad magic"),
                                                      HasSubstr("cannot be opened")));
  std::filesystem::remove_all(dir);
}

}  // namespace
