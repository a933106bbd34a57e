// SPDX-License-Identifier: MIT
// bdd-sim: the paper's random-walk MITM experiment end to end, and the tools that take a trained
// Q-hat onto firmware. `bdd-sim SUBCOMMAND --help` describes each subcommand; each lives in a file of
// its own (examples/bdd-sim/SUBCOMMAND.cpp), the options they share in common.cpp.
#include <cstdio>
#include <exception>
#include <string>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "args.hpp"
#include "commands.hpp"
#include "common.hpp"

namespace {
// The subcommands: the top-level usage lists them in this order, and run() dispatches by name.
struct subcommand {
  const char* name;
  cli::command* run;
  const char* summary;  // the usage line after the name
};
constexpr subcommand subcommands[] = {
    {"single", cli::cmd_single, "one instance with and without attack (the paper's Fig. 2)"},
    {"heatmap", cli::cmd_heatmap, "P(detect) and P(false alarm) over agent x adversary episodes (Fig. 3)"},
    {"merge", cli::cmd_merge, "combine heatmap shard files and draw the figures"},
    {"theory", cli::cmd_theory, "empirical BDPM against the theorems' limits; the adversary's drift against t_b"},
    {"delay", cli::cmd_delay, "late and intermittent attacks: detection against the attack lag and fraction, by mode"},
    {"roc", cli::cmd_roc,
     "ROC curves and their areas: BDD's three modes against pooled and per-cell CUSUM, same streams"},
    {"min-samples", cli::cmd_min_samples,
     "P(false alarm) and P(detect) of the latched alarm against min_samples, paper and sequential"},
    {"epsilon", cli::cmd_epsilon,
     "a bootstrap epsilon_bar from the training data alone: coverage and detection against the oracle"},
    {"lqr", cli::cmd_lqr,
     "beyond tables: a model-free LQR agent, a least-squares adversary, the calibrated deviation detector"},
    {"cartpole", cli::cmd_cartpole,
     "beyond tables, nonlinear: the cart-pole, a tile-coded Q-learning agent, a nearest-neighbour adversary"},
    {"plant-drift", cli::cmd_plant_drift,
     "no adversary: the LQR plant changes after training; detection delay, sequential against epoch"},
    {"replay", cli::cmd_replay, "run the detector over a logged trajectory"},
    {"train", cli::cmd_train, "train a Q-hat and export it as CSV and as a C++ header for firmware"},
    {"snapshot", cli::cmd_snapshot, "decode a detector's snapshot (bdd/snapshot.hpp), e.g. one a device saved"},
    {"mdp", cli::cmd_mdp,
     "check an MDP file (the --mdp FILE every simulating subcommand takes), or write the random walk as one"},
};

// "usage: ...", then each subcommand's name in a column of 10 (a longer name and two spaces), then its summary.
std::string top_usage() {
  std::string usage = "usage: bdd-sim SUBCOMMAND [options]\n";
  for (const subcommand& c : subcommands) {
    std::string name = c.name;
    name += name.size() < 10 ? std::string(10 - name.size(), ' ') : std::string("  ");
    usage += "  " + name + c.summary + "\n";
  }
  return usage + "Each takes --help. Exit status: 0 success (replay: no breach), 1 breach (replay), 2 bad input.\n";
}

int run(const std::string& sub, int argc, char** argv) {
  for (const subcommand& c : subcommands) {
    if (sub == c.name) return c.run(argc, argv);
  }
  std::fprintf(stderr, "bdd-sim: unknown subcommand '%s'\n%s", cli::shown(sub).c_str(), top_usage().c_str());
  return 2;
}

// A large MDP's tables are allocated and freed at every detection run (Taxi's plant walks: 14 MB
// each, two a run). Above glibc's mmap threshold each would be a fresh mapping, its pages faulted in
// and unmapped again at every run: a Taxi heatmap spent five sixths of its time so. Kept in the heap,
// and the heap not trimmed, the memory is reused. Results do not depend on it.
void keep_large_allocations_in_the_heap() {
#if defined(__GLIBC__)
  (void)mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest on 64-bit hosts
  (void)mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  keep_large_allocations_in_the_heap();
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fputs(top_usage().c_str(), argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string sub = argv[1];
  try {
    const int status = run(sub, argc, argv);
    // The run's files reach their places together, or none does (a later file failing, or an
    // error after the first was written, leaves every old file as it was).
    std::string error;
    if (!cli::commit_outputs(error)) throw cli::usage_error{error};
    return status;
  } catch (const cli::usage_error& e) {
    cli::discard_outputs();
    // Whatever the message quotes from the command line or a file, the terminal gets no control byte
    // and no megabytes: escaped, and cut at 1000 characters.
    std::string message;
    for (const char c : e.message) {
      if (message.size() >= 1000) {
        message += "...";
        break;
      }
      message +=
          (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) ? cli::shown(std::string(1, c)) : std::string(1, c);
    }
    std::fprintf(stderr, "bdd-sim %s: %s\n", cli::shown(sub).c_str(), message.c_str());
    return 2;
  } catch (const std::exception& e) {
    cli::discard_outputs();
    // A run's error is the model's when a file gave the model: name it.
    std::string model;
    for (int k = 2; k + 1 < argc; ++k) {
      if (std::string(argv[k]) == "--mdp") model = "--mdp " + cli::shown(argv[k + 1]) + ": ";
    }
    std::fprintf(stderr, "bdd-sim %s: %s%s\n", cli::shown(sub).c_str(), model.c_str(), e.what());
    return 2;
  }
}
