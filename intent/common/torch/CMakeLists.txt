# The LibTorch helpers shared by the trainers (MandRIL, FLO): model files and
# checkpoint state. Its own target so only torch code links or compiles it.
add_library(intent_torch_common model_archive.cpp model_inspect.cpp data_parallel.cpp meta_loop.cpp)
target_link_libraries(intent_torch_common PUBLIC intent_common ${TORCH_LIBRARIES})
target_precompile_headers(intent_torch_common PRIVATE <torch/torch.h>)
