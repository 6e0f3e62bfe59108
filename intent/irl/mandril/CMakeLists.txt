# MandRIL: the LibTorch part of IRL, in its own target so that only what needs
# torch compiles against it (each torch TU costs ~25 s; the PCH pays that once).
# model_spec.cpp is torch-free (the fuzz targets build it without LibTorch).
add_library(intent_mandril
  model_spec.cpp
  reward_model.cpp
  maxent_bridge.cpp
  adaptation.cpp
  training_tasks.cpp
  prior_block.cpp
  meta_train.cpp
  implicit_train.cpp
  reward_prior.cpp)
target_link_libraries(intent_mandril PUBLIC intent_irl intent_torch_common)
target_precompile_headers(intent_mandril PRIVATE <torch/torch.h>)
