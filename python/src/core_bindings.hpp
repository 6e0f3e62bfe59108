#pragma once
// The pieces of intent._intent (core_module.cpp), one binding file per area, and the Python-to-C++
// conversions more than one of them reads.

#include <memory>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <opencv2/core.hpp>

#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/mdp.hpp"

namespace intent::python {

namespace py = pybind11;
/// The MDP class's holder: Solvers keep theirs alive.
using MdpPtr = std::shared_ptr<worlds::TabularMdp>;

/// (states, actions) pairs as Demonstrations. Throws intent::Error naming "demos" when there are none.
worlds::Demonstrations demos_from_pairs(const py::iterable& pairs);
/// `demos` as Demos, the path of an intent.demos file, or (states, actions) pairs (Demos.coerce).
worlds::Demonstrations coerce_demos(const py::object& demos);
/// coerce_demos, checked against `mdp`: throws intent::Error naming `what` when they do not fit.
worlds::Demonstrations to_demos(const py::object& demos, const worlds::TabularMdp& mdp,
                                const std::string& what = "demos");

void bind_errors(py::module_& m);    ///< IntentError (core_module.cpp)
void bind_mdps(py::module_& m);      ///< MDP, Demos (bind_mdp.cpp)
void bind_solver(py::module_& m);    ///< Solver, maxent_loss, maxent_hvp (bind_solver.cpp)
void bind_irl(py::module_& m);       ///< IrlResult, maxent_irl, reward_sd, rewards from files (bind_irl.cpp)
void bind_worlds(py::module_& m);    ///< World (bind_worlds.cpp)
void bind_planning(py::module_& m);  ///< Plan, plan (bind_planning.cpp)
void bind_scenes(py::module_& m);    ///< Scene, scenes (bind_scenes.cpp)

/// [H, W, 3] uint8 RGB of an 8-bit BGR picture (OpenCV's order), as the render() methods return it.
py::array_t<std::uint8_t> rgb_array(const cv::Mat& bgr);

}  // namespace intent::python
