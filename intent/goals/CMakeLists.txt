# FLO goal classifiers (DESIGN §5). The torch-free parts (concept tasks, image
# input, metrics) and the LibTorch parts share one target; the PCH pays for
# <torch/torch.h> once.
add_library(intent_goals
  concept_tasks.cpp
  cell_head.cpp
  anchored_head.cpp
  images.cpp
  image_set.cpp
  familiarity.cpp
  metrics.cpp
  flo_calibration.cpp
  goal_net_spec.cpp
  goal_net.cpp
  concept_grammar.cpp
  concept_unmet.cpp
  concept_posterior.cpp
  concept_posterior_io.cpp
  concept_posterior_fit.cpp
  flo_config.cpp
  flo_meta_train.cpp
  flo_training_data.cpp
  goal_classifier.cpp
  posterior_prior.cpp
  baselines.cpp)
target_link_libraries(intent_goals PUBLIC intent_worlds intent_torch_common PRIVATE opencv_imgcodecs)
target_precompile_headers(intent_goals PRIVATE <torch/torch.h>)
