#pragma once
// The arrays of a NumPy .npz archive (a zip of .npy files, as numpy.savez writes it stored and
// numpy.savez_compressed deflated), read with minizip: what a Python pipeline hands to
// `frogger refine --server --candidates c.npz`. Bounded: at most 256 entries and 1 GiB
// uncompressed per array (a declared size is checked before anything is allocated, and reading
// stops there), each array parsed by parse_npy_matrix.

#include <map>
#include <string>

#include <Eigen/Core>

namespace frogger::cli {

/// Every array of the archive at `path` by its name without ".npy" ("candidates", or "arr_0"
/// for a positional numpy.savez argument). InputError "<source>: ..." for a file that is not
/// a zip archive, an entry that is not a .npy file or fails to read, or one beyond the bounds.
std::map<std::string, Eigen::MatrixXd> read_npz_matrices(const std::string& path, const std::string& source);

/// The candidates of an .npz: its array "candidates", or its only array when it holds one.
/// InputError naming the arrays it holds otherwise.
Eigen::MatrixXd npz_candidates(const std::string& path, const std::string& source);

}  // namespace frogger::cli
