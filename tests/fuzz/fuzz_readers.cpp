// The seeded random-mutation fuzz driver of opshock's input readers (docs/verification.md): runs a
// target's reader on its corpus, then on inputs mutated from it, until --max-inputs or
// --max-seconds, and reports how many were tried, accepted and rejected with the documented
// error. A finding (an undocumented exception, a broken post-condition, a crash or a hang)
// writes the input to a file, prints its path and the seed, and exits 1. `--replay FILE` runs
// one input.
//
//   fuzz_readers TARGET CORPUS_DIR [--seed N] [--max-inputs N] [--max-seconds S]
//                [--max-bytes N] [--findings-dir DIR] [--input-timeout-s S]
//   fuzz_readers TARGET --replay FILE

#include "tests/fuzz/fuzz_targets.hpp"
#include "tests/fuzz/mutator.hpp"

#include <CLI/CLI.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

// Present (non-null) in a sanitizer build: called when a sanitizer reports an error and exits.
extern "C" void __sanitizer_set_death_callback(void (*callback)(void)) __attribute__((weak));

namespace {

namespace fs = std::filesystem;
using opshock::fuzz::FuzzTarget;
using opshock::fuzz::Outcome;
using opshock::fuzz::Verdict;

constexpr int kExitFinding = 1;
constexpr int kExitUsage = 2;
constexpr std::size_t kMaxPool = 1000;  // inputs kept for mutation, the corpus included
constexpr std::size_t kMaxRejectionKinds = 100000;  // bounds a long run's memory

// What a crash handler writes: the input being run and the file and message prepared for it.
// Signal handlers and the sanitizers' death callback can reach nothing else, hence a global;
// it is written only by the driver's loop, before each input.
struct CrashRecord {
  const char* volatile data = nullptr;
  volatile std::size_t size = 0;
  char path[4096] = {};
  char message[8192] = {};
};
CrashRecord g_crash;

void write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t written = ::write(fd, data, size);
    if (written <= 0) return;
    data += written;
    size -= static_cast<std::size_t>(written);
  }
}

// Async-signal-safe: open, write, close.
void save_crashing_input() {
  if (g_crash.data == nullptr) return;
  const int fd = ::open(g_crash.path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    write_all(fd, g_crash.data, g_crash.size);
    ::close(fd);
  }
  write_all(STDERR_FILENO, g_crash.message, std::strlen(g_crash.message));
  g_crash.data = nullptr;
}

extern "C" void on_sanitizer_death() { save_crashing_input(); }

extern "C" void on_fatal_signal(int signal_number) {
  save_crashing_input();
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

extern "C" void on_hang(int) {
  constexpr char kText[] = "fuzz: an input ran longer than --input-timeout-s\n";
  write_all(STDERR_FILENO, kText, sizeof kText - 1);
  save_crashing_input();
  ::_exit(kExitFinding);
}

// Crashes and hangs keep their input: a sanitizer build reports through its death callback
// (its own SIGSEGV handler keeps the report), a plain build through signal handlers.
void install_crash_handlers() {
  if (__sanitizer_set_death_callback != nullptr) {
    __sanitizer_set_death_callback(on_sanitizer_death);
  } else {
    for (const int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) std::signal(s, on_fatal_signal);
  }
  std::signal(SIGALRM, on_hang);
}

void copy_text(char* destination, std::size_t capacity, const std::string& text) {
  const std::size_t n = std::min(text.size(), capacity - 1);
  std::memcpy(destination, text.data(), n);
  destination[n] = '\0';
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out.flush()) throw std::runtime_error(path.string() + ": cannot write");
}

// The corpus: every regular file of `directory`, in name order.
std::vector<std::string> read_corpus(const fs::path& directory) {
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::vector<std::string> corpus;
  for (const fs::path& file : files) corpus.push_back(read_file(file));
  if (corpus.empty()) throw std::runtime_error(directory.string() + ": no corpus files");
  return corpus;
}

// The kind of a rejection, so that an input reaching a check no earlier input reached (a cheap
// stand-in for new coverage) is kept for mutation: of the message's first problem, the first
// letters outside quotes and parentheses, which hold values and names taken from the input
// (everything from the first to the last double quote is dropped).
std::string rejection_kind(const std::string& message) {
  constexpr std::size_t kKindLetters = 48;
  std::string text = message;
  const std::size_t line_end = text.find('\n');  // "N configuration problems:\n  first\n..."
  if (line_end != std::string::npos) {
    const std::size_t next = text.find('\n', line_end + 1);
    text = text.substr(line_end + 1, next == std::string::npos ? next : next - line_end - 1);
  }
  const std::size_t source = text.find(opshock::fuzz::kFuzzSource);
  if (source != std::string::npos) text.erase(0, source + opshock::fuzz::kFuzzSource.size());
  if (!text.empty() && text[0] == '"') text.erase(0, 1);  // shock table "SOURCE": ...
  const std::size_t first_quote = text.find('"');
  if (first_quote != std::string::npos) text.erase(first_quote, text.rfind('"') - first_quote + 1);
  std::string kind;
  int parentheses = 0;
  for (const char c : text) {
    if (c == '(') {
      ++parentheses;
    } else if (c == ')' && parentheses > 0) {
      --parentheses;
    } else if (parentheses == 0 && std::isalpha(static_cast<unsigned char>(c))) {
      kind += c;
    } else if (parentheses == 0 && c == ' ' && !kind.empty() && kind.back() != ' ') {
      kind += c;
    }
    if (kind.size() >= kKindLetters) break;
  }
  return kind;
}

struct RunStatistics {
  long inputs = 0;
  long accepted = 0;
  long rejected = 0;
  double slowest_s = 0.0;
  std::set<std::string> rejection_kinds;
};

struct Finding {
  std::string what;
};

// Runs one input: its outcome, or the Finding of an undocumented exception or broken
// post-condition.
std::variant<Outcome, Finding> run_one(const FuzzTarget& target, const std::string& input) {
  try {
    return target.run(input);
  } catch (const opshock::fuzz::InvariantViolation& violation) {
    return Finding{std::string("accepted, but a post-condition fails: ") + violation.what()};
  } catch (const std::exception& error) {
    return Finding{std::string("undocumented exception: ") + error.what()};
  } catch (...) {
    return Finding{"an exception not derived from std::exception"};
  }
}

int replay(const FuzzTarget& target, const fs::path& file) {
  const std::string input = read_file(file);
  const auto result = run_one(target, input);
  if (const auto* finding = std::get_if<Finding>(&result)) {
    std::cout << "fuzz " << target.name << ": FINDING on " << file.string() << ": "
              << finding->what << "\n";
    return kExitFinding;
  }
  const Outcome& outcome = std::get<Outcome>(result);
  std::cout << "fuzz " << target.name << ": " << file.string() << ": "
            << (outcome.verdict == Verdict::kAccepted ? "accepted" : "rejected: " + outcome.message)
            << "\n";
  return 0;
}

struct FuzzOptions {
  fs::path corpus_dir;
  std::uint64_t seed = 1;
  long max_inputs = 1000000000;
  double max_seconds = 10.0;
  std::size_t max_bytes = 64 * 1024;
  fs::path findings_dir = ".";
  unsigned input_timeout_s = 30;
};

int fuzz(const FuzzTarget& target, const FuzzOptions& options) {
  const std::vector<std::string> corpus = read_corpus(options.corpus_dir);
  fs::create_directories(options.findings_dir);
  std::vector<std::string> pool = corpus;
  opshock::fuzz::Mutator mutator(options.seed, target.dictionary(), options.max_bytes);
  RunStatistics statistics;
  const std::string tag = std::string(target.name) + "-seed" + std::to_string(options.seed);
  const fs::path crash_path = options.findings_dir / ("crash-" + tag + ".txt");
  copy_text(g_crash.path, sizeof g_crash.path, crash_path.string());
  copy_text(g_crash.message, sizeof g_crash.message,
            "fuzz " + std::string(target.name) + ": CRASH with --seed " +
                std::to_string(options.seed) + "; the input is in " + crash_path.string() +
                " (replay: fuzz_readers " + std::string(target.name) + " --replay FILE)\n");
  install_crash_handlers();

  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const auto elapsed_s = [&] {
    return std::chrono::duration<double>(Clock::now() - start).count();
  };
  // The corpus as it is first, then mutations.
  for (std::size_t next_seed = 0;
       statistics.inputs < options.max_inputs &&
       (next_seed < corpus.size() || elapsed_s() < options.max_seconds);) {
    // A mutation of a corpus entry half the time, else of any input kept.
    const std::vector<std::string>& bases = mutator.index_below(2) == 0 ? corpus : pool;
    const std::string input = next_seed < corpus.size()
                                  ? corpus[next_seed++]
                                  : mutator.mutate(bases[mutator.index_below(bases.size())], pool);
    g_crash.size = input.size();
    g_crash.data = input.data();
    ::alarm(options.input_timeout_s);
    const Clock::time_point input_start = Clock::now();
    const auto result = run_one(target, input);
    statistics.slowest_s = std::max(
        statistics.slowest_s, std::chrono::duration<double>(Clock::now() - input_start).count());
    ::alarm(0);
    g_crash.data = nullptr;
    ++statistics.inputs;
    if (const auto* finding = std::get_if<Finding>(&result)) {
      const fs::path path =
          options.findings_dir / ("finding-" + tag + "-input" + std::to_string(statistics.inputs) +
                                  ".txt");
      write_file(path, input);
      std::cout << "fuzz " << target.name << ": FINDING with --seed " << options.seed
                << " at input " << statistics.inputs << ": " << finding->what << "\n"
                << "  the input is in " << path.string() << " (replay: fuzz_readers "
                << target.name << " --replay " << path.string() << ")\n";
      return kExitFinding;
    }
    const Outcome& outcome = std::get<Outcome>(result);
    bool keep = false;
    if (outcome.verdict == Verdict::kAccepted) {
      ++statistics.accepted;
      keep = mutator.index_below(4) == 0;
    } else {
      ++statistics.rejected;
      keep = statistics.rejection_kinds.size() < kMaxRejectionKinds &&
             statistics.rejection_kinds.insert(rejection_kind(outcome.message)).second;
    }
    if (keep) {
      if (pool.size() < kMaxPool) {
        pool.push_back(input);
      } else if (corpus.size() < kMaxPool) {  // replace a kept input, never a corpus entry
        pool[corpus.size() + mutator.index_below(kMaxPool - corpus.size())] = input;
      }  // a corpus of kMaxPool entries or more: nothing is kept
    }
  }
  std::printf("fuzz %s (%s): seed %llu, %ld inputs in %.1f s (corpus %zu): %ld accepted, %ld "
              "rejected with the documented error (%zu%s kinds), 0 findings; slowest input "
              "%.1f ms\n",
              std::string(target.name).c_str(), std::string(target.reader).c_str(),
              static_cast<unsigned long long>(options.seed), statistics.inputs, elapsed_s(),
              corpus.size(), statistics.accepted, statistics.rejected,
              statistics.rejection_kinds.size(),
              statistics.rejection_kinds.size() < kMaxRejectionKinds ? "" : "+",
              statistics.slowest_s * 1e3);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Seeded random-mutation fuzzing of opshock's input readers"};
  std::string target_name;
  std::string corpus_dir;
  std::string replay_file;
  FuzzOptions options;
  std::string findings_dir = ".";
  std::string names;
  for (const FuzzTarget& t : opshock::fuzz::fuzz_targets())
    names += (names.empty() ? "" : ", ") + std::string(t.name);
  app.add_option("target", target_name, "the reader to fuzz: " + names)->required();
  app.add_option("corpus", corpus_dir, "folder of seed inputs (every regular file)");
  app.add_option("--replay", replay_file, "run this one input and report its outcome");
  app.add_option("--seed", options.seed, "seed of the mutations' generator")->capture_default_str();
  app.add_option("--max-inputs", options.max_inputs, "stop after this many inputs")
      ->capture_default_str();
  app.add_option("--max-seconds", options.max_seconds,
                 "stop mutating after this long (the corpus always runs whole)")
      ->capture_default_str();
  app.add_option("--max-bytes", options.max_bytes, "longest mutated input")->capture_default_str();
  app.add_option("--findings-dir", findings_dir, "where a finding's input is written")
      ->capture_default_str();
  app.add_option("--input-timeout-s", options.input_timeout_s,
                 "an input running longer is a finding (a hang)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const FuzzTarget* target = opshock::fuzz::find_fuzz_target(target_name);
  if (target == nullptr) {
    std::cerr << "fuzz_readers: unknown target \"" << target_name << "\"; the targets are "
              << names << "\n";
    return kExitUsage;
  }
  try {
    if (!replay_file.empty()) return replay(*target, replay_file);
    if (corpus_dir.empty()) {
      std::cerr << "fuzz_readers: give a corpus folder or --replay FILE\n";
      return kExitUsage;
    }
    options.corpus_dir = corpus_dir;
    options.findings_dir = findings_dir;
    return fuzz(*target, options);
  } catch (const std::exception& error) {
    std::cerr << "fuzz_readers: " << error.what() << "\n";
    return kExitUsage;
  }
}
