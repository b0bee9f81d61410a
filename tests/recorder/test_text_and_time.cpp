// What the recorder writes from what it was given: string fields as valid UTF-8 in CSV (U+FFFD for bytes that
// are not), and option seconds as nanoseconds that saturate instead of wrapping (play --start-offset 1e11).
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "ntvarm/recorder/csv_export.hpp"
#include "ntvarm/recorder/saturating_time.hpp"
#include "ntvarm/recorder/utf8.hpp"

namespace ntvarm::recorder {
namespace {

const std::string kFffd = "\xEF\xBF\xBD";

TEST(Utf8, ValidTextIsKeptAndEveryInvalidByteReplaced) {
  EXPECT_EQ(valid_utf8("plain"), "plain");
  EXPECT_EQ(valid_utf8("\xC3\xA9t\xC3\xA9 \xE2\x82\xAC \xF0\x9F\xA4\x96"),
            "\xC3\xA9t\xC3\xA9 \xE2\x82\xAC \xF0\x9F\xA4\x96");
  EXPECT_EQ(valid_utf8("a\xFF"
                       "b"),
            "a" + kFffd + "b");
  EXPECT_EQ(valid_utf8("\xC0\xAF"), kFffd + kFffd);                          // overlong '/'
  EXPECT_EQ(valid_utf8("\xED\xA0\x80"), kFffd + kFffd + kFffd);              // a surrogate, U+D800
  EXPECT_EQ(valid_utf8("\xF4\x90\x80\x80"), kFffd + kFffd + kFffd + kFffd);  // above U+10FFFF
  EXPECT_EQ(valid_utf8("\xE2\x82"), kFffd + kFffd);                          // cut short
  EXPECT_EQ(valid_utf8(std::string("a\0b", 3)), std::string("a\0b", 3));
}

TEST(Utf8, CsvCellsAreValidUtf8AndQuoted) {
  EXPECT_EQ(csv_cell("\xFF,x"), "\"" + kFffd + ",x\"");
  EXPECT_EQ(csv_cell("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_cell("ok"), "ok");
}

TEST(SaturatingTime, SecondsToNanosecondsNeverWrap) {
  constexpr auto kMax = std::numeric_limits<std::uint64_t>::max();
  EXPECT_EQ(seconds_to_ns_saturated(0.0), 0u);
  EXPECT_EQ(seconds_to_ns_saturated(-1.0), 0u);
  EXPECT_EQ(seconds_to_ns_saturated(1.5), 1500000000u);
  EXPECT_EQ(seconds_to_ns_saturated(1e10), 10000000000000000000u);  // below 2^64 = 1.8e19
  EXPECT_EQ(seconds_to_ns_saturated(1e11), kMax);                   // 1e20 ns: wrapped before
  EXPECT_EQ(seconds_to_ns_saturated(std::numeric_limits<double>::infinity()), kMax);
  EXPECT_EQ(seconds_to_ns_saturated(std::numeric_limits<double>::quiet_NaN()), 0u);
  EXPECT_EQ(add_saturated(kMax - 5, 10), kMax);
  EXPECT_EQ(add_saturated(7, 10), 17u);
}

}  // namespace
}  // namespace ntvarm::recorder
