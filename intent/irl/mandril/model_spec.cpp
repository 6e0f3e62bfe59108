#include "intent/irl/mandril/model_spec.hpp"

#include <algorithm>

#include "intent/common/enum_names.hpp"
#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"

namespace intent::irl::mandril {

namespace {

constexpr std::array<EnumName<Architecture>, 6> kArchitectureNames{{{Architecture::Linear, "linear"},
                                                                    {Architecture::Mlp, "mlp"},
                                                                    {Architecture::Cnn, "cnn"},
                                                                    {Architecture::Cell, "cell"},
                                                                    {Architecture::Typed, "typed"},
                                                                    {Architecture::TypedPixels, "typed-pixels"}}};

}  // namespace

std::string to_string(Architecture a) { return name_of(kArchitectureNames, a); }

bool is_typed(Architecture a) { return a == Architecture::Typed || a == Architecture::TypedPixels; }

bool reads_pixels(Architecture a) {
  return a == Architecture::Cnn || a == Architecture::Cell || a == Architecture::TypedPixels;
}

bool reads_any_grid_size(Architecture a) { return a == Architecture::Cell || a == Architecture::TypedPixels; }

Architecture parse_architecture(const std::string& name, const std::string& field) {
  return value_of(kArchitectureNames, name, field);
}

int typed_terrain_columns(const std::vector<std::string>& feature_names, const std::string& file) {
  const auto is_object = [](const std::string& name) { return name.rfind(kObjectColumnPrefix, 0) == 0; };
  const auto first = std::find_if(feature_names.begin(), feature_names.end(), is_object);
  if (first == feature_names.end()) return -1;
  for (auto it = first; it != feature_names.end(); ++it)
    if (!is_object(*it))
      throw Error(file, "feature_names[" + std::to_string(it - feature_names.begin()) + "]",
                  "expected the object-type columns (\"" + std::string(kObjectColumnPrefix) +
                      "...\") after every other column, got \"" + *it + "\" after \"" + *first + "\"");
  return static_cast<int>(first - feature_names.begin());
}

void check_model_spec(const ModelSpec& s) {
  if (!reads_pixels(s.architecture) && s.n_features < 1)
    throw Error("", "architecture", "a " + to_string(s.architecture) + " reward needs per-state features");
  if (s.architecture == Architecture::TypedPixels && (s.n_terrain < 1 || s.n_terrain > 16))
    throw Error("", "n_terrain",
                "a typed-pixels reward reads 1 to 16 terrain types, got " + std::to_string(s.n_terrain));
  if (s.architecture == Architecture::Typed && (s.n_terrain < 1 || s.n_terrain >= s.n_features))
    throw Error("", "n_terrain",
                "a typed reward needs terrain columns and object-type columns, got " + std::to_string(s.n_terrain) +
                    " terrain of " + std::to_string(s.n_features) + " features");
  if (s.n_features < 0 || s.n_features > 4096) throw Error("", "n_features", "expected a feature count in [0, 4096]");
  if (s.hidden < 1 || s.hidden > 4096) throw Error("", "hidden", "expected a width in [1, 4096]");
  if (reads_pixels(s.architecture) && (s.grid < 1 || s.grid > 256 || s.cell_px < 1 || s.cell_px > 64))
    throw Error("", "grid", "a pixel reward model needs a grid size in [1, 256] and a cell size in [1, 64]");
}

ModelSpec model_spec_from_metadata(const nlohmann::json& metadata, const std::string& path) {
  const JsonField m = JsonField(metadata, path, "metadata").at("model");
  ModelSpec spec;
  spec.architecture = parse_architecture(m.at("architecture").string(), "metadata.model.architecture");
  spec.n_features = static_cast<int>(m.at("n_features").integer(0, 4096));
  spec.grid = static_cast<int>(m.at("grid").integer(0, 256));
  spec.cell_px = static_cast<int>(m.at("cell_px").integer(0, 64));
  spec.hidden = static_cast<int>(m.at("hidden").integer(1, 4096));
  if (m.has("n_terrain")) spec.n_terrain = static_cast<int>(m.at("n_terrain").integer(0, 4096));
  try {
    check_model_spec(spec);
  } catch (const Error& e) {
    throw Error(path, "metadata.model." + e.field(), e.message());
  }
  return spec;
}

}  // namespace intent::irl::mandril
