// SPDX-License-Identifier: MIT
// A run ended by a signal leaves no temporaries: each scenario runs in a child process that has never
// written an output (so it installs the cleanup afresh, outside doctest's own signal handlers), the
// parent checks how the child ended and what is left in its folder.
//   bdd_output_signals WORK_DIR
#include <dirent.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bdd/sim/output_files.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

namespace {

using bdd::sim::output_batch;

int failures = 0;

void expect(bool ok, const std::string& scenario, const std::string& what) {
  if (ok) return;
  ++failures;
  std::fprintf(stderr, "FAILED %s: %s\n", scenario.c_str(), what.c_str());
}

// The folder's files but the writers' lock file (output_files.hpp), which stays by design.
std::set<std::string> files_in(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().filename() != ".bdd-sim.lock") names.insert(entry.path().filename().string());
  }
  return names;
}

std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_plain(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// A fresh folder holding "old.csv" = "old\n".
std::string fresh_folder(const std::string& work, const std::string& scenario) {
  const std::string dir = work + "/" + scenario;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  write_plain(dir + "/old.csv", "old\n");
  return dir;
}

// Runs child() in a new process and returns its wait status.
template <typename Child>
int in_child(Child child) {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(child());
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

volatile sig_atomic_t own_handler_ran = 0;
extern "C" void own_handler(int) { own_handler_ran = 1; }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: bdd_output_signals WORK_DIR\n");
    return 2;
  }
  const std::string work = argv[1];

  // A signal between add() and commit(): the temporaries go, the old file stays, and the process dies
  // of the signal it got.
  for (const auto& [sig, name] :
       {std::pair{SIGINT, "SIGINT"}, std::pair{SIGTERM, "SIGTERM"}, std::pair{SIGHUP, "SIGHUP"}}) {
    const std::string scenario = std::string("pending at ") + name;
    const std::string dir = fresh_folder(work, scenario);
    const int status = in_child([&, sig = sig] {
      output_batch batch;
      std::string error;
      if (!batch.add(dir + "/old.csv", "new\n", error) || !batch.add(dir + "/figure.svg", "<svg/>\n", error)) return 3;
      if (files_in(dir).size() != 3) return 4;  // old.csv and two temporaries
      ::raise(sig);
      return 5;  // not reached: the signal's default action ends the process
    });
    expect(WIFSIGNALED(status) && WTERMSIG(status) == sig, scenario,
           "the child should die of the signal (wait status " + std::to_string(status) + ")");
    expect(files_in(dir) == std::set<std::string>{"old.csv"}, scenario, "only old.csv should be left");
    expect(contents(dir + "/old.csv") == "old\n", scenario, "old.csv should be unchanged");
  }

  // A signal the caller ignores (nohup) stays ignored: the run goes on and commits.
  {
    const std::string scenario = "SIGTERM ignored by the caller";
    const std::string dir = fresh_folder(work, scenario);
    const int status = in_child([&] {
      ::signal(SIGTERM, SIG_IGN);
      output_batch batch;
      std::string error;
      if (!batch.add(dir + "/old.csv", "new\n", error)) return 3;
      ::raise(SIGTERM);
      return batch.commit(error) ? 0 : 4;
    });
    expect(WIFEXITED(status) && WEXITSTATUS(status) == 0, scenario, "the child should commit and exit 0");
    expect(files_in(dir) == std::set<std::string>{"old.csv"}, scenario, "no temporary should be left");
    expect(contents(dir + "/old.csv") == "new\n", scenario, "old.csv should hold the new text");
  }

  // A handler of the caller's own is not replaced.
  {
    const std::string scenario = "SIGTERM handled by the caller";
    const std::string dir = fresh_folder(work, scenario);
    const int status = in_child([&] {
      ::signal(SIGTERM, own_handler);
      output_batch batch;
      std::string error;
      if (!batch.add(dir + "/old.csv", "new\n", error)) return 3;
      ::raise(SIGTERM);
      if (own_handler_ran == 0) return 4;
      if (files_in(dir).size() != 2) return 5;  // the handler of the caller's own leaves the temporary
      batch.discard();
      return 0;
    });
    expect(WIFEXITED(status) && WEXITSTATUS(status) == 0, scenario,
           "the caller's handler should run and the child exit 0 (wait status " + std::to_string(status) + ")");
    expect(files_in(dir) == std::set<std::string>{"old.csv"}, scenario, "no temporary should be left");
  }

  // After a commit nothing is left to remove, and a later signal removes nothing committed.
  {
    const std::string scenario = "SIGTERM after commit";
    const std::string dir = fresh_folder(work, scenario);
    const int status = in_child([&] {
      output_batch batch;
      std::string error;
      if (!batch.add(dir + "/old.csv", "new\n", error) || !batch.commit(error)) return 3;
      ::raise(SIGTERM);
      return 4;
    });
    expect(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM, scenario, "the child should die of SIGTERM");
    expect(files_in(dir) == std::set<std::string>{"old.csv"}, scenario, "only old.csv should be left");
    expect(contents(dir + "/old.csv") == "new\n", scenario, "old.csv should hold the committed text");
  }

  // More pending temporaries than the handler's table holds: it removes the ones it holds; the rest
  // are left to the next run's sweep (named after this process, which is then gone).
  {
    const std::string scenario = "more temporaries than the table";
    const std::string dir = fresh_folder(work, scenario);
    const std::size_t extra = 3;
    const int status = in_child([&] {
      output_batch batch;
      std::string error;
      for (std::size_t i = 0; i < bdd::sim::max_signal_cleaned_temporaries + extra; ++i) {
        if (!batch.add(dir + "/out" + std::to_string(i) + ".csv", "x\n", error)) return 3;
      }
      ::raise(SIGTERM);
      return 4;
    });
    expect(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM, scenario, "the child should die of SIGTERM");
    expect(files_in(dir).size() == 1 + extra, scenario,
           "old.csv and the " + std::to_string(extra) + " unregistered temporaries should be left, found " +
               std::to_string(files_in(dir).size()));
    // The next run writing one of those targets removes its stale temporary (its process is gone).
    std::string error;
    const std::string last =
        dir + "/out" + std::to_string(bdd::sim::max_signal_cleaned_temporaries + extra - 1) + ".csv";
    expect(bdd::sim::write_text_file(last, "y\n", error), scenario, "a later write should succeed: " + error);
    const auto left = files_in(dir);
    const std::string last_name = last.substr(dir.size() + 1);
    expect(left.size() == 1 + extra && left.count(last_name) == 1 &&
               std::none_of(left.begin(), left.end(),
                            [&](const std::string& n) { return n.rfind(last_name + ".tmp-", 0) == 0; }),
           scenario, "the later run should replace its stale temporary by its file");
  }

  // Two writers of the same file: the second is refused before it writes anything, while the first
  // holds its batch; a writer of another file of the folder (a shard) is not; once the first has
  // committed, the file is free again.
  {
    const std::string scenario = "a second writer of the same file";
    const std::string dir = fresh_folder(work, scenario);
    output_batch first;
    std::string error;
    expect(first.add(dir + "/q_hat.csv", "first\n", error), scenario, "the first writer's add: " + error);
    const int refused = in_child([&] {
      output_batch second;
      std::string why;
      if (second.add(dir + "/q_hat.csv", "second\n", why)) return 3;
      if (why.find("another run is writing it") == std::string::npos) return 4;
      if (!second.add(dir + "/shard-1.csv", "1\n", why)) return 5;  // another file of the folder
      if (!second.commit(why)) return 6;
      return 0;
    });
    expect(WIFEXITED(refused) && WEXITSTATUS(refused) == 0, scenario,
           "the second writer should be refused the same file and take another (child status " +
               std::to_string(refused) + ")");
    expect(first.commit(error), scenario, "the first writer's commit: " + error);
    expect(contents(dir + "/q_hat.csv") == "first\n", scenario, "q_hat.csv should hold the first writer's text");
    const int after = in_child([&] {
      output_batch later;
      std::string why;
      return later.add(dir + "/q_hat.csv", "later\n", why) && later.commit(why) ? 0 : 3;
    });
    expect(WIFEXITED(after) && WEXITSTATUS(after) == 0, scenario, "after the commit the file is free again");
    expect(contents(dir + "/q_hat.csv") == "later\n", scenario, "q_hat.csv should hold the later text");
    // within one process too (the lock is the batch's, not the process's)
    output_batch one, two;
    expect(one.add(dir + "/same.csv", "1\n", error), scenario, "one.add: " + error);
    expect(!two.add(dir + "/same.csv", "2\n", error), scenario, "a second batch of this process should be refused");
    one.discard();
    expect(two.add(dir + "/same.csv", "2\n", error), scenario, "after discard() the file is free: " + error);
  }

  if (failures == 0) std::printf("output signals: every scenario ok\n");
  return failures == 0 ? 0 : 1;
}
