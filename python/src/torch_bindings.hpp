#pragma once
// The pieces of intent._intent_torch (torch_module.cpp), one binding file per area, and what more
// than one of them uses.

#include <pybind11/pybind11.h>
#include <nlohmann/json.hpp>

namespace intent::python {

namespace py = pybind11;

/// `j` as the Python value json.loads gives.
inline py::object json_to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

void bind_reward_priors(py::module_& m);     ///< RewardPrior (bind_priors.cpp)
void bind_goal_classifiers(py::module_& m);  ///< GoalClassifier (bind_goals.cpp)
void bind_evaluation(py::module_& m);        ///< eval_irl, eval_plan, goal_eval (bind_eval.cpp)

}  // namespace intent::python
