#pragma once
// The fuzz targets: one per reader of opshock's input files, each running the reader's
// parse-from-text path on an input and checking what it documents. An input ends one of three
// ways: accepted (the result meets the reader's post-conditions), rejected with the reader's
// documented error, or a finding: any other exception, or an accepted result that breaks a
// post-condition (InvariantViolation).

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace opshock::fuzz {

// The source name every target gives its reader; messages and results carry it.
inline constexpr std::string_view kFuzzSource = "fuzz-input";

enum class Verdict { kAccepted, kRejected };

struct Outcome {
  Verdict verdict = Verdict::kAccepted;
  std::string message;  // the documented error's text when rejected
};

// An accepted result that breaks a post-condition of its reader.
class InvariantViolation : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

struct FuzzTarget {
  std::string_view name;
  std::string_view reader;  // what it runs, for the report
  // Runs the reader on `input`: the outcome, or throws InvariantViolation (or whatever the
  // reader let escape besides its documented error).
  Outcome (*run)(const std::string& input);
  // Tokens the mutator inserts: common_tokens() and the format's own (keys, columns).
  std::vector<std::string> (*dictionary)();
};

// config (load_config_from_text), shock_table (ShockPulse::parse_csv), modal_csv
// (parse_suspension_modal_csv), measured_modes (parse_measured_modes_csv), rail_file
// (parse_rail_text).
const std::vector<FuzzTarget>& fuzz_targets();
// The target named `name`, or nullptr.
const FuzzTarget* find_fuzz_target(std::string_view name);

}  // namespace opshock::fuzz
