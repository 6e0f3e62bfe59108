#include "common/torch/model_inspect.hpp"

#include <algorithm>

#include "common/error.hpp"
#include "common/model_metadata.hpp"
#include "common/torch/model_archive.hpp"

namespace intent {
namespace {

constexpr std::uint64_t kFnvOffset = 1469598103934665603ULL, kFnvPrime = 1099511628211ULL;

void fnv1a(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * kFnvPrime;
}

}  // namespace

ArchiveContents inspect_archive(const std::string& path) {
  torch::serialize::InputArchive archive;
  read_archive(path, archive);
  ArchiveContents out;
  out.digest = kFnvOffset;
  std::vector<std::string> keys = archive.keys();
  std::sort(keys.begin(), keys.end());
  for (const std::string& key : keys) {
    c10::IValue value;
    try {
      if (!archive.try_read(key, value)) continue;
    } catch (const c10::Error&) {
      throw Error(path, key, "cannot be read from the archive");
    }
    if (key == "metadata" && value.isString()) out.metadata = parse_model_metadata(value.toStringRef(), path, "");
    if (!value.isTensor()) continue;
    const torch::Tensor t = value.toTensor().contiguous();
    StoredTensor s{key, t.sizes().vec(), std::string(c10::toString(t.scalar_type())), kFnvOffset};
    fnv1a(s.digest, t.data_ptr(), t.numel() * t.element_size());
    fnv1a(out.digest, key.data(), key.size());
    fnv1a(out.digest, s.shape.data(), s.shape.size() * sizeof(std::int64_t));
    fnv1a(out.digest, &s.digest, sizeof s.digest);
    out.tensors.push_back(std::move(s));
  }
  return out;
}

}  // namespace intent
