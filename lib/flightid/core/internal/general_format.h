// printf's %.Pg of a double, fast where that is easy to get exactly right.
//
// The writers print measured and simulated samples with %.12g (CSV time
// histories: thousands of numbers per file). std::to_chars(general, P) writes
// what printf writes but takes about 700 instructions a number (Ryu printf,
// Adams 2019, which handles every precision and exponent); the 10016 numbers
// of a command-line ATTAS fit's timehistories.csv took 0.7 ms of its 20.
//
// This path takes about 220 (callgrind, %.12g of the ATTAS short-period
// samples). For P <= 14 and a number whose P-digit scaling 10^k |v| needs
// |k| <= 22, the digits come from one multiplication or division by an
// exact power of ten (one rounding: a relative error of at most 2^-53) and a
// rounding to an integer. That integer is the one printf rounds the exact
// value to unless the scaled value lies within the error bound of a
// half-integer (a tie or near-tie), which is then left to the exact path.
// The rest is the layout of the C standard's %g (7.21.6.1: style e where the
// exponent X after rounding is < -4 or >= P, else style f with P - 1 - X
// decimals; trailing zeros and a trailing decimal point removed).
#pragma once

namespace flightid::internal {

// Writes value as printf("%.<precision>g") into out (at least 32 bytes) and
// returns the end of what it wrote; nullptr where it cannot be sure of every
// digit (the caller then uses std::to_chars or snprintf), for a precision
// outside [1, 14], and for a value that is not finite.
char* FormatGeneral(double value, int precision, char* out);

}  // namespace flightid::internal
