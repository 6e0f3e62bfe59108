// intent model info: what a model file or checkpoint holds, and one digest of
// all its tensors, so that two runs' parameters can be compared bit for bit.

#include <cinttypes>
#include <cstdio>
#include <memory>

#include "cli/verbs.hpp"
#include "intent/common/torch/model_inspect.hpp"

namespace intent::cli {
namespace {

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

}  // namespace

void add_model_verb(CLI::App& app) {
  CLI::App* model = app.add_subcommand("model", "Inspect model files and checkpoints");
  model->require_subcommand(1);
  struct Args {
    std::string file;
    bool tensors = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* info = model->add_subcommand(
      "info",
      "Print, as JSON, the metadata of a model file (.pt) or checkpoint (.ckpt), its tensor count and\n"
      "a 64-bit FNV-1a digest over every tensor's name, shape and bytes: equal digests, equal parameters.");
  info->add_option("file", args->file, "Model file or checkpoint")->required();
  info->add_flag("--tensors", args->tensors, "Also list each tensor's name, shape, type and digest");
  info->callback([args] {
    const ArchiveContents contents = inspect_archive(args->file);
    nlohmann::json out{{"file", args->file},
                       {"metadata", contents.metadata},
                       {"tensors", contents.tensors.size()},
                       {"digest", hex(contents.digest)}};
    if (args->tensors) {
      nlohmann::json list = nlohmann::json::array();
      for (const StoredTensor& t : contents.tensors)
        list.push_back({{"name", t.name}, {"shape", t.shape}, {"dtype", t.dtype}, {"digest", hex(t.digest)}});
      out["tensor_list"] = list;
    }
    std::printf("%s\n", out.dump(1).c_str());
  });
}

}  // namespace intent::cli
