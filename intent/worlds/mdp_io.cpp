#include "intent/worlds/mdp_io.hpp"

#include <algorithm>
#include <tuple>

#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"

namespace intent::worlds {
namespace {

Eigen::VectorXd to_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::vector<std::string> strings(const JsonField& f, std::size_t n) {
  f.expect_array_size(n);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(f.at(i).string());
  return out;
}

}  // namespace

TabularMdp mdp_from_json(const nlohmann::json& document, const std::string& file) {
  const JsonField root(document, file, "");
  root.expect_format("intent.mdp", 1);
  TabularMdp mdp;
  mdp.n_states = static_cast<int>(root.at("n_states").integer(1, INT32_MAX));
  mdp.n_actions = static_cast<int>(root.at("n_actions").integer(1, 1 << 16));
  const int S = mdp.n_states;
  const int A = mdp.n_actions;
  if (static_cast<std::int64_t>(S) * A > INT32_MAX)
    throw Error(file, "n_states", "n_states * n_actions must stay below 2^31");
  mdp.horizon = static_cast<int>(root.at("horizon").integer(1, 1000000));
  mdp.discount = root.at("discount").number_in(0.0, 1.0, "a number in [0, 1]");
  mdp.start = to_vector(root.at("start").numbers(S));

  const JsonField transitions = root.at("transitions");
  const std::size_t n_entries = transitions.array_size();
  struct Entry {
    std::int32_t row, next;
    double p;
    std::size_t index;
  };
  std::vector<Entry> entries;
  entries.reserve(n_entries);
  for (std::size_t i = 0; i < n_entries; ++i) {
    const JsonField t = transitions.at(i);
    t.expect_array_size(4);
    const int s = static_cast<int>(t.at(0).integer(0, S - 1));
    const int a = static_cast<int>(t.at(1).integer(0, A - 1));
    const int next = static_cast<int>(t.at(2).integer(0, S - 1));
    const double p = t.at(3).number_in(0.0, 1.0);
    entries.push_back({a * S + s, next, p, i});
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) {
    return std::tie(x.row, x.next, x.index) < std::tie(y.row, y.next, y.index);
  });
  SparseRowsBuilder builder(S * A, S, static_cast<std::int64_t>(n_entries));
  std::size_t k = 0;
  for (int row = 0; row < S * A; ++row) {
    for (; k < entries.size() && entries[k].row == row; ++k) {
      if (k > 0 && entries[k - 1].row == row && entries[k - 1].next == entries[k].next)
        throw Error(file, "transitions[" + std::to_string(entries[k].index) + "]",
                    "duplicate of transitions[" + std::to_string(entries[k - 1].index) + "] (same s, a, s')");
      builder.add(entries[k].next, entries[k].p);
    }
    builder.end_row();
  }
  mdp.transitions = builder.finish();

  if (root.has("features")) {
    const JsonField features = root.at("features");
    features.expect_array_size(S);
    const std::size_t F = S > 0 ? features.at(0).array_size() : 0;
    mdp.features.resize(S, static_cast<Eigen::Index>(F));
    for (int s = 0; s < S; ++s) {
      const std::vector<double> row = features.at(s).numbers(static_cast<long>(F));
      for (std::size_t f = 0; f < F; ++f) mdp.features(s, static_cast<Eigen::Index>(f)) = row[f];
    }
    if (root.has("feature_names")) mdp.feature_names = strings(root.at("feature_names"), F);
  }
  if (root.has("reward")) mdp.reward = to_vector(root.at("reward").numbers(S));
  if (root.has("action_names")) mdp.action_names = strings(root.at("action_names"), A);
  if (root.has("grid")) {
    const auto grid = root.at("grid").integers(1, INT32_MAX, 2);
    mdp.grid_rows = static_cast<int>(grid[0]);
    mdp.grid_cols = static_cast<int>(grid[1]);
  }
  validate_mdp(mdp, file);
  return mdp;
}

TabularMdp read_mdp(const std::string& path) { return mdp_from_json(read_json_file(path), path); }

nlohmann::json mdp_to_json(const TabularMdp& mdp) {
  nlohmann::json j = new_document("intent.mdp", 1);
  j["n_states"] = mdp.n_states;
  j["n_actions"] = mdp.n_actions;
  nlohmann::json transitions = nlohmann::json::array();
  for (int s = 0; s < mdp.n_states; ++s)
    for (int a = 0; a < mdp.n_actions; ++a) {
      const int r = mdp.row(s, a);
      for (std::int64_t k = mdp.transitions.row_ptr[r]; k < mdp.transitions.row_ptr[r + 1]; ++k)
        transitions.push_back({s, a, mdp.transitions.col[k], mdp.transitions.value[k]});
    }
  j["transitions"] = transitions;
  j["start"] = std::vector<double>(mdp.start.data(), mdp.start.data() + mdp.start.size());
  j["horizon"] = mdp.horizon;
  j["discount"] = mdp.discount;
  if (mdp.features.size() > 0) {
    nlohmann::json rows = nlohmann::json::array();
    for (int s = 0; s < mdp.n_states; ++s) {
      const Eigen::VectorXd row = mdp.features.row(s).transpose();
      rows.push_back(std::vector<double>(row.data(), row.data() + row.size()));
    }
    j["features"] = rows;
    if (!mdp.feature_names.empty()) j["feature_names"] = mdp.feature_names;
  }
  if (mdp.reward.size() > 0)
    j["reward"] = std::vector<double>(mdp.reward.data(), mdp.reward.data() + mdp.reward.size());
  if (!mdp.action_names.empty()) j["action_names"] = mdp.action_names;
  if (mdp.grid_rows > 0) j["grid"] = {mdp.grid_rows, mdp.grid_cols};
  return j;
}

void write_mdp(const std::string& path, const TabularMdp& mdp) { write_json_file(path, mdp_to_json(mdp)); }

}  // namespace intent::worlds
