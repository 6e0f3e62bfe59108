// Infers the reward of an MDP file from its demonstrations with the installed
// library and prints the state where the inferred reward is highest.
//   consumer MDP.json DEMOS.json

#include <cstdio>

#include "common/error.hpp"
#include "irl/maxent_irl.hpp"
#include "worlds/demonstrations.hpp"
#include "worlds/mdp_io.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer MDP.json DEMOS.json\n");
    return 2;
  }
  try {
    const intent::worlds::TabularMdp mdp = intent::worlds::read_mdp(argv[1]);
    const intent::worlds::Demonstrations demos = intent::worlds::read_demos(argv[2]);
    intent::irl::IrlOptions options;
    options.model = intent::irl::RewardModelKind::Linear;
    const intent::irl::IrlResult fit = intent::irl::maxent_irl(mdp, demos, options);
    Eigen::Index best = 0;
    fit.reward.maxCoeff(&best);
    std::printf("highest reward at state %ld\n", static_cast<long>(best));
  } catch (const intent::Error& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 2;
  }
  return 0;
}
