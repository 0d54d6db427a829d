// base64 and data URIs against RFC 4648's test vectors (section 10) and bytes above 0x7f.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cubist/engine/data_uri.h"

namespace {

std::vector<uint8_t> bytesOf(const std::string& text) { return {text.begin(), text.end()}; }

TEST(DataUri, Base64MatchesTheRfcsTestVectors) {
  EXPECT_EQ(cubist::base64(bytesOf("")), "");
  EXPECT_EQ(cubist::base64(bytesOf("f")), "Zg==");
  EXPECT_EQ(cubist::base64(bytesOf("fo")), "Zm8=");
  EXPECT_EQ(cubist::base64(bytesOf("foo")), "Zm9v");
  EXPECT_EQ(cubist::base64(bytesOf("foob")), "Zm9vYg==");
  EXPECT_EQ(cubist::base64(bytesOf("fooba")), "Zm9vYmE=");
  EXPECT_EQ(cubist::base64(bytesOf("foobar")), "Zm9vYmFy");
}

TEST(DataUri, BytesAboveSevenBitsUseTheLastLettersOfTheAlphabet) {
  EXPECT_EQ(cubist::base64(std::vector<uint8_t>{0xff, 0xfe}), "//4=");
  EXPECT_EQ(cubist::base64(std::vector<uint8_t>{0xfb, 0xff, 0xbf}), "+/+/");
  EXPECT_EQ(cubist::base64(std::vector<uint8_t>{0x00, 0x00, 0x00}), "AAAA");
}

TEST(DataUri, NamesItsMediaType) {
  EXPECT_EQ(cubist::base64DataUri("image/png", bytesOf("foo")), "data:image/png;base64,Zm9v");
}

}  // namespace
