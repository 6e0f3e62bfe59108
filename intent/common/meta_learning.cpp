#include "intent/common/meta_learning.hpp"

#include <cmath>

#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"

namespace intent {

void MetaLearningConfig::validate_shared(int max_inner_steps) const {
  for (const auto& [value, field] :
       {std::pair{iterations, "iterations"}, {meta_batch, "meta_batch"}, {hidden, "hidden"}})
    require_at_least(value, 1, field);
  require_at_least(threads, 0, "threads");
  require_in_range(inner_steps, 1, max_inner_steps, "inner_steps");
  require_in_range(order, 1, 2, "order");
  require_finite(outer_lr, "outer_lr");
  require_positive(outer_lr, "outer_lr");
  require_at_least(validation_every, 0, "validation_every");
  if (!(clip >= 0 && std::isfinite(clip))) throw Error("", "clip", "expected a finite number >= 0 (0: no clipping)");
  if (!(checkpoint_every_s >= 0 && std::isfinite(checkpoint_every_s)))
    throw Error("", "checkpoint_every_s", "expected a finite number of seconds >= 0");
}

nlohmann::json MetaLearningConfig::shared_json() const {
  return {{"iterations", iterations},
          {"meta_batch", meta_batch},
          {"inner_steps", inner_steps},
          {"inner_lr", inner_lr},
          {"learn_alpha", learn_alpha},
          {"order", order},
          {"outer_lr", outer_lr},
          {"clip", clip},
          {"hidden", hidden},
          {"seed", seed},
          {"validation_every", validation_every}};
}

}  // namespace intent
