#pragma once
// The project's model files (DESIGN §8): LibTorch archives with a JSON
// "metadata" entry ({"format": "intent.model", "version": 1, ...}), the
// parameters as "param.<name>" and any extra tensors as "extra.<name>"; and
// the training-state helpers that checkpoints of every trainer share.
//
// Includes LibTorch: include this only from the torch translation units.

#include <chrono>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <torch/torch.h>
#include <nlohmann/json.hpp>

namespace intent {

using NamedTensors = std::vector<std::pair<std::string, torch::Tensor>>;

/// Writes an archive atomically (temp file + rename). Throws intent::Error on I/O failure.
void write_archive(const std::string& path, torch::serialize::OutputArchive& archive);
/// Reads the archive at `path`. Throws intent::Error naming the file when it
/// is missing, truncated or not a LibTorch archive.
void read_archive(const std::string& path, torch::serialize::InputArchive& archive);
/// The tensor stored under `key`, read into a fresh tensor (reading into a
/// defined one calls set_() on it, which reinterprets storage of another
/// dtype). Throws intent::Error naming `path` and `key` when it is missing.
torch::Tensor read_tensor(torch::serialize::InputArchive& archive, const std::string& key, const std::string& path);
/// The value stored under `key` (false when there is none). Throws intent::Error naming `path` and `key`
/// when it cannot be read: every reader of an archive's entries goes through this or read_tensor, so that
/// a corrupted pickle is bad input (exit 2), whatever LibTorch's unpickler throws for it.
bool read_value(torch::serialize::InputArchive& archive, const std::string& key, const std::string& path,
                c10::IValue* value);

/// FNV-1a 64 over each tensor's name, shape and contiguous bytes, in order:
/// equal digests, equal tensors (bit for bit).
std::uint64_t tensors_digest(const NamedTensors& tensors);

/// Writes a model file: `metadata` plus format and version, `params`, `extra`,
/// and "tensor_digest", the digest of every "param." and "extra." tensor in
/// name order, which load_model_file checks.
void save_model_file(const std::string& path, nlohmann::json metadata, const NamedTensors& params,
                     const NamedTensors& extra);

struct ModelFile {
  nlohmann::json metadata;
  torch::serialize::InputArchive archive;  ///< for the caller's "param.<name>" reads
  NamedTensors extra;                      ///< sorted by name
};
/// Reads a model file and checks format, version, `kind` (e.g. "reward" or
/// "goal", when not empty) and, when the metadata records one, the tensor
/// digest (files written before digests are read unchecked). Throws
/// intent::Error naming the file and field, or saying the file is corrupted.
ModelFile load_model_file(const std::string& path, const std::string& kind = "");

/// Checkpoints of a training run: the resumable configuration (a JSON dump
/// that must match on resume), the iterations done and the seconds spent,
/// then whatever tensors the trainer adds.
void write_checkpoint_header(torch::serialize::OutputArchive& archive, const std::string& config, int iteration,
                             double seconds);
struct CheckpointHeader {
  int iteration = 0;
  double seconds = 0.0;
};
/// Reads the checkpoint at `path` into `archive`. Throws intent::Error naming
/// the file when it is unreadable or was written with another configuration.
CheckpointHeader read_checkpoint(const std::string& path, const std::string& config,
                                 torch::serialize::InputArchive& archive);

/// Everything a trainer's checkpoint holds beyond the header.
struct TrainingState {
  std::vector<torch::Tensor> tensors;  ///< parameters, step sizes, ...: by position, restored in place
  std::vector<torch::Tensor> trained;  ///< the optimizer's parameters, in its order
  torch::optim::Adam* adam = nullptr;
  std::vector<std::pair<std::string, std::vector<double>*>> curves;  ///< restored by name
};
/// Writes a checkpoint (atomic): header, tensors, Adam's moments, curves.
void save_training_state(const std::string& path, const std::string& config, int iteration, double seconds,
                         const TrainingState& state);
/// Restores `state` from the checkpoint at `path`. Throws intent::Error naming
/// the file when it is unreadable, of another configuration, or incomplete.
CheckpointHeader restore_training_state(const std::string& path, const std::string& config, TrainingState& state);

/// The bookkeeping of a resumable training run: its checkpoint file, the
/// configuration a resume must match (all of `config` but "iterations", so a
/// run may be continued to more iterations), the iteration it starts at and
/// the seconds spent before this process.
class TrainingRun {
 public:
  TrainingRun(std::string checkpoint, const nlohmann::json& config, TrainingState state);
  /// With `resume` and an existing checkpoint, restores the state from it and
  /// says so on stderr as `who`; returns whether it did. Throws intent::Error
  /// as restore_training_state does.
  bool restore(bool resume, const std::string& who);
  int start() const { return start_; }
  /// Seconds of training so far, earlier processes included.
  double elapsed() const;
  /// Checkpoints the state after `iteration` iterations.
  void save(int iteration);
  /// Whether a checkpoint is due: `every_s` seconds since the last save (or
  /// since this process began), or `force`.
  bool checkpoint_due(double every_s, bool force) const;

 private:
  std::string checkpoint_;
  std::string config_;
  TrainingState state_;
  int start_ = 0;
  double seconds_before_ = 0.0;
  std::chrono::steady_clock::time_point began_;
  std::chrono::steady_clock::time_point last_save_;
};

/// Adam's moments per trained tensor, saved by position: LibTorch keys its
/// optimizer state by tensor address, which does not survive a restart.
void save_adam(torch::serialize::OutputArchive& archive, torch::optim::Adam& adam,
               const std::vector<torch::Tensor>& trained);
/// Throws intent::Error naming `path` (the archive's file) and the entry that cannot be read.
void restore_adam(torch::serialize::InputArchive& archive, torch::optim::Adam& adam,
                  const std::vector<torch::Tensor>& trained, const std::string& path);

torch::Tensor vector_tensor(const std::vector<double>& v);
std::vector<double> tensor_vector(const torch::Tensor& t);

}  // namespace intent
