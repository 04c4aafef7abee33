#pragma once
/// @file npz.h
/// numpy's .npz archives (a zip of .npy arrays), read and written with
/// libzip: how the MARVEL-style policy's weights ship (numpy reads them
/// with np.load). Only what the weights need: little-endian float32,
/// float64, int32 and int64 arrays in C order.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace dexplore {

/// One array, converted to float.
struct NpyArray {
  std::vector<int64_t> shape;  ///< numpy's shape (empty for a scalar)
  std::vector<float> data;     ///< C order
  int64_t size() const;        ///< product of shape (1 for a scalar)
};

/// Every array of the .npz at `path`, by name (without ".npy").
/// @throws std::invalid_argument naming the file and the problem (missing,
/// not a zip, a member that is not a supported .npy, a shape that does not
/// match its data, more than 256 members or 64 MiB unpacked) and the fix.
std::map<std::string, NpyArray> ReadNpz(const std::string& path);

/// Writes `arrays` as float32 into an uncompressed .npz at `path` (replaced).
/// @throws std::runtime_error if the file cannot be written.
void WriteNpz(const std::string& path, const std::map<std::string, NpyArray>& arrays);

}  // namespace dexplore
