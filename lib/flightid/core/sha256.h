// SHA-256 (FIPS 180-4), for the checksums of an output set's record
// (output_set.h) and the provenance of a fit (the SHA-256 of every input file
// in fit.json and the report). Not for secrets: there is no constant-time
// promise.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace flightid {

class Sha256 {
 public:
  Sha256();
  void Update(std::string_view bytes);
  // The digest as 64 lowercase hex digits; the object is spent afterwards.
  std::string FinalHex();

 private:
  void Block(const unsigned char* block);

  std::array<std::uint32_t, 8> state_;
  std::array<unsigned char, 64> buffer_{};
  std::uint64_t length_ = 0;  // bytes seen
};

// The digest of bytes, 64 lowercase hex digits.
std::string Sha256Hex(std::string_view bytes);
// Of a file's contents; "" when it cannot be read.
std::string Sha256OfFile(const std::string& path);

}  // namespace flightid
