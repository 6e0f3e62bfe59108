#include "intent/goals/familiarity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "intent/common/error.hpp"

namespace intent::goals {

namespace {

// The share of `sorted` (ascending) at least `value`.
double share_at_least(const std::vector<double>& sorted, double value) {
  const auto first = std::lower_bound(sorted.begin(), sorted.end(), value);
  return static_cast<double>(sorted.end() - first) / static_cast<double>(sorted.size());
}

std::string fixed2(double v) {
  char s[16];
  std::snprintf(s, sizeof s, "%.2f", v);
  return s;
}

}  // namespace

bool FamiliarityCheck::warns() const {
  return confidence < kUnfamiliarConfidence || std::find(familiar.begin(), familiar.end(), false) != familiar.end();
}

std::string FamiliarityCheck::text() const {
  std::string unfamiliar;
  for (std::size_t k = 0; k < familiar.size(); ++k)
    if (!familiar[k]) unfamiliar += (unfamiliar.empty() ? "" : ", ") + std::to_string(k + 1);
  std::string out = confidence < kUnfamiliarConfidence ? "the positives do not look like the images the prior was "
                                                         "trained on"
                                                       : "the positives look like the images the prior was trained on";
  out += " (confidence " + fixed2(confidence) + ")";
  const bool one = unfamiliar.find(',') == std::string::npos;
  if (!unfamiliar.empty())
    out += (one ? "; positive " : "; positives ") + unfamiliar + (one ? " lies" : " lie") +
           " farther than every held-out training image";
  return out;
}

nlohmann::json FamiliarityCheck::to_json() const {
  return {{"confidence", confidence}, {"familiar", familiar}, {"warns", warns()}, {"text", text()}};
}

Familiarity Familiarity::fit(const std::vector<std::vector<float>>& fit, const std::vector<std::vector<float>>& held_out) {
  if (fit.empty() || held_out.empty()) throw Error("", "familiarity", "expected training images to fit and rank");
  const std::size_t d = fit.front().size();
  Familiarity f;
  f.mean.assign(d, 0.0);
  f.scale.assign(d, 0.0);
  for (const std::vector<float>& row : fit) {
    if (row.size() != d) throw Error("", "familiarity", "expected embeddings of one length");
    for (std::size_t j = 0; j < d; ++j) f.mean[j] += row[j] / static_cast<double>(fit.size());
  }
  for (const std::vector<float>& row : fit)
    for (std::size_t j = 0; j < d; ++j) f.scale[j] += std::pow(row[j] - f.mean[j], 2) / static_cast<double>(fit.size());
  // A floor on the scale: a dimension constant on the training images would call any change infinitely far.
  double typical = 0;
  for (double& s : f.scale) s = std::sqrt(s), typical += s / static_cast<double>(d);
  for (double& s : f.scale) s = std::max(s, 0.01 * typical + 1e-6);
  for (const std::vector<float>& row : held_out) f.reference.push_back(f.distance(row));
  std::sort(f.reference.begin(), f.reference.end());
  return f;
}

double Familiarity::distance(const std::vector<float>& row) const {
  if (row.size() != mean.size())
    throw Error("", "familiarity",
                "expected an embedding of " + std::to_string(mean.size()) + " numbers, got " + std::to_string(row.size()));
  double sum = 0;
  for (std::size_t j = 0; j < row.size(); ++j) sum += std::pow((row[j] - mean[j]) / scale[j], 2);
  return std::sqrt(sum / static_cast<double>(row.size()));
}

FamiliarityCheck Familiarity::check(const std::vector<std::vector<float>>& rows) const {
  if (rows.empty()) throw Error("", "familiarity", "expected at least one image");
  std::vector<double> distances;
  for (const std::vector<float>& row : rows) distances.push_back(distance(row));
  FamiliarityCheck c;
  // Per image, only what lies beyond every held-out training image: a percentile of a few hundred is noisy,
  // and a warning a user learns to ignore is worth nothing.
  for (double x : distances) c.familiar.push_back(x <= reference.back());
  std::vector<double> sorted = distances;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  c.confidence = share_at_least(reference, median);
  return c;
}

nlohmann::json Familiarity::to_json() const { return {{"mean", mean}, {"scale", scale}, {"reference", reference}}; }

Familiarity Familiarity::from_json(const JsonField& field) {
  Familiarity f;
  f.mean = field.at("mean").numbers();
  if (f.mean.empty()) field.at("mean").fail("a non-empty array");
  f.scale = field.at("scale").numbers(static_cast<long>(f.mean.size()));
  f.reference = field.at("reference").numbers();
  if (f.reference.empty()) field.at("reference").fail("a non-empty array");
  for (double s : f.scale)
    if (!(s > 0)) field.at("scale").fail("positive numbers");
  if (!std::is_sorted(f.reference.begin(), f.reference.end())) field.at("reference").fail("ascending numbers");
  return f;
}

}  // namespace intent::goals
