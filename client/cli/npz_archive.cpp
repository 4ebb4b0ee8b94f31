#include "npz_archive.hpp"

#include <minizip/unzip.h>

#include <cstdint>
#include <memory>
#include <string>

#include "common/error.hpp"
#include "npy_matrix.hpp"

namespace frogger::cli {
namespace {

constexpr std::size_t kMaxEntries = 256;
constexpr std::uint64_t kMaxEntryBytes = std::uint64_t{1} << 30;

struct CloseZip {
  void operator()(void* zip) const { unzClose(zip); }
};

}  // namespace

std::map<std::string, Eigen::MatrixXd> read_npz_matrices(const std::string& path, const std::string& source) {
  const std::unique_ptr<void, CloseZip> zip(unzOpen64(path.c_str()));
  require(zip != nullptr, source + ": not a .npz (zip) archive or cannot be opened");
  unz_global_info64 global{};
  require(unzGetGlobalInfo64(zip.get(), &global) == UNZ_OK, source + ": the zip directory is unreadable");
  require(global.number_entry >= 1, source + ": the .npz archive holds no array");
  require(global.number_entry <= kMaxEntries, source + ": the .npz archive holds " +
                                                  std::to_string(global.number_entry) + " entries, at most " +
                                                  std::to_string(kMaxEntries) + " are read");
  std::map<std::string, Eigen::MatrixXd> arrays;
  int status = unzGoToFirstFile(zip.get());
  while (status == UNZ_OK) {
    unz_file_info64 info{};
    char name[512] = {};
    require(unzGetCurrentFileInfo64(zip.get(), &info, name, sizeof name - 1, nullptr, 0, nullptr, 0) == UNZ_OK,
            source + ": an entry of the zip directory is unreadable");
    std::string entry(name);
    const std::string where = source + ": entry '" + entry + "'";
    require(entry.size() > 4 && entry.compare(entry.size() - 4, 4, ".npy") == 0, where + " is not a .npy array");
    require(info.uncompressed_size <= kMaxEntryBytes,
            where + " is " + std::to_string(info.uncompressed_size) + " bytes uncompressed, more than 1 GiB");
    require(unzOpenCurrentFile(zip.get()) == UNZ_OK, where + ": cannot be opened (encrypted or unsupported)");
    std::string bytes(static_cast<std::size_t>(info.uncompressed_size), '\0');
    std::size_t filled = 0;
    bool failed = false;
    while (filled < bytes.size()) {
      const std::size_t chunk = std::min<std::size_t>(bytes.size() - filled, 1u << 20);
      const int read = unzReadCurrentFile(zip.get(), bytes.data() + filled, static_cast<unsigned>(chunk));
      if (read <= 0) {
        failed = true;
        break;
      }
      filled += static_cast<std::size_t>(read);
    }
    char extra = 0;  // more data than the directory declared: refused, not read on
    const bool longer = !failed && unzReadCurrentFile(zip.get(), &extra, 1) > 0;
    const bool crc_ok = unzCloseCurrentFile(zip.get()) == UNZ_OK;
    require(!failed && !longer && crc_ok, where + ": damaged (its data does not match the zip directory)");
    entry.resize(entry.size() - 4);
    require(arrays.count(entry) == 0, where + " appears twice");
    arrays.emplace(entry, parse_npy_matrix(bytes, where));
    status = unzGoToNextFile(zip.get());
  }
  require(status == UNZ_END_OF_LIST_OF_FILE, source + ": the zip directory is damaged");
  return arrays;
}

Eigen::MatrixXd npz_candidates(const std::string& path, const std::string& source) {
  std::map<std::string, Eigen::MatrixXd> arrays = read_npz_matrices(path, source);
  if (auto it = arrays.find("candidates"); it != arrays.end()) return std::move(it->second);
  if (arrays.size() == 1) return std::move(arrays.begin()->second);
  std::string names;
  for (const auto& [name, matrix] : arrays) names += (names.empty() ? "" : ", ") + name;
  throw InputError(source + ": the .npz archive has no array 'candidates' (it holds " + names +
                   "): save them with numpy.savez(path, candidates=q)");
}

}  // namespace frogger::cli
