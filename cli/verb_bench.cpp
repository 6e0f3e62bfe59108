// intent bench: benchmark tables (DESIGN §9). Figures are measured in the same
// run; each size runs in its own child process so that its peak memory is its own.

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bench/dense_soft_bellman.hpp"
#include "bench/irl_part.hpp"
#include "bench/limit_soft_bellman.hpp"
#include "cli/verbs.hpp"
#include "intent/common/error.hpp"
#include "intent/common/progress.hpp"
#include "intent/common/rng.hpp"
#include "intent/goals/concept_tasks.hpp"
#include "intent/goals/flo.hpp"
#include "intent/irl/experts.hpp"
#include "intent/irl/mandril/mandril.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/irl/soft_bellman.hpp"
#include "intent/worlds/grid_tasks.hpp"
#include "intent/worlds/grid_world.hpp"
#include "intent/worlds/reference_grid.hpp"
#include "intent/worlds/sprite_tasks.hpp"

namespace intent::cli {
namespace {

struct SolverRow {
  int n = 0;
  long states = 0;
  double grad_ms = 0, hvp_ms = 0, limit_ms = 0, dense_ms = -1, updates_per_s = 0, peak_mb = 0;
};

double peak_rss_mb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return -1.0;
}

// Median wall time of `f` in ms over `repeat` runs (or enough to fill ~0.5 s, at least 3, when repeat == 0).
double median_ms(const std::function<void()>& f, int repeat) {
  std::vector<double> times;
  double total = 0.0;
  while (repeat > 0 ? static_cast<int>(times.size()) < repeat
                    : (times.size() < 3 || (total < 500.0 && times.size() < 50))) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    times.push_back(ms);
    total += ms;
  }
  std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
  return times[times.size() / 2];
}

// What `intent bench solver` measures each size with.
struct SolverBenchSettings {
  int horizon = 64;
  int repeat = 0;
  int threads = 1;
  std::size_t policy_cache_bytes = irl::SolverOptions{}.policy_cache_bytes;
};

SolverRow measure_solver(int n, const SolverBenchSettings& settings) {
  const int horizon = settings.horizon, repeat = settings.repeat;
  const worlds::TabularMdp mdp = worlds::reference_gridworld(n, horizon, 0);
  irl::DemoStatistics demos;  // μ_D = 0: the gradient costs the same for any demonstrations
  demos.start = mdp.start;
  demos.visitation = Eigen::VectorXd::Zero(mdp.n_states);
  irl::SolverOptions options;
  options.threads = settings.threads;
  options.policy_cache_bytes = settings.policy_cache_bytes;
  irl::MaxEntObjective objective(mdp, {demos}, options);
  Eigen::VectorXd gradient(mdp.n_states);
  Rng rng(1);
  Eigen::VectorXd tangent(mdp.n_states);
  for (int s = 0; s < mdp.n_states; ++s) tangent[s] = rng.normal();

  SolverRow row;
  row.n = n;
  row.states = mdp.n_states;
  objective.evaluate(mdp.reward, &gradient);  // warm-up: first touch of every array
  row.grad_ms = median_ms([&] { objective.evaluate(mdp.reward, &gradient); }, repeat);
  objective.hvp(tangent);
  row.hvp_ms = median_ms([&] { objective.hvp(tangent); }, repeat);
  row.updates_per_s = static_cast<double>(mdp.n_states) * mdp.n_actions * mdp.horizon / (row.grad_ms * 1e-3);
  row.peak_mb = peak_rss_mb();  // the solver's: before the references below allocate theirs
  {
    bench::LimitSoftBellman limit(mdp);
    Eigen::VectorXd mu(mdp.n_states);
    limit.visitation(mdp.reward.data(), mdp.start.data(), mu.data());
    row.limit_ms = median_ms([&] { limit.visitation(mdp.reward.data(), mdp.start.data(), mu.data()); }, repeat);
  }
  if (mdp.n_states <= 1024) {  // dense matrices beyond this take gigabytes
    const bench::DenseSoftBellman dense(mdp);
    row.dense_ms = median_ms([&] { dense.visitation(mdp.reward, mdp.start); }, std::min(repeat > 0 ? repeat : 3, 3));
  }
  return row;
}

// Runs measure_solver in a child so that peak memory is per size; inline if fork fails.
SolverRow measure_in_child(int n, const SolverBenchSettings& settings) {
  int fds[2];
  if (::pipe(fds) != 0) return measure_solver(n, settings);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]), ::close(fds[1]);
    return measure_solver(n, settings);
  }
  if (pid == 0) {
    ::close(fds[0]);
    const SolverRow r = measure_solver(n, settings);
    char buf[256];
    const int len = std::snprintf(buf, sizeof buf, "%d %ld %.17g %.17g %.17g %.17g %.17g %.17g\n", r.n, r.states,
                                  r.grad_ms, r.hvp_ms, r.limit_ms, r.dense_ms, r.updates_per_s, r.peak_mb);
    if (::write(fds[1], buf, static_cast<std::size_t>(len)) != len) ::_exit(1);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string text;
  char buf[256];
  ssize_t got;
  while ((got = ::read(fds[0], buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(got));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  SolverRow r;
  std::istringstream in(text);
  if (!(in >> r.n >> r.states >> r.grad_ms >> r.hvp_ms >> r.limit_ms >> r.dense_ms >> r.updates_per_s >> r.peak_mb))
    throw Error("", "bench", "the measurement for N=" + std::to_string(n) + " failed (out of memory?)");
  return r;
}

void run_solver_bench(const std::vector<int>& sizes, const SolverBenchSettings& settings) {
  std::printf("Soft value iteration + visitation (one MaxEnt gradient) and its exact HVP\n");
  std::printf(
      "reference gridworld: N x N, 5 actions, slip 0.1, horizon %d, start = left column, r ~ N(0,1) seed 0, "
      "%d thread%s, policy cache %zu MiB, sweeps in %s\n\n",
      settings.horizon, settings.threads, settings.threads == 1 ? "" : "s", settings.policy_cache_bytes >> 20,
      irl::sweep_instruction_set());
  std::printf("| %5s | %8s | %10s | %10s | %8s | %10s | %10s | %12s | %10s | %14s | %8s |\n", "N", "states", "grad ms",
              "HVP ms", "HVP/grad", "limit ms", "grad/limit", "dense ms", "dense/grad", "SA-updates/s", "peak MB");
  std::printf(
      "|------:|---------:|-----------:|-----------:|---------:|-----------:|-----------:|-------------:|-----------:|-"
      "---"
      "-----------:|---------:|\n");
  for (int n : sizes) {
    const SolverRow r = measure_in_child(n, settings);
    char dense[32] = "-", ratio[32] = "-";
    if (r.dense_ms >= 0) {
      std::snprintf(dense, sizeof dense, "%.2f", r.dense_ms);
      std::snprintf(ratio, sizeof ratio, "%.0fx", r.dense_ms / r.grad_ms);
    }
    std::printf("| %5d | %8ld | %10.3f | %10.3f | %7.2fx | %10.3f | %9.2fx | %12s | %10s | %14.3g | %8.1f |\n", r.n,
                r.states, r.grad_ms, r.hvp_ms, r.hvp_ms / r.grad_ms, r.limit_ms, r.grad_ms / r.limit_ms, dense, ratio,
                r.updates_per_s, r.peak_mb);
    std::fflush(stdout);
  }
  std::printf(
      "\nlimit: a single-purpose kernel of the same soft value iteration + visitation (one reward, no batch,\n"
      "threads or HVP; all actions of 8 states at a time per gather, every step's policy stored, -Ofast): the "
      "ceiling.\n"
      "dense: the same log-space algorithm with one dense S x S matrix per action (N <= 32 only).\n"
      "SA-updates/s: states x actions x horizon per gradient evaluation, per second.\n");
}

// bench::IrlPart on 1 and on 2 threads, and on 1 thread with the general sparse path for comparison.
struct IrlPartTimes {
  double one_thread_ms, two_threads_ms, general_ms;
};

IrlPartTimes irl_part_ms(int grid, int horizon, int batch) {
  const auto time_on = [&](int threads, bool deterministic_kernel) {
    irl::SolverOptions options;
    options.threads = threads;
    options.deterministic_kernel = deterministic_kernel;
    bench::IrlPart part(grid, horizon, batch, options);
    return median_ms([&] { part.run(); }, 0);
  };
  IrlPartTimes times{};
  times.one_thread_ms = time_on(1, true);
  times.two_threads_ms = time_on(2, true);
  times.general_ms = time_on(1, false);
  return times;
}

void run_meta_bench(int iterations) {
  std::printf(
      "IRL part of one second-order meta-iteration, batch of 8 (2 batched solves + 1 batched HVP), the sweeps on\n"
      "1 and 2 threads, the deterministic kernel against the general sparse path (targets at 1 thread: grid 8\n"
      "<= 0.4 ms, grid 32 <= 20 ms); sweeps in %s\n\n",
      irl::sweep_instruction_set());
  std::printf(
      "| grid | horizon | states | 1 thread ms | 2 threads ms | 1 / 2 | general path, 1 thread ms | general / kernel "
      "|\n|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (auto [n, t] : {std::pair{8, 16}, std::pair{32, 64}}) {
    const IrlPartTimes times = irl_part_ms(n, t, 8);
    std::printf("| %d | %d | %d | %.3f | %.3f | %.2fx | %.3f | %.2fx |\n", n, t, n * n, times.one_thread_ms,
                times.two_threads_ms, times.one_thread_ms / times.two_threads_ms, times.general_ms,
                times.general_ms / times.one_thread_ms);
    std::fflush(stdout);
  }
  char dir[] = "/tmp/intent-bench-XXXXXX";
  if (!::mkdtemp(dir)) throw Error("", "bench", "cannot create a temporary directory");
  const std::string out = std::string(dir) + "/bench.pt";
  std::printf(
      "\nWhole meta-iterations, default configurations (MandRIL: sprite CNN, batch 8, 1 inner step; FLO: tabletop,\n"
      "batch 8, 5 positives) and grid32.pt's (mlp, head, 3 inner steps, second order, batch 8; target with 2\n"
      "threads: <= 50 ms), tasks of the batch on 1 or 2 worker threads (results bit-identical)\n\n"
      "| trainer | order | threads | ms / meta-iteration | meta-iterations / s | 2 threads / 1 | IRL part ms | IRL "
      "share |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|\n");
  Progress::set_quiet(true);
  // The sprite default at both orders, and the 32×32 grid prior's configuration (data/priors/README.md:
  // mlp 32, head adapted, 3 inner steps with per-element step sizes, second order).
  irl::mandril::MetaTrainConfig grid32;
  grid32.family = irl::mandril::TaskFamily::Grid;
  grid32.grid = 32;
  grid32.architecture = "mlp";
  grid32.adapt = irl::mandril::AdaptedTensors::Head;
  grid32.inner_steps = 3;
  grid32.learn_alpha = grid32.alpha_per_element = true;
  grid32.inner_loss = irl::mandril::InnerLoss::Sum;
  grid32.support_demos = {1, 2, 4, 8};
  grid32.query = irl::mandril::QueryLoss::Expected;
  grid32.inner_lr = 0.3;
  irl::mandril::MetaTrainConfig sprite_first_order;
  sprite_first_order.order = 1;
  for (auto [name, base] : {std::pair{"MandRIL", irl::mandril::MetaTrainConfig{}},
                            std::pair{"MandRIL", sprite_first_order}, std::pair{"MandRIL grid 32", grid32}}) {
    double rate_one = 0.0;
    for (int threads : {1, 2}) {
      irl::mandril::MetaTrainConfig config = base;
      config.iterations = iterations;
      config.threads = threads;
      config.validation_every = 0;
      const auto s = irl::mandril::meta_train(config, out, false);
      const double per = 1e3 * s.seconds / s.iterations, irl = 1e3 * s.irl_seconds / s.iterations;
      if (threads == 1) rate_one = 1e3 / per;
      std::printf("| %s | %d | %d | %.1f | %.2f | %s | %.2f | %.0f%% |\n", name, config.order, threads, per, 1e3 / per,
                  threads == 1 ? "" : (std::to_string(1e3 / per / rate_one).substr(0, 4) + "x").c_str(), irl,
                  100.0 * irl / (per * threads));
    }
  }
  double rate_one = 0.0;
  for (int threads : {1, 2}) {
    goals::FloConfig config;
    config.iterations = std::max(1, iterations / 2);
    config.threads = threads;
    config.validation_every = 0;
    const auto s = goals::flo_meta_train(config, out, false);
    const double per = 1e3 * s.seconds / s.iterations;
    if (threads == 1) rate_one = 1e3 / per;
    std::printf("| FLO | %d | %d | %.1f | %.2f | %s | | |\n", config.order, threads, per, 1e3 / per,
                threads == 1 ? "" : (std::to_string(1e3 / per / rate_one).substr(0, 4) + "x").c_str());
  }
  Progress::set_quiet(false);
  std::filesystem::remove_all(dir);
  std::printf(
      "\nThe rest of a meta-iteration is the network (forward, first and second backward), task sampling and "
      "rendering.\n"
      "IRL share: of the worker threads' time. Target: 2 threads >= 1.7x one thread.\n");
}

struct AdaptArgs {
  std::string reward_prior = "data/priors/sprite.pt";
  std::string grid_typed_prior = "data/priors/grid8-implicit.pt";
  std::string sprite_typed_prior = "data/priors/sprite-implicit.pt";
  std::string goal_prior = "data/goals/flo.pt";
  std::string posterior_prior = "data/goals/posterior.pt";
  int images = 1024;
};

// MAP adaptation of the typed priors (Newton to convergence, irl::linear_map) from K = 4 demonstrations of
// a held-out-type task: the grid prior at 8×8 and 32×32, the sprite prior at 8×8; a table row each.
void print_map_rows(const AdaptArgs& args) {
  struct Case {
    std::string prior, what, target;
    worlds::GridScene scene;
  };
  worlds::GridWorldConfig grid8, grid32;
  grid8.counts = grid32.counts = worlds::ObjectCounts::Random;
  grid32.size = 32;
  worlds::SpriteWorldConfig sprite;
  sprite.counts = worlds::ObjectCounts::Random;
  const std::vector<Case> cases{{args.grid_typed_prior, "grid 8x8", "<= 100 ms",
                                 worlds::generate_grid_split_world(worlds::TaskSplit::TestUnseen, grid8)},
                                {args.grid_typed_prior, "grid 32x32", "<= 1000 ms",
                                 worlds::generate_grid_split_world(worlds::TaskSplit::TestUnseen, grid32)},
                                {args.sprite_typed_prior, "sprite 8x8", "<= 100 ms",
                                 worlds::generate_sprite_world(worlds::TaskSplit::TestUnseen, sprite, 1)}};
  for (const Case& c : cases) {
    const irl::mandril::RewardPrior prior = irl::mandril::RewardPrior::load(c.prior);
    const worlds::TabularMdp mdp = worlds::grid_mdp(c.scene);
    Rng rng(2);
    const worlds::Demonstrations demos =
        irl::sample_demonstrations(mdp, mdp.reward, irl::ExpertKind::Soft, 4, worlds::start_cells(c.scene), rng);
    const double ms = median_ms([&] { prior.map_adapted(c.scene, demos); }, 0);
    const nlohmann::json how = prior.map_adapted(c.scene, demos).metadata().at("adaptation");
    std::printf("| MAP reward of a typed prior from K=4 soft demos, %s (%d Newton steps, 1 thread) | %.1f ms | %s |\n",
                c.what.c_str(), how.at("newton_iterations").get<int>(), ms, c.target.c_str());
  }
}

void run_adapt_bench(const AdaptArgs& args) {
  // MandRIL: a reward from K = 4 demonstrations of a held-out task, 20 inner steps.
  goals::set_compute_threads(1);
  const irl::mandril::RewardPrior prior = irl::mandril::RewardPrior::load(args.reward_prior);
  worlds::SpriteWorldConfig config;
  const worlds::MetaTask task = worlds::SpriteTaskStream(1, worlds::TaskSplit::TestSeen, config).task(0, 0);
  const worlds::TabularMdp mdp = worlds::grid_mdp(task.support);
  Rng rng(2);
  const worlds::Demonstrations demos =
      irl::sample_demonstrations(mdp, mdp.reward, irl::ExpertKind::Optimal, 4, worlds::start_cells(task.support), rng);
  const double reward_ms = median_ms([&] { prior.adapted(task.support, demos, {20}); }, 0);
  const irl::mandril::RewardPrior adapted_reward = prior.adapted(task.support, demos, {20});
  const double posterior_ms = median_ms([&] { adapted_reward.with_posterior(task.support, demos); }, 0);
  const irl::mandril::RewardPrior posterior = adapted_reward.with_posterior(task.support, demos);
  const double sd_ms = median_ms([&] { posterior.reward_sd(task.query); }, 0);

  // FLO: a goal classifier from 5 positives of a held-out concept; then scoring.
  const goals::GoalClassifier flo = goals::GoalClassifier::load(args.goal_prior);
  const goals::ConceptTask concept =
      goals::concept_task(3, worlds::ConceptSplit::Test, {worlds::ConceptFamily::Present}, 5, args.images / 2, 0, 0);
  const int steps = flo.test_steps();
  const double goal_ms = median_ms([&] { flo.adapted(concept.support); }, 0);
  const double goal_one_ms = median_ms([&] { flo.adapted(concept.support, 1); }, 0);
  const goals::GoalClassifier adapted = flo.adapted(concept.support);
  double per_s[2] = {0, 0};
  for (int threads : {1, 2}) {
    goals::set_compute_threads(threads);
    per_s[threads - 1] = args.images / (1e-3 * median_ms([&] { adapted.probabilities(concept.query); }, 3));
  }
  // The concept posterior, on an offset concept (its largest hypothesis tables).
  const goals::GoalClassifier posterior_prior = goals::GoalClassifier::load(args.posterior_prior);
  const goals::ConceptTask offset =
      goals::concept_task(3, worlds::ConceptSplit::Test, {worlds::ConceptFamily::Offset}, 5, args.images / 2, 0, 0);
  goals::set_compute_threads(1);
  const double posterior_learn_ms = median_ms([&] { posterior_prior.adapted(offset.support); }, 0);
  const goals::GoalClassifier posterior_model = posterior_prior.adapted(offset.support);
  double posterior_per_s[2] = {0, 0};
  for (int threads : {1, 2}) {
    goals::set_compute_threads(threads);
    posterior_per_s[threads - 1] = args.images / (1e-3 * median_ms([&] { posterior_model.log_odds(offset.query); }, 3));
  }
  goals::set_compute_threads(1);
  std::printf("| what | figure | target |\n|---|---:|---:|\n");
  std::printf("| reward from K=4 demos with the prior (20 inner steps, 1 thread) | %.1f ms | <= 100 ms |\n", reward_ms);
  std::printf("| its Laplace posterior over the head (exact Hessian, 1 thread) | %.1f ms | <= 20 ms |\n", posterior_ms);
  print_map_rows(args);
  std::printf("| the posterior sd of the reward in another world | %.1f ms | |\n", sd_ms);
  std::printf("| goal classifier from 5 positives (%d step%s, 1 thread) | %.1f ms | <= 50 ms |\n", steps,
              steps == 1 ? "" : "s", goal_ms);
  std::printf("| goal classifier from 5 positives (1 step, 1 thread) | %.1f ms | |\n", goal_one_ms);
  std::printf("| classifier scoring, batched, 1 thread | %.0f images/s | |\n", per_s[0]);
  std::printf("| classifier scoring, batched, 2 threads | %.0f images/s (%.2fx) | >= 2000 images/s |\n", per_s[1],
              per_s[1] / per_s[0]);
  std::printf("| concept posterior from 5 positives of an offset (%zu hypotheses, 1 thread) | %.1f ms | <= 100 ms |\n",
              posterior_model.posterior()->hypotheses().size(), posterior_learn_ms);
  std::printf("| posterior scoring, batched, 1 thread | %.0f images/s | |\n", posterior_per_s[0]);
  std::printf("| posterior scoring, batched, 2 threads | %.0f images/s (%.2fx) | >= 2000 images/s |\n",
              posterior_per_s[1], posterior_per_s[1] / posterior_per_s[0]);
}

}  // namespace

void add_bench_verb(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks that print comparison tables");
  bench->require_subcommand(1);
  struct SolverArgs {
    std::vector<int> sizes{16, 32, 64, 128, 256, 512};
    SolverBenchSettings settings;
    int policy_cache_mb = static_cast<int>(irl::SolverOptions{}.policy_cache_bytes >> 20);
  };
  auto args = std::make_shared<SolverArgs>();
  CLI::App* solver = bench->add_subcommand("solver", "Soft-Bellman solver: ms per gradient and per HVP, memory");
  solver->add_option("--sizes", args->sizes, "Grid sizes N, comma-separated")->delimiter(',')->capture_default_str();
  solver->add_option("--horizon", args->settings.horizon, "Horizon")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  solver->add_option("--repeat", args->settings.repeat, "Timed runs per figure (0: enough for ~0.5 s, at least 3)")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  solver->add_option("--threads", args->settings.threads, "Solver threads")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  solver
      ->add_option("--policy-cache-mb", args->policy_cache_mb,
                   "The solver's policy cache (SolverOptions::policy_cache_bytes), MiB: larger policies are "
                   "recomputed on the forward pass")
      ->check(CLI::Range(0, 1 << 20))
      ->capture_default_str();
  solver->callback([args] {
    for (int n : args->sizes)
      if (n < 2 || n > 8192) throw Error("", "--sizes", "expected grid sizes in [2, 8192], got " + std::to_string(n));
    args->settings.policy_cache_bytes = static_cast<std::size_t>(args->policy_cache_mb) << 20;
    run_solver_bench(args->sizes, args->settings);
  });
  auto meta_iterations = std::make_shared<int>(50);
  CLI::App* meta =
      bench->add_subcommand("meta", "MandRIL: the IRL part of a meta-iteration, and whole meta-iterations");
  meta->add_option("--iterations", *meta_iterations, "Meta-iterations timed per order")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  meta->callback([meta_iterations] { run_meta_bench(*meta_iterations); });
  auto adapt_args = std::make_shared<AdaptArgs>();
  CLI::App* adapt = bench->add_subcommand(
      "adapt",
      "Inference from little evidence: a reward from 4 demos, a goal classifier from 5 positives, scoring rate");
  adapt->add_option("--prior", adapt_args->reward_prior, "MandRIL prior")->capture_default_str();
  adapt->add_option("--grid-typed-prior", adapt_args->grid_typed_prior, "Typed grid prior (MAP rows)")
      ->capture_default_str();
  adapt->add_option("--sprite-typed-prior", adapt_args->sprite_typed_prior, "Typed sprite prior (MAP rows)")
      ->capture_default_str();
  adapt->add_option("--goal-prior", adapt_args->goal_prior, "FLO prior")->capture_default_str();
  adapt->add_option("--posterior-prior", adapt_args->posterior_prior, "Concept-posterior prior (goal posterior-prior)")
      ->capture_default_str();
  adapt->add_option("--images", adapt_args->images, "Images scored per timing")
      ->check(CLI::Range(2, 1000000))
      ->capture_default_str();
  adapt->callback([adapt_args] { run_adapt_bench(*adapt_args); });
  add_plan_bench(*bench);
}

}  // namespace intent::cli
