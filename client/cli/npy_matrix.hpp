#pragma once
// A 1-D or 2-D array of little-endian doubles (or floats) in NumPy's .npy format (versions 1 to
// 3, C order), as numpy.save writes it: what a Python pipeline hands to `frogger refine --server
// --candidates c.npy`. Hostile bytes get an InputError naming the source and the reason, never
// a read past the end or an allocation the bytes do not back.

#include <string>
#include <string_view>

#include <Eigen/Core>

namespace frogger::cli {

/// Rows × columns of the array in `bytes` (a 1-D array of n values is one row of n). InputError
/// "<source>: ..." for anything else: a bad magic or header, a dtype other than '<f8'/'<f4',
/// Fortran order, more than two dimensions, a zero size, or a data size that differs from the
/// shape's.
Eigen::MatrixXd parse_npy_matrix(std::string_view bytes, const std::string& source);

}  // namespace frogger::cli
