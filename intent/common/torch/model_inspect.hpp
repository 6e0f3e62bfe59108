#pragma once
// What a model file or checkpoint holds, for `intent model info` and for
// comparing two runs' parameters bit for bit. Does not include LibTorch.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace intent {

struct StoredTensor {
  std::string name;
  std::vector<std::int64_t> shape;
  std::string dtype;     ///< LibTorch's name: "double", "float", "long", ...
  std::uint64_t digest;  ///< FNV-1a 64 of its name, shape and contiguous bytes
};

struct ArchiveContents {
  nlohmann::json metadata;            ///< the model metadata; null for a checkpoint
  std::vector<StoredTensor> tensors;  ///< every tensor, sorted by name
  std::uint64_t digest;               ///< FNV-1a 64 over every tensor's name, shape and bytes, in name order
};

/// Reads the archive at `path` (a model file or a checkpoint). Throws
/// intent::Error naming the file when it is missing, truncated, corrupted or
/// not a LibTorch archive, or when a model file's metadata is malformed.
ArchiveContents inspect_archive(const std::string& path);

}  // namespace intent
