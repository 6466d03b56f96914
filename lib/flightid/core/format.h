// Numbers as text: the one place where flightid turns a double into the
// characters a user reads (messages, tables, reports) or a program reads back
// (CSV, JSON).
#pragma once

#include <string>

namespace flightid {

// One number in printf style, e.g. FormatNumber("%.4g", t) -> "12.35".
std::string FormatNumber(const char* format, double value);

// `digits` significant digits ("%.*g"); "-" for NaN, "inf"/"-inf", and 0 for
// a negative zero, as tables print them.
std::string FormatSignificant(double value, int digits = 4);

// The shortest text that reads back to the same double (std::to_chars), "nan"
// and "inf"/"-inf" for the non-finite: for files that are read again.
std::string FormatRoundTrip(double value);

}  // namespace flightid
