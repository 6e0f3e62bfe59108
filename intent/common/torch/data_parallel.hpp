#pragma once
// The meta-gradient of a batch of tasks computed across MPI ranks (see
// intent/common/distributed.hpp): each rank adds blocks (its tasks' gradients and a
// few scalars such as losses), every rank receives every block in rank order
// and sums them in that one order, so that all ranks take the same step.
//
// Includes LibTorch: include this only from the torch translation units.

#include <vector>

#include <torch/torch.h>

namespace intent {

class GradientBlocks {
 public:
  /// `trained`: the tensors the optimizer steps, whose .grad the blocks hold.
  /// `scalars`: how many numbers each block carries besides the gradient.
  GradientBlocks(std::vector<torch::Tensor> trained, int scalars);

  /// Appends a block: `gradients` (the trained tensors' shapes, in their
  /// order; an undefined tensor counts as zero) and `scalars` (exactly the
  /// count given). Throws c10::Error on a count or shape mismatch.
  void add(const std::vector<torch::Tensor>& gradients, const std::vector<double>& scalars);

  /// Gathers the blocks of every rank, sets each trained tensor's .grad to
  /// the sum of all blocks (accumulated in double, block by block in rank
  /// then insertion order) and returns the sums of the scalars. Clears the
  /// blocks. One block per task makes the result independent of the number
  /// of ranks, bit for bit. Throws intent::Error if a rank is gone.
  std::vector<double> reduce();

 private:
  std::vector<torch::Tensor> trained_;
  int scalars_;
  std::int64_t n_ = 0;  ///< gradient values per block
  std::vector<double> blocks_;
};

}  // namespace intent
