#pragma once
// Decimal text of doubles: written so that it reads back to exactly the same value, for every
// file opshock writes (config TOML, CSV, messages), and read by the one parser of its readers.

#include <cstddef>
#include <string>
#include <string_view>

namespace opshock {

// Shortest round-trip form (std::to_chars), fixed or scientific, whichever reads easier:
// "6.35e-08", "1.806e-05", "0.0007", "0.014709975", "3600", "7e+10", "nan", "-inf".
std::string format_shortest(double value);

// A byte count as it reads in messages, exactly: "1 MiB", "64 MiB", "1500 bytes" (a limit).
std::string describe_bytes(std::size_t bytes);
// A size in bytes for a message, to three significant digits: "1.5 GiB", "320 MiB", "900 KiB"
// (an estimate).
std::string describe_bytes_approximately(double bytes);

// format_shortest, made a TOML float: "3600" becomes "3600.0" (nan and inf are TOML floats).
std::string format_toml_float(double value);

// The whole of `text` as a double, locale-independent (std::from_chars, general format, an
// optional leading '+'); false for empty text or anything else around the number. "inf" and
// "nan" parse: callers that need a finite value check it.
bool parse_number(std::string_view text, double& value);

}  // namespace opshock
