// intent: infer what a person wants from a few demonstrations or images, and plan with it.

#include <malloc.h>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#if INTENT_WITH_TORCH
#include <c10/util/Exception.h>  // LibTorch's error type alone, not <torch/torch.h>
#else
#include <cstring>

#include "cli/torch_seams.hpp"
#endif

#include "cli/error_flags.hpp"
#include "cli/verbs.hpp"
#include "intent/common/distributed.hpp"
#include "intent/common/error.hpp"
#include "intent/common/progress.hpp"
#include "intent/common/version.hpp"

namespace {

// Under mpirun or srun only the meta-trainers run; any other verb would run
// P times over the same files. Its words, with the options skipped.
bool distributed_verb(int argc, char** argv) {
  std::vector<std::string> words;
  for (int i = 1; i < argc && words.size() < 2; ++i)
    if (argv[i][0] != '-') words.push_back(argv[i]);
  return (!words.empty() && words[0] == "meta-train") ||
         (words.size() == 2 && words[0] == "goal" && words[1] == "meta-train");
}

// An error on one rank of several stops them all (the others would wait for
// it in the next collective forever).
int fail(int code) {
  intent::distributed::abort_job(code);
  return code;
}

#if !INTENT_WITH_TORCH
// This binary (intent, without LibTorch) runs the verbs that need none; any
// other word, and the help of the whole program (which lists every verb), is
// intent-torch's. Options before the verb are the program's own flags.
bool runs_here(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] == '-') {
      if (std::strcmp(argv[i], "--version") == 0) return true;
      continue;
    }
    for (const char* verb : intent::cli::kTorchFreeVerbs)
      if (std::strcmp(argv[i], verb) == 0) return true;
    return false;
  }
  return false;
}
#endif

// The verbs that need no LibTorch (all that intent runs itself), then those that do.
void add_verbs(CLI::App& app, int argc, char** argv) {
  intent::cli::add_world_verb(app);
  intent::cli::add_demos_verb(app);
  intent::cli::add_infer_verb(app);
  intent::cli::add_score_verb(app);
  intent::cli::add_plan_verb(app);
  intent::cli::add_sprites_verb(app);
  intent::cli::add_scenes_verb(app);
#if INTENT_WITH_TORCH
  intent::cli::add_tasks_verb(app);
  std::string command_line = "intent";
  for (int i = 1; i < argc; ++i) command_line += std::string(" ") + argv[i];
  intent::cli::add_meta_train_verb(app, command_line);
  intent::cli::add_eval_verb(app);
  intent::cli::add_goal_verb(app, command_line);
  intent::cli::add_model_verb(app);
  intent::cli::add_bench_verb(app);
#else
  (void)argc, (void)argv;  // the command line is recorded by the meta-trainers alone
#endif
}

}  // namespace

int main(int argc, char** argv) {
#if !INTENT_WITH_TORCH
  intent::cli::remember_arguments(argc, argv);
  if (!runs_here(argc, argv)) intent::cli::run_in_torch_binary();
#endif
  try {
    intent::distributed::init(&argc, &argv);
  } catch (const intent::Error& e) {  // MPI unusable: this rank cannot take part, so the job stops
    std::fprintf(stderr, "intent: error: %s\n", e.what());
    intent::distributed::abort_job(1);
    return 1;
  }
  // LibTorch allocates and frees many tensors of a few hundred KB per step;
  // glibc serves those with mmap and returns them at once, so every step
  // page-faults its working set back in (measured: 4x the wall time of a
  // goal-classifier fit). Keep them on the heap and keep the heap.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  CLI::App app{
      "intent: infer what a person wants from very little evidence, and plan with it.\n"
      "Run `intent <verb> --help` for the options of each verb."};
  app.set_version_flag("--version", std::string("intent ") + intent::kVersion);
  app.require_subcommand(1);
  app.fallthrough();
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "No progress output");
  add_verbs(app, argc, argv);
  // Rank 0 alone reports: progress, the summary on stdout, the files.
  const bool root = intent::distributed::is_root();
  app.parse_complete_callback([&] { intent::Progress::set_quiet(quiet || !root); });
  if (!root && !std::freopen("/dev/null", "w", stdout)) return fail(2);
  if (intent::distributed::size() > 1 && !distributed_verb(argc, argv)) {
    if (root) std::fprintf(stderr, "intent: error: only meta-train and goal meta-train run under mpirun/srun\n");
    return fail(2);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return fail(2);
  } catch (const intent::Error& e) {
    std::fprintf(stderr, "intent: error: %s\n", intent::cli::with_flag(app, e).what());
    return fail(2);
#if INTENT_WITH_TORCH
  } catch (const c10::Error& e) {
    // Loaders name the file of any archive they cannot read; this is the net
    // under them, so that a damaged model is still bad input, not a crash.
    const std::string what = e.what_without_backtrace();
    std::fprintf(stderr, "intent: error: a model or checkpoint could not be used: %s\n",
                 what.substr(0, what.find('\n')).c_str());
    return fail(2);
#endif
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "intent: error: out of memory\n");
    return fail(1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "intent: internal error: %s\n", e.what());
    return fail(1);
  }
  return intent::cli::exit_status();
}
