#include "intent/common/torch/model_archive.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "intent/common/atomic_file.hpp"
#include "intent/common/digest.hpp"
#include "intent/common/error.hpp"
#include "intent/common/model_metadata.hpp"

namespace intent {

void write_archive(const std::string& path, torch::serialize::OutputArchive& archive) {
  std::ostringstream bytes;
  archive.save_to(bytes);
  write_file_atomic(path, bytes.str());
}

void read_archive(const std::string& path, torch::serialize::InputArchive& archive) {
  const std::string bytes = read_file(path);
  try {
    std::istringstream in(bytes);
    archive.load_from(in);
  } catch (const Error&) {
    throw;
  } catch (const std::exception&) {
    // c10::Error, and what LibTorch's unpickler lets through from a corrupted pickle (std::out_of_range
    // from a map's at(), std::runtime_error): the file's fault, not the program's.
    throw Error(path, "", "not a readable LibTorch archive (truncated or corrupted?)");
  }
}

torch::Tensor read_tensor(torch::serialize::InputArchive& archive, const std::string& key, const std::string& path) {
  torch::Tensor t;
  bool found = false;
  try {
    found = archive.try_read(key, t);
  } catch (const std::exception&) {  // as read_archive: c10::Error or the unpickler's own
    throw Error(path, key, "cannot be read from the archive");
  }
  if (!found) throw Error(path, key, "missing from the archive");
  return t;
}

bool read_value(torch::serialize::InputArchive& archive, const std::string& key, const std::string& path,
                c10::IValue* value) {
  try {
    return archive.try_read(key, *value);
  } catch (const std::exception&) {  // as read_archive: c10::Error or the unpickler's own
    throw Error(path, key, "cannot be read from the archive");
  }
}

namespace {

// The "param." and "extra." tensors of a model file, sorted by name.
NamedTensors stored_tensors(const NamedTensors& params, const NamedTensors& extra) {
  NamedTensors all;
  for (const auto& [name, t] : params) all.emplace_back("param." + name, t.detach());
  for (const auto& [name, t] : extra) all.emplace_back("extra." + name, t.detach());
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return all;
}

}  // namespace

std::uint64_t tensors_digest(const NamedTensors& tensors) {
  Fnv1a h;
  for (const auto& [name, tensor] : tensors) {
    const torch::Tensor t = tensor.contiguous();
    const std::vector<std::int64_t> shape = t.sizes().vec();
    h.add(name.data(), name.size());
    h.add(shape.data(), shape.size() * sizeof(std::int64_t));
    h.add(t.data_ptr(), t.numel() * t.element_size());
  }
  return h.value();
}

void save_model_file(const std::string& path, nlohmann::json metadata, const NamedTensors& params,
                     const NamedTensors& extra) {
  metadata["format"] = "intent.model";
  metadata["version"] = 1;
  metadata["tensor_digest"] = hex16(tensors_digest(stored_tensors(params, extra)));
  torch::serialize::OutputArchive archive;
  archive.write("metadata", c10::IValue(metadata.dump()));
  for (const auto& [name, tensor] : params) archive.write("param." + name, tensor.detach());
  for (const auto& [name, tensor] : extra) archive.write("extra." + name, tensor.detach());
  write_archive(path, archive);
}

ModelFile load_model_file(const std::string& path, const std::string& kind) {
  ModelFile file;
  read_archive(path, file.archive);
  c10::IValue metadata;
  if (!read_value(file.archive, "metadata", path, &metadata) || !metadata.isString())
    throw Error(path, "metadata", "missing: this is not a model written by intent");
  file.metadata = parse_model_metadata(metadata.toStringRef(), path, kind);
  std::vector<std::string> keys = file.archive.keys();
  std::sort(keys.begin(), keys.end());
  NamedTensors stored;
  for (const std::string& key : keys) {
    if (key.rfind("param.", 0) != 0 && key.rfind("extra.", 0) != 0) continue;
    stored.emplace_back(key, read_tensor(file.archive, key, path));
    if (key.rfind("extra.", 0) == 0) file.extra.emplace_back(key.substr(6), stored.back().second);
  }
  // LibTorch does not check the archive's CRCs: a flipped byte in a tensor
  // would load as a wrong weight. The digest written at save catches it.
  if (file.metadata.contains("tensor_digest") && file.metadata["tensor_digest"] != hex16(tensors_digest(stored)))
    throw Error(path, "tensor_digest", "the tensors differ from those written: the file is corrupted");
  return file;
}

void write_checkpoint_header(torch::serialize::OutputArchive& archive, const std::string& config, int iteration,
                             double seconds) {
  archive.write("config", c10::IValue(config));
  archive.write("iteration", torch::tensor(static_cast<std::int64_t>(iteration)));
  archive.write("seconds", torch::tensor(seconds, torch::kFloat64));
}

CheckpointHeader read_checkpoint(const std::string& path, const std::string& config,
                                 torch::serialize::InputArchive& archive) {
  read_archive(path, archive);
  c10::IValue saved;
  if (!read_value(archive, "config", path, &saved) || !saved.isString())
    throw Error(path, "config", "missing: not a checkpoint");
  if (saved.toStringRef() != config)
    throw Error(path, "config", "was written by a run with other settings; resume with the same options");
  CheckpointHeader header;
  header.iteration = static_cast<int>(read_tensor(archive, "iteration", path).item<std::int64_t>());
  header.seconds = read_tensor(archive, "seconds", path).item<double>();
  return header;
}

void save_training_state(const std::string& path, const std::string& config, int iteration, double seconds,
                         const TrainingState& state) {
  torch::serialize::OutputArchive archive;
  write_checkpoint_header(archive, config, iteration, seconds);
  for (std::size_t j = 0; j < state.tensors.size(); ++j)
    archive.write("tensor." + std::to_string(j), state.tensors[j].detach());
  if (state.adam) save_adam(archive, *state.adam, state.trained);
  for (const auto& [name, values] : state.curves) archive.write("curve." + name, vector_tensor(*values));
  write_archive(path, archive);
}

CheckpointHeader restore_training_state(const std::string& path, const std::string& config, TrainingState& state) {
  torch::serialize::InputArchive archive;
  const CheckpointHeader header = read_checkpoint(path, config, archive);
  {
    torch::NoGradGuard no_grad;
    for (std::size_t j = 0; j < state.tensors.size(); ++j) {
      const std::string key = "tensor." + std::to_string(j);
      const torch::Tensor t = read_tensor(archive, key, path);
      if (t.sizes() != state.tensors[j].sizes()) throw Error(path, key, "has the wrong shape for this configuration");
      state.tensors[j].copy_(t);
    }
  }
  if (state.adam) restore_adam(archive, *state.adam, state.trained, path);
  for (auto& [name, values] : state.curves) *values = tensor_vector(read_tensor(archive, "curve." + name, path));
  return header;
}

TrainingRun::TrainingRun(std::string checkpoint, const nlohmann::json& config, TrainingState state)
    : checkpoint_(std::move(checkpoint)),
      state_(std::move(state)),
      began_(std::chrono::steady_clock::now()),
      last_save_(began_) {
  nlohmann::json resumable = config;
  resumable.erase("iterations");
  config_ = resumable.dump();
}

bool TrainingRun::restore(bool resume, const std::string& who) {
  if (!resume || !std::filesystem::exists(checkpoint_)) return false;
  const CheckpointHeader header = restore_training_state(checkpoint_, config_, state_);
  start_ = header.iteration;
  seconds_before_ = header.seconds;
  std::fprintf(stderr, "%s: resuming from %s at iteration %d\n", who.c_str(), checkpoint_.c_str(), start_);
  return true;
}

double TrainingRun::elapsed() const {
  return seconds_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - began_).count();
}

void TrainingRun::save(int iteration) {
  save_training_state(checkpoint_, config_, iteration, elapsed(), state_);
  last_save_ = std::chrono::steady_clock::now();
}

bool TrainingRun::checkpoint_due(double every_s, bool force) const {
  return force || std::chrono::duration<double>(std::chrono::steady_clock::now() - last_save_).count() >= every_s;
}

namespace {
std::string state_key(const torch::Tensor& p) { return c10::guts::to_string(p.unsafeGetTensorImpl()); }
}  // namespace

void save_adam(torch::serialize::OutputArchive& archive, torch::optim::Adam& adam,
               const std::vector<torch::Tensor>& trained) {
  for (std::size_t j = 0; j < trained.size(); ++j) {
    const auto it = adam.state().find(state_key(trained[j]));
    if (it == adam.state().end()) continue;
    const auto& st = static_cast<const torch::optim::AdamParamState&>(*it->second);
    const std::string k = "adam." + std::to_string(j) + ".";
    archive.write(k + "step", torch::tensor(st.step()));
    archive.write(k + "exp_avg", st.exp_avg());
    archive.write(k + "exp_avg_sq", st.exp_avg_sq());
  }
}

void restore_adam(torch::serialize::InputArchive& archive, torch::optim::Adam& adam,
                  const std::vector<torch::Tensor>& trained, const std::string& path) {
  for (std::size_t j = 0; j < trained.size(); ++j) {
    const std::string k = "adam." + std::to_string(j) + ".";
    c10::IValue stored_step;
    if (!read_value(archive, k + "step", path, &stored_step)) continue;  // a tensor Adam has not stepped yet
    if (!stored_step.isTensor()) throw Error(path, k + "step", "expected a tensor");
    const torch::Tensor step = stored_step.toTensor(), m = read_tensor(archive, k + "exp_avg", path),
                        v = read_tensor(archive, k + "exp_avg_sq", path);
    auto st = std::make_unique<torch::optim::AdamParamState>();
    st->step(step.item<std::int64_t>());
    st->exp_avg(m.clone());
    st->exp_avg_sq(v.clone());
    adam.state()[state_key(trained[j])] = std::move(st);
  }
}

torch::Tensor vector_tensor(const std::vector<double>& v) { return torch::tensor(v, torch::kFloat64); }

std::vector<double> tensor_vector(const torch::Tensor& t) {
  const torch::Tensor c = t.to(torch::kFloat64).contiguous();
  return std::vector<double>(c.data_ptr<double>(), c.data_ptr<double>() + c.numel());
}

}  // namespace intent
