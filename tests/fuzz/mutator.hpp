#pragma once
// The mutation engine of the seeded fuzz driver (fuzz_readers.cpp): turns inputs of a pool
// (the corpus and what the run kept) into new ones by byte flips, inserted, deleted and
// duplicated ranges, splices between two inputs, line edits, long runs and the target's
// dictionary tokens (odd numbers, separators, quotes, CR, NUL, TOML brackets). Every choice
// comes from one std::mt19937_64, so a seed reproduces a run input for input.

#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace opshock::fuzz {

class Mutator {
 public:
  // `dictionary`: tokens to insert or to put in place of a number; `max_bytes`: the longest
  // input made (longer results are cut).
  Mutator(std::uint64_t seed, std::vector<std::string> dictionary, std::size_t max_bytes);

  // A new input: `base` changed by one to eight mutations, some of which splice in text of an
  // entry of `pool` (not empty).
  std::string mutate(const std::string& base, const std::vector<std::string>& pool);

  // A uniform index below n (n > 0), from the same generator.
  std::size_t index_below(std::size_t n);

 private:
  void mutate_once(std::string& input, const std::vector<std::string>& pool);
  // Position in [0, size], biased to line starts and field boundaries half the time.
  std::size_t position(const std::string& input);
  const std::string& token();

  std::mt19937_64 random_;
  std::vector<std::string> dictionary_;
  std::size_t max_bytes_;
};

// Tokens every target's dictionary starts with: numbers at the edges of double and integer
// ranges, nan and inf spellings, empty fields, separators, quotes, comment and line-end bytes,
// NUL, a byte-order mark and invalid UTF-8.
std::vector<std::string> common_tokens();

}  // namespace opshock::fuzz
