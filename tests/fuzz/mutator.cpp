#include "tests/fuzz/mutator.hpp"

#include <algorithm>
#include <utility>

namespace opshock::fuzz {
namespace {

// Bytes that matter to the readers' tokenizers.
constexpr char kSpecialBytes[] = {'\0', '\n', '\r', ',', '"', '\'', '#', '=', '[', ']', '{',
                                  '}', ' ', '\t', '.', '-', '+', 'e', 'E', '0', '9', '\\'};

enum class Mutation {
  kFlipBit,
  kSetByte,
  kDeleteRange,
  kInsertRandom,
  kDuplicateRange,
  kSplice,
  kInsertToken,
  kReplaceNumber,
  kLineEdit,
  kLongRun,
  kCount
};

}  // namespace

std::vector<std::string> common_tokens() {
  return {"0", "-0", "1", "-1", "+1", ".5", "5.", "1e308", "-1e308", "1.7976931348623157e308",
          "2e308", "1e-400", "4.9e-324", "2.2250738585072014e-308", "1e-310", "nan", "-nan",
          "NaN", "inf", "-inf", "+inf", "infinity", "9223372036854775807", "9223372036854775808",
          "-9223372036854775809", "18446744073709551616", "2147483648", "99999999999999999999999",
          "0x1p3", "1e", "e5", "1e+", "--1", "+-1", "1,5", "", ",", ",,", ", ,", "\"", "\"\"",
          "\"a,b\"", "\r", "\r\n", "\n", "\n\n", std::string(1, '\0'), "#", "# comment\n", " ",
          "\t", "\xEF\xBB\xBF", "\xff\xfe", "\xc3\x28", "\xe2\x82", "\x7f"};
}

Mutator::Mutator(std::uint64_t seed, std::vector<std::string> dictionary, std::size_t max_bytes)
    : random_(seed), dictionary_(std::move(dictionary)), max_bytes_(max_bytes) {}

std::size_t Mutator::index_below(std::size_t n) {
  return std::uniform_int_distribution<std::size_t>(0, n - 1)(random_);
}

std::size_t Mutator::position(const std::string& input) {
  if (input.empty()) return 0;
  const std::size_t at = index_below(input.size() + 1);
  if (index_below(2) == 0) return at;
  // Move to the next boundary: after a newline, comma, '=' or blank.
  for (std::size_t p = at; p < input.size(); ++p) {
    const char c = input[p];
    if (c == '\n' || c == ',' || c == '=' || c == ' ') return p + 1;
  }
  return input.size();
}

const std::string& Mutator::token() { return dictionary_[index_below(dictionary_.size())]; }

void Mutator::mutate_once(std::string& input, const std::vector<std::string>& pool) {
  const auto kind = static_cast<Mutation>(index_below(static_cast<std::size_t>(Mutation::kCount)));
  switch (kind) {
    case Mutation::kFlipBit:
      if (!input.empty())
        input[index_below(input.size())] ^= static_cast<char>(1 << index_below(8));
      return;
    case Mutation::kSetByte:
      if (!input.empty())
        input[index_below(input.size())] =
            index_below(2) == 0 ? kSpecialBytes[index_below(sizeof kSpecialBytes)]
                                : static_cast<char>(index_below(256));
      return;
    case Mutation::kDeleteRange: {
      if (input.empty()) return;
      const std::size_t at = index_below(input.size());
      const std::size_t length = 1 + index_below(std::min<std::size_t>(input.size() - at, 64));
      input.erase(at, length);
      return;
    }
    case Mutation::kInsertRandom: {
      std::string bytes(1 + index_below(8), '\0');
      for (char& c : bytes) c = static_cast<char>(index_below(256));
      input.insert(position(input), bytes);
      return;
    }
    case Mutation::kDuplicateRange: {
      if (input.empty()) return;
      const std::size_t at = index_below(input.size());
      const std::size_t length = 1 + index_below(std::min<std::size_t>(input.size() - at, 256));
      const std::string range = input.substr(at, length);
      input.insert(position(input), range);
      return;
    }
    case Mutation::kSplice: {
      const std::string& other = pool[index_below(pool.size())];
      if (other.empty()) return;
      const std::size_t at = index_below(other.size());
      const std::size_t length = 1 + index_below(std::min<std::size_t>(other.size() - at, 512));
      const std::size_t where = position(input);
      if (index_below(2) == 0) {  // overwrite from `where`, else insert
        input.erase(where, std::min(length, input.size() - where));
      }
      input.insert(where, other, at, length);
      return;
    }
    case Mutation::kInsertToken:
      input.insert(position(input), token());
      return;
    case Mutation::kReplaceNumber: {
      // The run of number characters around a random digit, replaced by a token.
      if (input.empty()) return;
      const std::size_t start = index_below(input.size());
      const auto digit = std::find_if(input.begin() + static_cast<std::ptrdiff_t>(start),
                                      input.end(), [](char c) { return c >= '0' && c <= '9'; });
      if (digit == input.end()) return;
      const auto number_char = [](char c) {
        return (c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '-' || c == '+';
      };
      std::size_t first = static_cast<std::size_t>(digit - input.begin());
      std::size_t last = first;
      while (first > 0 && number_char(input[first - 1])) --first;
      while (last < input.size() && number_char(input[last])) ++last;
      input.replace(first, last - first, token());
      return;
    }
    case Mutation::kLineEdit: {
      // Delete, duplicate or swap whole lines.
      std::vector<std::string> lines;
      std::size_t begin = 0;
      while (begin < input.size()) {
        const std::size_t end = input.find('\n', begin);
        const std::size_t stop = end == std::string::npos ? input.size() : end + 1;
        lines.push_back(input.substr(begin, stop - begin));
        begin = stop;
      }
      if (lines.empty()) return;
      const std::size_t a = index_below(lines.size());
      const std::size_t b = index_below(lines.size());
      switch (index_below(3)) {
        case 0: lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(a)); break;
        case 1: lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(a), lines[b]); break;
        default: std::swap(lines[a], lines[b]); break;
      }
      input.clear();
      for (const std::string& line : lines) input += line;
      return;
    }
    case Mutation::kLongRun: {
      // A very long field or line: a repeated byte or token.
      const std::size_t count = 1 + index_below(4096);
      std::string run;
      if (index_below(2) == 0) {
        run.assign(count, kSpecialBytes[index_below(sizeof kSpecialBytes)]);
      } else {
        const std::string& piece = token();
        for (std::size_t k = 0; k < count / 8 + 1; ++k) run += piece;
      }
      input.insert(position(input), run);
      return;
    }
    case Mutation::kCount:
      return;
  }
}

std::string Mutator::mutate(const std::string& base, const std::vector<std::string>& pool) {
  std::string input = base;
  // Mostly one mutation (half the inputs), sometimes 2, 4 or 8: a reader rejects most inputs
  // at their first change, so few changes keep the later checks in reach.
  const std::size_t draw = index_below(16);
  const std::size_t count = draw < 8 ? 1 : draw < 12 ? 2 : draw < 14 ? 4 : 8;
  for (std::size_t k = 0; k < count; ++k) mutate_once(input, pool);
  if (input.size() > max_bytes_) input.resize(max_bytes_);
  return input;
}

}  // namespace opshock::fuzz
