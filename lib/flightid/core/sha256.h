// SHA-256 (NIST FIPS 180-4) of files and strings, for the provenance of a fit
// (the checksum of every input file in fit.json and the report).
#pragma once

#include <string>
#include <string_view>

namespace flightid {

// The digest as 64 lowercase hexadecimal digits.
std::string Sha256Hex(std::string_view bytes);
// Of a file's contents; "" when it cannot be read.
std::string Sha256OfFile(const std::string& path);

}  // namespace flightid
