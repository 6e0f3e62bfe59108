// Data-parallel meta-training under mpirun (loopback, oversubscribed): the
// same seed and meta-batch give the same parameters for any number of ranks,
// a run resumes under another rank count, and a killed rank stops the job.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "intent/common/torch/model_archive.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/wait_for_file.hpp"

namespace intent {
namespace {

using testing::exists;
using testing::TempDir;

int run(const std::string& command) {
  const int status = std::system((command + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

#ifdef INTENT_SANITIZED_BUILD
// What OpenMPI keeps for the life of a process (its plugins' registries) is
// reported by LeakSanitizer with empty stacks under the fast unwinder (OpenMPI
// has no frame pointers), so the suppressions by library name cannot match:
// the ranks unwind the slow way, and keep their plugins loaded to the end.
const std::string kSanitizerEnvironment =
    "ASAN_OPTIONS=${ASAN_OPTIONS}:fast_unwind_on_malloc=0 OMPI_MCA_mca_base_component_disable_dlclose=1 ";
// Instrumented ranks run several times slower: 1 and 2 ranks check what the
// sanitizers are for (the distributed path's memory, every rank's identity);
// 4 ranks on 2 cores are checked in the plain build.
const std::vector<int> kRankCounts{1, 2};
constexpr bool kSanitized = true;
#else
const std::string kSanitizerEnvironment;
const std::vector<int> kRankCounts{1, 2, 4};
constexpr bool kSanitized = false;
#endif

// mpirun as CI runs it: on loopback, more ranks than cores, and as root.
std::string mpirun(int ranks) {
  return "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader "
         "OMPI_MCA_btl_vader_single_copy_mechanism=none " +
         kSanitizerEnvironment + "mpirun --oversubscribe -np " + std::to_string(ranks) + " ";
}

bool have_mpi() { return INTENT_WITH_MPI && run("command -v mpirun") == 0; }

// Why a test does not run here, or empty. `memory_checked`: the test also runs instrumented. The
// sanitizers are for memory and undefined behaviour on the distributed path, which the MandRIL test
// drives end to end on every rank (it found the MPI stub defect); the others check protocol outcomes
// (resume, a killed rank) that the plain build checks, and instrumented they cost ~6 minutes of CI.
std::string skip_reason(bool memory_checked = false) {
  if (!have_mpi()) return "built without MPI or no mpirun";
  if (kSanitized && !memory_checked) return "checked in the plain build; the instrumented run keeps the MandRIL test";
  return "";
}

// The largest |a - b| / max|a| over the trained tensors of two model files
// (0 when bit-identical), and whether any differs at all.
struct Difference {
  double relative = 0.0;
  bool identical = true;
};
Difference compare_models(const std::string& a, const std::string& b) {
  torch::serialize::InputArchive x, y;
  read_archive(a, x);
  read_archive(b, y);
  Difference d;
  for (const std::string& key : x.keys()) {
    if (key.rfind("param.", 0) != 0 && key.rfind("extra.", 0) != 0) continue;
    const torch::Tensor p = read_tensor(x, key, a).to(torch::kFloat64), q = read_tensor(y, key, b).to(torch::kFloat64);
    EXPECT_EQ(p.sizes(), q.sizes()) << key;
    d.identical = d.identical && torch::equal(p, q);
    const double scale = std::max(p.abs().max().item<double>(), 1e-300);
    d.relative = std::max(d.relative, (p - q).abs().max().item<double>() / scale);
  }
  return d;
}

const std::string kBin = INTENT_BINARY;
const std::string kMandrilOptions =
    " -q meta-train --family grid --model mlp --hidden 16 --meta-batch 4 --inner-lr 0.5 "
    "--learn-alpha --validate-every 0 --seed 2 ";
const std::string kMandril = kMandrilOptions + "--checkpoint-every 0 --iterations ";
const std::string kSpriteMandril =
    " -q meta-train --family sprite --hidden 8 --meta-batch 4 --inner-lr 1 --order 2 "
    "--validate-every 0 --seed 2 --checkpoint-every 0 --iterations ";
const std::string kFlo =
    " -q goal meta-train --family tabletop --meta-batch 4 --shots 1 --query 2 --channels 4 --hidden 4 "
    "--validate-every 0 --seed 3 --checkpoint-every 0 --iterations ";

// Runs a meta-trainer under `ranks` ranks and checks that the job really was
// split: exactly one summary line (rank 0's), saying it ran on `ranks` ranks.
// Identical parameters would prove nothing if every rank trained alone.
void train_distributed(int ranks, const std::string& args) {
  FILE* pipe = ::popen((mpirun(ranks) + kBin + args + " 2>/dev/null").c_str(), "r");
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  const int status = ::pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << ranks << " ranks: " << args;
  const std::string said = "\"ranks\": " + std::to_string(ranks) + ",";
  EXPECT_NE(out.find(said), std::string::npos) << out;
  EXPECT_EQ(out.find("\"iterations\""), out.rfind("\"iterations\"")) << "more than one rank reported:\n" << out;
}

TEST(Distributed, FloGivesBitIdenticalParametersForOneTwoAndFourRanks) {
  if (!skip_reason().empty()) GTEST_SKIP() << skip_reason();
  TempDir dir;
  ASSERT_EQ(run(kBin + kFlo + "8 --out " + dir.file("single.pt")), 0);
  for (int ranks : kRankCounts) {
    const std::string out = dir.file("p" + std::to_string(ranks) + ".pt");
    train_distributed(ranks, kFlo + "8 --out " + out);
    EXPECT_TRUE(compare_models(dir.file("single.pt"), out).identical) << ranks << " ranks";
  }
}

TEST(Distributed, MandrilGivesBitIdenticalParametersForOneTwoAndFourRanks) {
  if (!skip_reason(true).empty()) GTEST_SKIP() << skip_reason(true);
  TempDir dir;
  // The sprite CNN under the sanitizers costs minutes; its distributed path is the grid one's.
  std::vector<std::string> configs{kMandril + "20"};
  if (!kSanitized) configs.push_back(kSpriteMandril + "4");
  for (const std::string& config : configs) {
    ASSERT_EQ(run(kBin + config + " --out " + dir.file("single.pt")), 0);
    for (int ranks : kRankCounts) {
      const std::string out = dir.file("p" + std::to_string(ranks) + ".pt");
      train_distributed(ranks, config + " --out " + out);
      const Difference d = compare_models(dir.file("single.pt"), out);
      EXPECT_TRUE(d.identical) << ranks << " ranks: " << config << ": relative difference " << d.relative;
    }
  }
}

TEST(Distributed, ACheckpointResumesUnderAnotherRankCount) {
  if (!skip_reason().empty()) GTEST_SKIP() << skip_reason();
  TempDir dir;
  ASSERT_EQ(run(kBin + kFlo + "10 --out " + dir.file("whole.pt")), 0);
  ASSERT_EQ(run(mpirun(4) + kBin + kFlo + "5 --out " + dir.file("split.pt")), 0);
  ASSERT_EQ(run(mpirun(2) + kBin + kFlo + "10 --out " + dir.file("split.pt") + " --resume"), 0);
  EXPECT_TRUE(compare_models(dir.file("whole.pt"), dir.file("split.pt")).identical);

  ASSERT_EQ(run(kBin + kMandril + "16 --out " + dir.file("m-whole.pt")), 0);
  ASSERT_EQ(run(mpirun(2) + kBin + kMandril + "8 --out " + dir.file("m-split.pt")), 0);
  ASSERT_EQ(run(kBin + kMandril + "16 --out " + dir.file("m-split.pt") + " --resume"), 0);
  EXPECT_TRUE(compare_models(dir.file("m-whole.pt"), dir.file("m-split.pt")).identical);
}

TEST(Distributed, AKilledRankStopsTheJobWithinSecondsAndTheRunResumes) {
  if (!skip_reason().empty()) GTEST_SKIP() << skip_reason();
  TempDir dir;
  const std::string out = dir.file("killed.pt");
  const std::string command =
      mpirun(2) + kBin + kMandrilOptions + "--checkpoint-every 0.2 --iterations 100000 --out " + out;
  const pid_t launcher = ::fork();
  ASSERT_GE(launcher, 0);
  if (launcher == 0) {
    ::setpgid(0, 0);
    ::execl("/bin/sh", "sh", "-c", ("exec env " + command + " >" + dir.file("log") + " 2>&1").c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  const testing::FileWait waited = testing::wait_for_file(out + ".ckpt", launcher, status);
  if (waited == testing::FileWait::TimedOut) ::kill(-launcher, SIGKILL), ::waitpid(launcher, &status, 0);
  ASSERT_EQ(waited, testing::FileWait::Appeared)
      << (waited == testing::FileWait::ChildEnded ? "the job ended before its first checkpoint: "
                                                  : "no checkpoint within 600 s: ")
      << testing::slurp(dir.file("log"));
  // The ranks are mpirun's children; kill the last one started.
  FILE* ranks = ::popen(("pgrep -n -P " + std::to_string(launcher)).c_str(), "r");
  int rank_pid = 0;
  ASSERT_EQ(std::fscanf(ranks, "%d", &rank_pid), 1);
  ::pclose(ranks);
  ASSERT_EQ(::kill(rank_pid, SIGKILL), 0);
  const auto killed_at = std::chrono::steady_clock::now();
  pid_t done = 0;
  while ((done = ::waitpid(launcher, &status, WNOHANG)) == 0 &&
         std::chrono::steady_clock::now() - killed_at < std::chrono::seconds(30))
    ::usleep(20000);
  if (done == 0) ::kill(-launcher, SIGKILL), ::waitpid(launcher, &status, 0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed_at).count();
  // 30 s is a ceiling against a hang, not a speed target (tests assert no wall-clock times): the outcome is
  // that the job stopped by itself and said it failed.
  ASSERT_NE(done, 0) << "the job hung after a rank was killed (still running after 30 s)";
  std::printf("the job stopped %.2f s after a rank was killed\n", seconds);
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "a job with a dead rank reported success";

  // The last checkpoint is whole, and the run continues from it (to a finite end).
  torch::serialize::InputArchive checkpoint;
  ASSERT_NO_THROW(read_archive(out + ".ckpt", checkpoint));
  const int iteration = static_cast<int>(read_tensor(checkpoint, "iteration", out).item<std::int64_t>());
  const std::string finish =
      mpirun(2) + kBin + kMandril + std::to_string(iteration + 10) + " --out " + out + " --resume";
  EXPECT_EQ(run(finish), 0);
  EXPECT_TRUE(exists(out));
}

}  // namespace
}  // namespace intent
