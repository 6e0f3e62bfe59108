// intent._intent_torch: the learned models for Python — MandRIL reward priors,
// goal classifiers and the evaluation protocols (LibTorch), one binding file per
// area (torch_bindings.hpp). A module of its own, imported on first use, so that
// `import intent` does not load LibTorch (~0.7 s).

#include <string>

#include <c10/util/Exception.h>
#include <opencv2/core.hpp>

#include "intent/common/error.hpp"
#include "python/src/torch_bindings.hpp"

PYBIND11_MODULE(_intent_torch, m) {
  using namespace intent;
  using namespace intent::python;
  m.doc() = "intent's learned models: MandRIL reward priors and FLO goal classifiers (LibTorch).";
  py::module_::import("intent._intent");  // World and Demos, and the IntentError translation
  // LibTorch's and OpenCV's own errors (an archive it cannot read, a tensor of
  // another shape, an image it cannot convert) reach Python as what they are
  // for a caller: bad input.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const c10::Error& e) {
      const std::string what = e.what_without_backtrace();
      throw Error("", "", "a model or tensor could not be used: " + what.substr(0, what.find('\n')));
    } catch (const cv::Exception& e) {
      throw Error("", "images", "OpenCV could not use an image: " + e.err);
    }
  });
  bind_reward_priors(m);
  bind_goal_classifiers(m);
  bind_evaluation(m);
}
