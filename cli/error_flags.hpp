#pragma once
// Library errors name their parameter (`l2`, `meta_batch`, `grid`); a CLI user
// should read the flag they typed (`--l2`, `--meta-batch`, `--size`).

#include <CLI/CLI.hpp>

#include "intent/common/error.hpp"

namespace intent::cli {

/// `error` with its field shown as the flag of the verb `app` ran (the deepest
/// parsed subcommand, then its parents): "--" + the field with '_' as '-', or
/// else the flag a parameter of another name is given by (`grid` is `--size`,
/// `max_iterations` and `at_steps` are `--steps`, `kappa` is `--risk`, ...),
/// whichever that verb has. An error about a file, a field already spelled as
/// a flag, or one no flag of the verb gives, comes back as it was.
Error with_flag(const CLI::App& app, const Error& error);

}  // namespace intent::cli
