#pragma once
// LZF block compression as used by PCD's `DATA binary_compressed` (the liblzf stream format:
// literal runs and back references into a 8 KiB window). Written from the format description.
#include <cstdint>
#include <string>
#include <vector>

namespace octoclear::world_model::detail {

/// Decompresses `in` into exactly `expected_size` bytes. Returns false when the stream is
/// corrupt (a reference before the start, a run past either end, or a size mismatch).
bool lzfDecompress(const std::uint8_t* in, std::size_t in_size, std::vector<std::uint8_t>& out,
                   std::size_t expected_size);

/// Compresses `in`; deterministic for the same input.
std::vector<std::uint8_t> lzfCompress(const std::uint8_t* in, std::size_t in_size);

}  // namespace octoclear::world_model::detail
