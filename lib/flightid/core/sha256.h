// SHA-256 (FIPS 180-4), for the checksums of an output set's record
// (output_set.h) and the provenance of a fit (the SHA-256 of every input file
// in fit.json and the report). Not for secrets: there is no constant-time
// promise.
//
// On x86-64 processors with the SHA extensions (Intel SHA-NI, AMD Zen and
// later) the compression function runs on them, chosen at run time; elsewhere
// it is the portable C++ of FIPS 180-4, section 6.2.2. Both give the same
// digest (tests/core/sha256_test.cc checks them against each other and against
// the FIPS examples).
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
  // Compresses `count` consecutive 64-byte blocks into state_.
  void Blocks(const unsigned char* blocks, std::size_t count);

  std::array<std::uint32_t, 8> state_;
  std::array<unsigned char, 64> buffer_{};
  std::uint64_t length_ = 0;  // bytes seen
};

// The digest of bytes, 64 lowercase hex digits.
std::string Sha256Hex(std::string_view bytes);
// Of a file's contents; "" when it cannot be read.
std::string Sha256OfFile(const std::string& path);

namespace internal {
// Whether this processor has the SHA extensions the fast path uses.
bool Sha256HasShaExtensions();
// Test hook: false makes every Sha256 use the portable compression function.
void Sha256UseShaExtensions(bool use);
}  // namespace internal

}  // namespace flightid
