#include "common/torch/model_inspect.hpp"

#include <algorithm>

#include "common/error.hpp"
#include "common/model_metadata.hpp"
#include "common/torch/model_archive.hpp"

namespace intent {

ArchiveContents inspect_archive(const std::string& path) {
  torch::serialize::InputArchive archive;
  read_archive(path, archive);
  ArchiveContents out;
  std::vector<std::string> keys = archive.keys();
  std::sort(keys.begin(), keys.end());
  NamedTensors all;
  for (const std::string& key : keys) {
    c10::IValue value;
    try {
      if (!archive.try_read(key, value)) continue;
    } catch (const c10::Error&) {
      throw Error(path, key, "cannot be read from the archive");
    }
    if (key == "metadata" && value.isString()) out.metadata = parse_model_metadata(value.toStringRef(), path, "");
    if (!value.isTensor()) continue;
    const torch::Tensor t = value.toTensor();
    out.tensors.push_back(
        {key, t.sizes().vec(), std::string(c10::toString(t.scalar_type())), tensors_digest({{key, t}})});
    all.emplace_back(key, t);
  }
  out.digest = tensors_digest(all);
  return out;
}

}  // namespace intent
