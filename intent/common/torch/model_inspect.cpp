#include "intent/common/torch/model_inspect.hpp"

#include <algorithm>

#include "intent/common/error.hpp"
#include "intent/common/model_metadata.hpp"
#include "intent/common/torch/model_archive.hpp"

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
    if (!read_value(archive, key, path, &value)) continue;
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
