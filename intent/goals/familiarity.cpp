#include "intent/goals/familiarity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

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
  const auto far = static_cast<double>(std::count(familiar.begin(), familiar.end(), false));
  return confidence < kUnfamiliarConfidence || far > kUnfamiliarShare * static_cast<double>(familiar.size());
}

std::string FamiliarityCheck::text() const {
  std::string out = confidence < kUnfamiliarConfidence ? "the positives do not look like the images the prior was "
                                                         "trained on"
                                                       : "the positives look like the images the prior was trained on";
  out += " (confidence " + fixed2(confidence) + ")";
  std::vector<std::size_t> far;
  for (std::size_t k = 0; k < familiar.size(); ++k)
    if (!familiar[k]) far.push_back(k + 1);
  if (far.empty()) return out;
  std::string which;
  for (std::size_t k : far) which += (which.empty() ? "" : ", ") + std::to_string(k);
  // Past a few, the places would drown the message: the count says it.
  if (far.size() > 8) which = std::to_string(far.size()) + " of the " + std::to_string(familiar.size());
  return out + (far.size() == 1 ? "; positive " + which + " lies" : "; positives " + which + " lie") +
         " farther than every held-out training image";
}

FamiliarityCheck both(const FamiliarityCheck& a, const FamiliarityCheck& b) {
  if (a.familiar.size() != b.familiar.size()) throw Error("", "familiarity", "expected checks of the same images");
  FamiliarityCheck c;
  c.confidence = std::min(a.confidence, b.confidence);
  for (std::size_t k = 0; k < a.familiar.size(); ++k) c.familiar.push_back(a.familiar[k] && b.familiar[k]);
  return c;
}

nlohmann::json FamiliarityCheck::to_json() const {
  return {{"confidence", confidence}, {"familiar", familiar}, {"warns", warns()}, {"text", text()}};
}

Familiarity Familiarity::fit(const std::vector<std::vector<float>>& fit,
                             const std::vector<std::vector<float>>& held_out) {
  if (fit.size() < kFamiliarityNeighbours || held_out.empty())
    throw Error(
        "", "familiarity",
        "expected " + std::to_string(kFamiliarityNeighbours) + " or more training images to fit and one to rank");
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
  // The bank is kept to 0.001 standard deviations: a prior's file holds it as text, and the distances it
  // serves rank pictures, which three decimals of a z-score do not change.
  for (const std::vector<float>& row : fit) {
    std::vector<double> z = f.standardised(row);
    for (double& v : z) v = std::round(v * 1000.0) / 1000.0;
    f.bank.push_back(std::move(z));
  }
  for (const std::vector<float>& row : held_out) f.reference.push_back(f.distance(row));
  std::sort(f.reference.begin(), f.reference.end());
  return f;
}

std::vector<double> Familiarity::standardised(const std::vector<float>& row) const {
  if (row.size() != mean.size())
    throw Error(
        "", "familiarity",
        "expected an embedding of " + std::to_string(mean.size()) + " numbers, got " + std::to_string(row.size()));
  std::vector<double> z(row.size());
  for (std::size_t j = 0; j < row.size(); ++j) z[j] = (row[j] - mean[j]) / scale[j];
  return z;
}

double Familiarity::distance(const std::vector<float>& row) const {
  const std::vector<double> z = standardised(row);
  std::vector<double> distances;
  for (const std::vector<double>& b : bank) {
    double sum = 0;
    for (std::size_t j = 0; j < z.size(); ++j) sum += (z[j] - b[j]) * (z[j] - b[j]);
    distances.push_back(std::sqrt(sum / static_cast<double>(z.size())));
  }
  const std::size_t k = std::min(kFamiliarityNeighbours, distances.size());
  std::partial_sort(distances.begin(), distances.begin() + static_cast<std::ptrdiff_t>(k), distances.end());
  return std::accumulate(distances.begin(), distances.begin() + static_cast<std::ptrdiff_t>(k), 0.0) /
         static_cast<double>(k);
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

nlohmann::json Familiarity::to_json() const {
  return {{"mean", mean}, {"scale", scale}, {"bank", bank}, {"reference", reference}};
}

Familiarity Familiarity::from_json(const JsonField& field) {
  Familiarity f;
  f.mean = field.at("mean").numbers();
  if (f.mean.empty()) field.at("mean").fail("a non-empty array");
  f.scale = field.at("scale").numbers(static_cast<long>(f.mean.size()));
  const JsonField bank = field.at("bank");
  for (std::size_t i = 0; i < bank.array_size(); ++i)
    f.bank.push_back(bank.at(i).numbers(static_cast<long>(f.mean.size())));
  if (f.bank.size() < kFamiliarityNeighbours)
    bank.fail("at least " + std::to_string(kFamiliarityNeighbours) + " embeddings");
  f.reference = field.at("reference").numbers();
  if (f.reference.empty()) field.at("reference").fail("a non-empty array");
  for (double s : f.scale)
    if (!(s > 0)) field.at("scale").fail("positive numbers");
  if (!std::is_sorted(f.reference.begin(), f.reference.end())) field.at("reference").fail("ascending numbers");
  return f;
}

}  // namespace intent::goals
