// intent.GoalClassifier: goal classifiers learned from a few images of success (FLO, the concept posterior).

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>
#include <opencv2/imgproc.hpp>

#include "intent/common/error.hpp"
#include "intent/goals/flo.hpp"
#include "intent/goals/images.hpp"
#include "python/src/errors.hpp"
#include "python/src/numpy_eigen.hpp"
#include "python/src/torch_bindings.hpp"

namespace intent::python {

using goals::GoalClassifier;

namespace {

// Images as the model's input: a uint8 array [N, H, W, 3] (or one [H, W, 3]), RGB, or a list of paths.
std::vector<cv::Mat> model_images(const py::object& images, int px) {
  std::vector<cv::Mat> out;
  std::string notice;
  if (py::isinstance<py::array>(images)) {
    // uint8 as it is; floats in [0, 1] scaled by 255 (a silent cast would turn them into black images); else refused.
    py::array raw = images.cast<py::array>();
    const char kind = raw.dtype().kind();
    if (kind == 'f') {
      const auto f = raw.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
      const double* v = f.data();
      for (py::ssize_t i = 0; i < f.size(); ++i)
        if (!(v[i] >= 0.0 && v[i] <= 1.0))
          throw Error("", "images", "expected floating-point pixels in [0, 1] (or uint8), got " + std::to_string(v[i]));
      py::array_t<std::uint8_t> scaled(std::vector<py::ssize_t>(f.shape(), f.shape() + f.ndim()));
      for (py::ssize_t i = 0; i < f.size(); ++i)
        scaled.mutable_data()[i] = static_cast<std::uint8_t>(std::lround(255.0 * v[i]));
      raw = scaled;
    } else if (raw.dtype().kind() != 'u' || raw.dtype().itemsize() != 1) {
      throw Error("", "images",
                  std::string("expected uint8 pixels (or floats in [0, 1]), got dtype kind '") + kind + "'");
    }
    const auto a = raw.cast<py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>>();
    if ((a.ndim() != 4 && a.ndim() != 3) || a.shape(a.ndim() - 1) != 3)
      throw Error("", "images", "expected a uint8 array of shape (N, H, W, 3) or (H, W, 3), RGB; got " + shape_text(a));
    const bool one = a.ndim() == 3;
    const int n = one ? 1 : static_cast<int>(a.shape(0));
    const int h = static_cast<int>(a.shape(one ? 0 : 1)), w = static_cast<int>(a.shape(one ? 1 : 2));
    if (h == 0 || w == 0) throw Error("", "images", "expected images of at least 1 x 1 pixels; got " + shape_text(a));
    for (int i = 0; i < n; ++i) {
      const cv::Mat rgb(h, w, CV_8UC3, const_cast<std::uint8_t*>(a.data()) + static_cast<std::size_t>(i) * h * w * 3);
      cv::Mat bgr;
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
      out.push_back(goals::to_model_input(bgr, px, "images[" + std::to_string(i) + "]", &notice));
    }
  } else {
    for (const py::handle path : images) out.push_back(goals::read_model_image(path.cast<std::string>(), px, &notice));
  }
  if (out.empty()) throw Error("", "images", "expected at least one image");
  return out;
}

// [N]: `score` of `images` (converted to the model's input) computed with the GIL released.
py::array_t<double> per_image(const goals::GoalClassifier& c, const py::object& images,
                              std::vector<double> (goals::GoalClassifier::*score)(const std::vector<cv::Mat>&) const) {
  const std::vector<cv::Mat> input = model_images(images, c.image_px());
  std::vector<double> v;
  {
    py::gil_scoped_release release;
    v = (c.*score)(input);
  }
  return to_numpy(Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()))));
}

// A posterior model's 10 most probable groups of hypotheses as dicts; [] for a FLO model.
py::list hypotheses_of(const goals::GoalClassifier& c) {
  py::list out;
  if (const goals::ConceptPosterior* p = c.posterior())
    for (const goals::HypothesisSummary& h : p->summary(10)) {
      py::dict d;
      d["text"] = h.text;
      d["family"] = worlds::to_string(h.mean.family);
      d["concept"] = h.mean.spec();
      d["also"] = h.also_mean ? py::object(py::str(h.also_mean->spec())) : py::object(py::none());
      d["mass"] = h.mass;
      d["spread_px"] = h.spread_px;
      out.append(d);
    }
  return out;
}

// A posterior model's explanation of its positives as a dict; None for a FLO model.
py::object explanation_of(const goals::GoalClassifier& c) {
  const goals::ConceptPosterior* p = c.posterior();
  if (!p) return py::none();
  const goals::Explanation& e = p->explanation();
  py::dict d;
  d["explained"] = e.explained, d["reasons"] = e.reasons, d["detected"] = e.detected, d["confidence"] = e.confidence;
  d["warns"] = e.warns(), d["text"] = e.text();
  return d;
}

// GoalClassifier::familiarity of `images` as a dict, or None.
py::object familiarity_of(const GoalClassifier& c, const py::object& images) {
  const std::vector<cv::Mat> pictures = model_images(images, c.image_px());
  std::optional<goals::FamiliarityCheck> check;
  {
    py::gil_scoped_release release;
    check = c.familiarity(pictures);
  }
  return check ? json_to_python(check->to_json()) : py::none();
}

}  // namespace

// FLO goal classifiers.
void bind_goal_classifiers(py::module_& m) {
  py::class_<GoalClassifier>(m, "GoalClassifier", R"doc(
A FLO goal classifier: a meta-learned prior (from `intent goal meta-train`), or
a classifier learned from a few images of success with GoalClassifier.learn.

Examples
--------
>>> import glob
>>> positives = sorted(glob.glob("data/goals/examples/near/positives/*.png"))
>>> goal = intent.GoalClassifier.learn("data/goals/posterior.pt", positives)
>>> goal.method, goal.score(positives[:2]).shape
('posterior', (2,))
>>> goal.hypotheses[0]["family"]
'near'
>>> goal.explanation["text"], goal.hypotheses[0]["text"]
('explains 5/5 positives', 'near: cyan ring within 17.0 px ± 1.4 of the red cross: 1.00')
)doc")
      .def_static("load", &GoalClassifier::load, py::arg("path"), "Reads a prior or classifier (.pt).")
      .def_static(
          "learn",
          [](const py::object& prior, const py::object& images, std::optional<int> steps) {
            const GoalClassifier p = py::isinstance<py::str>(prior) ? GoalClassifier::load(prior.cast<std::string>())
                                                                    : prior.cast<GoalClassifier>();
            const std::vector<cv::Mat> positives = model_images(images, p.image_px());
            py::gil_scoped_release release;
            return p.adapted(positives, steps ? *steps : -1);
          },
          py::arg("prior"), py::arg("images"), py::arg("steps") = py::none(), R"doc(
A classifier of the concept shown by `images` (positives only): uint8 [N, H, W, 3]
RGB (floats in [0, 1] are scaled by 255; other dtypes are refused), or a list of
image paths. prior: a GoalClassifier or the path of one.
steps: adaptation steps (default: the prior's). Releases the GIL.)doc")
      .def(
          "score",
          [](const GoalClassifier& c, const py::object& images) {
            return per_image(c, images, &GoalClassifier::probabilities);
          },
          py::arg("images"), "[N]: p(success) of each image (uint8 [N, H, W, 3] RGB, or paths). Releases the GIL.")
      .def(
          "log_odds",
          [](const GoalClassifier& c, const py::object& images) {
            return per_image(c, images, &GoalClassifier::log_odds);
          },
          py::arg("images"),
          "[N]: the log-odds of success of each image, finite where p(success) rounds to 0 or 1. Releases the GIL.")
      .def_property_readonly("method", &GoalClassifier::method,
                             "\"flo\" (a meta-learned head adapted by gradient steps) or \"posterior\" (the concept "
                             "posterior over detected objects)")
      .def_property_readonly(
          "hypotheses", &hypotheses_of,
          "A posterior model's most probable goal hypotheses (at most 10, most probable first) as dicts: text, "
          "family, concept (its spec at the posterior mean), also (a conjunction's second atom, or None), mass, "
          "spread_px; [] for other models")
      .def_property_readonly(
          "explanation", &explanation_of,
          "A posterior model's account of its positives as a dict: explained and detected (a bool per positive: "
          "the top hypothesis holds there; some object was confidently detected), reasons (a str per positive: "
          "why the top hypothesis does not hold there, '' where it does; [] for a model written before reasons), "
          "confidence (that the goal is one the grammar can state, against the positives being random scenes), "
          "warns (whether goal learn warns), text (e.g. 'explains 4/5: positive 2 is not explained by the top "
          "hypothesis (2: ...)'); None for FLO")
      .def("familiarity", &familiarity_of, py::arg("images"), R"doc(
Whether `images` (uint8 [N, H, W, 3] RGB, or paths) look like the pictures this
prior was trained on, as goal learn reports it: a dict of confidence (the share
of held-out training pictures at least as far as the images' median), familiar
(a bool per image), warns and text; None for a model without the record
(priors written before it; learned classifiers). Releases the GIL.)doc")
      .def(
          "save", [](const GoalClassifier& c, const std::string& path) { c.save(path, nlohmann::json::object()); },
          py::arg("path"), "Writes the classifier (.pt), atomically.")
      .def_property_readonly("image_px", &GoalClassifier::image_px, "The side of the square input images, in px")
      .def_property_readonly(
          "metadata", [](const GoalClassifier& c) { return json_to_python(c.metadata()); },
          "The model file's metadata as a dict");
}

}  // namespace intent::python
