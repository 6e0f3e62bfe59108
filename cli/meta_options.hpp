#pragma once
// The options both meta-trainers take (meta-train, goal meta-train),
// registered once: the MAML loop, validation, checkpoints, --out, --resume.
// Each verb adds its own (--inner-lr, --learn-alpha and --hidden among them:
// their meaning and defaults differ between the learners).

#include <string>

#include <CLI/CLI.hpp>

#include "intent/common/meta_learning.hpp"

namespace intent::cli {

/// `unit` names what a meta-batch holds ("task", "concept"); `out` and
/// `resume` receive --out (required) and --resume.
void add_meta_learning_options(CLI::App& verb, MetaLearningConfig& config, const std::string& unit, std::string& out,
                               bool& resume);

}  // namespace intent::cli
