#include "intent/goals/image_set.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include <opencv2/core.hpp>

#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/goals/images.hpp"

namespace intent::goals {

namespace {

// Every image read so far by its path (a folder may serve as several concepts' negatives: each file is
// decoded once, and the pixels are shared), the first conversion's notice and the count of converted files.
struct Conversions {
  std::map<std::string, cv::Mat> read;
  std::string first;
  std::size_t count = 0;
};

// `path` made absolute and normal, for telling whether two names are one file; `path` itself when that fails.
std::string same_file_key(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path key = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : key.string();
}

std::vector<cv::Mat> read_folder(const std::string& dir, int px, std::vector<std::string>& files,
                                 Conversions& conversions) {
  files = image_files(dir);
  std::vector<cv::Mat> images;
  for (const std::string& file : files) {
    const std::string key = same_file_key(file);
    if (const auto seen = conversions.read.find(key); seen != conversions.read.end()) {
      images.push_back(seen->second);
      continue;
    }
    std::string notice;
    images.push_back(conversions.read[key] = read_model_image(file, px, &notice));
    if (notice.empty()) continue;
    if (conversions.count++ == 0) conversions.first = notice;
  }
  return images;
}

// The folders of a concept's negatives: the entry's "negatives" (a folder or a list of folders, relative to
// the set's directory), else the concept's negatives/ when it exists, else none.
std::vector<std::string> negative_folders(const JsonField& entry, const std::string& directory,
                                          const std::string& concept_dir) {
  std::vector<std::string> folders;
  if (entry.has("negatives")) {
    const JsonField negatives = entry.at("negatives");
    if (negatives.json().is_string()) return {worlds::path_in_set(directory, negatives.string())};
    if (negatives.array_size() == 0) negatives.fail("a folder or a non-empty list of folders");
    for (std::size_t k = 0; k < negatives.array_size(); ++k)
      folders.push_back(worlds::path_in_set(directory, negatives.at(k).string()));
    return folders;
  }
  const std::filesystem::path own = std::filesystem::path(concept_dir) / "negatives";
  std::error_code ec;
  if (std::filesystem::exists(own, ec)) folders.push_back(own.string());
  return folders;
}

ImageConcept read_concept(const JsonField& entry, std::size_t i, const std::string& directory, int px,
                          const std::string& index, Conversions& conversions) {
  ImageConcept c;
  c.position = i;
  const std::string dir = entry.at("dir").string();
  c.dir = worlds::path_in_set(directory, dir);
  c.name = entry.has("name") ? entry.at("name").string() : dir;
  if (entry.has("split"))
    c.split = worlds::parse_task_set_split(entry.at("split").string(), index, entry.path() + ".split");
  const std::filesystem::path positives = std::filesystem::path(c.dir) / "positives";
  std::error_code ec;
  if (!std::filesystem::is_directory(positives, ec))
    throw Error(index, entry.path() + ".dir",
                "expected a folder with positives/ (pictures of the goal reached); " + positives.string() +
                    " is not a directory");
  c.positives = read_folder(positives.string(), px, c.positive_files, conversions);
  for (const std::string& folder : negative_folders(entry, directory, c.dir)) {
    std::vector<std::string> files;
    for (cv::Mat& m : read_folder(folder, px, files, conversions)) c.negatives.push_back(std::move(m));
    c.negative_files.insert(c.negative_files.end(), files.begin(), files.end());
  }
  return c;
}

}  // namespace

std::vector<std::size_t> ImageSet::of(worlds::TaskSetSplit split) const {
  std::vector<std::size_t> out;
  for (const ImageConcept& c : concepts)
    if (c.split == split) out.push_back(c.position);
  return out;
}

std::vector<const cv::Mat*> ImageSet::negatives_of(std::size_t c) const {
  std::vector<const cv::Mat*> out;
  const ImageConcept& concept = concepts.at(c);
  if (!concept.negatives.empty()) {
    for (const cv::Mat& m : concept.negatives) out.push_back(&m);
    return out;
  }
  for (const ImageConcept& other : concepts)
    if (other.position != c && other.split == concept.split)
      for (const cv::Mat& m : other.positives) out.push_back(&m);
  return out;
}

std::string image_set_index(const std::string& directory) {
  return (std::filesystem::path(directory) / "images.json").string();
}

ImageSet read_image_set(const std::string& directory, int px, std::string* notice) {
  ImageSet set;
  set.index = image_set_index(directory);
  set.image_px = px;
  const nlohmann::json document = read_json_file(set.index);
  const JsonField root(document, set.index, "");
  root.expect_format("intent.image-set", 1);
  const JsonField concepts = root.at("concepts");
  if (concepts.array_size() == 0) concepts.fail("at least one concept");
  Conversions conversions;
  std::set<std::string> folders;
  for (std::size_t i = 0; i < concepts.array_size(); ++i) {
    set.concepts.push_back(read_concept(concepts.at(i), i, directory, px, set.index, conversions));
    const std::string folder = same_file_key(set.concepts.back().dir);
    if (!folders.insert(folder).second)
      throw Error(set.index, concepts.at(i).path() + ".dir", "expected a folder no other concept names");
  }
  for (const ImageConcept& c : set.concepts)
    if (c.negatives.empty() && set.of(c.split).size() < 2)
      throw Error(set.index, "concepts[" + std::to_string(c.position) + "].dir",
                  "expected a negatives/ folder in " + c.dir + ", or another " + worlds::to_string(c.split) +
                      " concept whose positives serve as its negatives");
  if (notice && conversions.count > 0)
    *notice =
        conversions.first +
        (conversions.count > 1 ? " (and " + std::to_string(conversions.count - 1) + " more images converted)" : "");
  return set;
}

namespace {

// Transform t of the dihedral group of the square: t mod 4 quarter turns clockwise, mirrored first when t >= 4.
cv::Mat dihedral(const cv::Mat& image, int t) {
  cv::Mat out = image.clone();
  if (t >= 4) cv::flip(out, out, 1);
  constexpr cv::RotateFlags kTurns[3] = {cv::ROTATE_90_CLOCKWISE, cv::ROTATE_180, cv::ROTATE_90_COUNTERCLOCKWISE};
  if (t % 4 != 0) cv::rotate(out, out, kTurns[t % 4 - 1]);
  return out;
}

std::string dihedral_name(int t) {
  const std::string turn = t % 4 == 0 ? "" : "turned " + std::to_string(90 * (t % 4));
  return t >= 4 ? (turn.empty() ? "mirrored" : "mirrored, " + turn) : turn;
}

}  // namespace

ImageSet with_dihedral_concepts(const ImageSet& set) {
  ImageSet out = set;
  for (std::size_t c : set.of(worlds::TaskSetSplit::Train)) {
    const ImageConcept& concept = set.concepts[c];
    const std::vector<const cv::Mat*> negatives = set.negatives_of(c);
    // Its negatives as they were: the other concepts of its split are about to include the transformed ones.
    if (concept.negatives.empty())
      for (const cv::Mat* m : negatives) out.concepts[c].negatives.push_back(*m);
    for (int t = 1; t < 8; ++t) {
      ImageConcept turned;
      turned.position = out.concepts.size();
      turned.name = concept.name + " (" + dihedral_name(t) + ")";
      turned.dir = concept.dir;
      turned.split = worlds::TaskSetSplit::Train;
      for (const cv::Mat& m : concept.positives) turned.positives.push_back(dihedral(m, t));
      for (const cv::Mat* m : negatives) turned.negatives.push_back(dihedral(*m, t));
      out.concepts.push_back(std::move(turned));
    }
  }
  return out;
}

void require_positives(const ImageSet& set, const std::vector<std::size_t>& concepts, int shots) {
  for (std::size_t c : concepts)
    if (set.concepts.at(c).positives.size() <= static_cast<std::size_t>(shots))
      throw Error(set.index, "concepts[" + std::to_string(c) + "].dir",
                  "expected more than " + std::to_string(shots) + " positives (K = " + std::to_string(shots) +
                      " for the support and one or more for the query); " + set.concepts.at(c).dir + " has " +
                      std::to_string(set.concepts.at(c).positives.size()));
}

ConceptTask image_task(const ImageSet& set, std::size_t c, int shots, int query, Rng& rng) {
  require_positives(set, {c}, shots);
  const ImageConcept& concept = set.concepts.at(c);
  std::vector<std::size_t> order(concept.positives.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  rng.shuffle(order);
  ConceptTask task;
  const std::size_t k_shots = static_cast<std::size_t>(shots);
  for (std::size_t k = 0; k < k_shots; ++k) task.support.push_back(concept.positives[order[k]]);
  for (std::size_t k = k_shots; k < order.size() && k < k_shots + static_cast<std::size_t>(query); ++k) {
    task.query.push_back(concept.positives[order[k]]);
    task.labels.push_back(1);
  }
  std::vector<const cv::Mat*> negatives = set.negatives_of(c);
  const std::size_t drawn = std::min(negatives.size(), static_cast<std::size_t>(query));
  rng.draw_front(negatives, drawn);
  for (int k = 0; k < query; ++k) {
    const std::size_t pick =
        static_cast<std::size_t>(k) < drawn ? static_cast<std::size_t>(k) : static_cast<std::size_t>(rng.below(drawn));
    task.query.push_back(*negatives[pick]);
    task.labels.push_back(0);
  }
  return task;
}

}  // namespace intent::goals
