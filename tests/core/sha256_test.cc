#include "flightid/core/sha256.h"

#include <gtest/gtest.h>

#include <string>

namespace flightid {
namespace {

// Every case runs twice: with the portable compression function and with the
// SHA extensions (x86-64 processors that have them; elsewhere both runs are
// the portable one, and the test says so).
class Sha256Paths : public testing::TestWithParam<bool> {
 protected:
  void SetUp() override {
    if (GetParam() && !internal::Sha256HasShaExtensions()) {
      GTEST_SKIP() << "this processor has no SHA extensions: only the portable "
                      "compression function is tested";
    }
    internal::Sha256UseShaExtensions(GetParam());
  }
  void TearDown() override { internal::Sha256UseShaExtensions(true); }
};

INSTANTIATE_TEST_SUITE_P(Both,
                         Sha256Paths,
                         testing::Values(false, true),
                         [](const testing::TestParamInfo<bool>& info) {
                           return info.param ? "ShaExtensions" : "Portable";
                         });

// FIPS 180-2, appendix B (one block, two blocks, a million 'a'), and the
// empty message.
TEST_P(Sha256Paths, MatchesTheStandardsExamples) {
  EXPECT_EQ(Sha256Hex(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(
      Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
      "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// Fed in pieces that straddle the 64-byte blocks, the digest is the same
// (768 bytes 0..255 three times; the value is Python's hashlib.sha256).
TEST_P(Sha256Paths, PiecesGiveTheSameDigest) {
  std::string bytes;
  for (int r = 0; r < 3; ++r) {
    for (int i = 0; i < 256; ++i) bytes += static_cast<char>(i);
  }
  const std::string expected =
      "f3a25aa93aa2fbba28d79260535bbd6a5eb0fc1c24a8b0f04e12b484c1dfe363";
  EXPECT_EQ(Sha256Hex(bytes), expected);
  for (size_t piece : {1u, 7u, 55u, 56u, 63u, 64u, 65u, 200u}) {
    Sha256 h;
    for (size_t at = 0; at < bytes.size(); at += piece) {
      h.Update(std::string_view(bytes).substr(at, piece));
    }
    EXPECT_EQ(h.FinalHex(), expected) << "pieces of " << piece;
  }
}

}  // namespace
}  // namespace flightid
