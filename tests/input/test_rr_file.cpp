// The RR-file parser (input/rr_file.hpp): plain text, ann2rr -V's two columns, CSV with a named
// column, s and ms, comments and blank lines; every class of bad line with its exact message;
// the series' statistics and SHA-256; reading a file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "afsim/input/rr_file.hpp"
#include "support/temp_dir_fixture.hpp"

namespace afsim {
namespace {

const RrFileFormat kSeconds{};
const RrFileFormat kMilliseconds{"", RrUnit::ms};

RrFileFormat csv(const std::string& column, RrUnit unit = RrUnit::s) { return {column, unit}; }

std::vector<double> parse(const std::string& text, const RrFileFormat& format = kSeconds) {
  return parse_rr_text(text, "rr.txt", format);
}

/// The message of the RrFileError that parsing `text` throws ("" and a test failure if none).
std::string error_of(const std::string& text, const RrFileFormat& format = kSeconds) {
  try {
    const auto rr = parse(text, format);
    ADD_FAILURE() << "no RrFileError; parsed " << rr.size() << " intervals from:\n" << text;
  } catch (const RrFileError& e) {
    return e.what();
  }
  return {};
}

// Values are compared exactly: from_chars rounds correctly, so "0.812" is the double 0.812,
// and 812 / 1000 is rounded once from the exact 0.812 to the same double.

TEST(RrFile, PlainTextOneIntervalALine) {
  EXPECT_EQ(parse("0.8\n0.95\n1.1\n"), (std::vector<double>{0.8, 0.95, 1.1}));
  EXPECT_EQ(parse("0.8"), (std::vector<double>{0.8}));  // no final line break
  EXPECT_EQ(parse("8.12e-1\n"), (std::vector<double>{0.812}));
}

TEST(RrFile, CommentsBlankLinesAndWhitespaceAreIgnored) {
  const std::string text =
      "\xEF\xBB\xBF# recorded 2026-12-14\r\n"
      "\r\n"
      "   0.8  \r\n"
      "\t0.9\t# a trailing comment\r\n"
      "   # an indented comment\n"
      "\n"
      "1.0";
  EXPECT_EQ(parse(text), (std::vector<double>{0.8, 0.9, 1.0}));
}

TEST(RrFile, MillisecondsAreConvertedToSeconds) {
  EXPECT_EQ(parse("800\n812\n1000\n", kMilliseconds), (std::vector<double>{0.8, 0.812, 1.0}));
}

TEST(RrFile, BoundsOfThePlausibleRangeAreAccepted) {
  EXPECT_EQ(parse("0.2\n3\n"), (std::vector<double>{kMinPlausibleRr_s, kMaxPlausibleRr_s}));
  EXPECT_EQ(parse("200\n3000\n", kMilliseconds),
            (std::vector<double>{kMinPlausibleRr_s, kMaxPlausibleRr_s}));
}

TEST(RrFile, Ann2rrStartTimeAndIntervalColumns) {
  // `ann2rr -r afdb/04015 -a qrs -c -i s -V s`: the beginning of the interval, a tab, the
  // interval (ann2rr.c prints "%.3lf\t" then the interval).
  const std::string ann2rr_seconds = "12.344\t0.812\n13.156\t0.790\n13.946\t1.024\n";
  EXPECT_EQ(parse(ann2rr_seconds), (std::vector<double>{0.812, 0.790, 1.024}));
  // -V without a format: the start in sample numbers (not unit-checked); spaces work too.
  EXPECT_EQ(parse("3086 0.812\n3289   0.790\n"), (std::vector<double>{0.812, 0.790}));
  // Intervals in ms (-i s, converted by the user, or another tool).
  EXPECT_EQ(parse("12.344\t812\n13.156\t790\n", kMilliseconds),
            (std::vector<double>{0.812, 0.790}));
}

TEST(RrFile, CsvColumnByName) {
  const std::string text =
      "# exported from a Holter\n"
      "time_s, RR_ms ,label\n"
      "0.000,812,N\n"
      "\n"
      "0.812, 790 ,N  # comment\n"
      "1.602,\"1024\",A\n";
  EXPECT_EQ(parse(text, csv("RR_ms", RrUnit::ms)), (std::vector<double>{0.812, 0.790, 1.024}));
  EXPECT_EQ(parse("\"RR, s\",\"say \"\"hi\"\"\"\n0.8,x\n0.9,y\n", csv("RR, s")),
            (std::vector<double>{0.8, 0.9}));
  EXPECT_EQ(parse("rr\r\n0.8\r\n", csv("rr")), (std::vector<double>{0.8}));
}

TEST(RrFile, ImplausibleValueInSecondsThatLooksLikeMilliseconds) {
  EXPECT_EQ(error_of("0.8\n812\n"),
            "rr.txt:2: RR interval 812 s is implausible: expected 0.2 to 3 s (20 to 300 bpm); "
            "it looks like milliseconds: use --rr-unit ms (rhythm.rr_unit = \"ms\")");
}

TEST(RrFile, ImplausibleValueInMillisecondsThatLooksLikeSeconds) {
  EXPECT_EQ(error_of("0.812\n", kMilliseconds),
            "rr.txt:1: RR interval 0.812 ms is implausible: expected 200 to 3000 ms (20 to 300 "
            "bpm); it looks like seconds: use --rr-unit s (rhythm.rr_unit = \"s\")");
}

TEST(RrFile, ImplausibleValueInNeitherUnit) {
  EXPECT_EQ(error_of("0.8\n\n5\n"),
            "rr.txt:3: RR interval 5 s is implausible: expected 0.2 to 3 s (20 to 300 bpm)");
  EXPECT_EQ(error_of("0.19999\n"),
            "rr.txt:1: RR interval 0.19999 s is implausible: expected 0.2 to 3 s (20 to 300 "
            "bpm)");
  EXPECT_EQ(error_of("-0.8\n"),
            "rr.txt:1: RR interval -0.8 s is implausible: expected 0.2 to 3 s (20 to 300 bpm)");
  EXPECT_EQ(error_of("5000\n", kMilliseconds),
            "rr.txt:1: RR interval 5000 ms is implausible: expected 200 to 3000 ms (20 to 300 "
            "bpm)");
}

TEST(RrFile, NotANumber) {
  EXPECT_EQ(error_of("0.8\nabc\n"), "rr.txt:2: 'abc' is not a number");
  EXPECT_EQ(error_of("0.8s\n"), "rr.txt:1: '0.8s' is not a number");
  EXPECT_EQ(error_of("+0.8\n"), "rr.txt:1: '+0.8' is not a number");
  EXPECT_EQ(error_of("0x1p-1\n"), "rr.txt:1: '0x1p-1' is not a number");
}

TEST(RrFile, NotAFiniteNumber) {
  EXPECT_EQ(error_of("nan\n"), "rr.txt:1: 'nan' is not a finite number");
  EXPECT_EQ(error_of("0.8\n-inf\n"), "rr.txt:2: '-inf' is not a finite number");
  EXPECT_EQ(error_of("1e999\n"), "rr.txt:1: '1e999' is not a finite number");
}

TEST(RrFile, ThreeOrMoreFields) {
  EXPECT_EQ(error_of("1.0 0.8 N\n"),
            "rr.txt:1: 3 fields; expected one RR interval a line, or two (ann2rr -V: start time, "
            "RR interval); for more, give the number of the intervals' column (--rr-column 2, "
            "rhythm.rr_column = \"2\", for ann2rr -V -v: start time, RR interval, end time)");
}

// ann2rr -V -v prints the start time, the interval and the end time: --rr-column 2.
TEST(RrFile, WhitespaceColumnByNumber) {
  const std::string ann2rr_v =
      "# ann2rr -V s -v s\n12.344\t0.812\t13.156\n13.156\t0.790\t13.946\n"
      "\n13.946  1.024  14.970  # last\n";
  EXPECT_EQ(parse(ann2rr_v, csv("2")), (std::vector<double>{0.812, 0.790, 1.024}));
  EXPECT_EQ(parse("812 N\n790 A\n", csv("1", RrUnit::ms)), (std::vector<double>{0.812, 0.790}));
  EXPECT_EQ(error_of("1 0.8 2\n2 0.9\n", csv("2")),
            "rr.txt:2: 2 fields, but line 1 has 3: every line must have the same layout");
  EXPECT_EQ(error_of("1 0.8\n", csv("3")),
            "rr.txt:1: 2 fields, but the intervals are column 3 (--rr-column, rhythm.rr_column)");
  EXPECT_EQ(error_of("1 800 2\n", csv("2")).substr(0, 47),
            "rr.txt:1: column 2: RR interval 800 s is implau");
  EXPECT_EQ(error_of("0.8\n", csv("0")),
            "rr.txt: column 0: columns are numbered from 1 (--rr-column, rhythm.rr_column)");
}

TEST(RrFile, CommasInPlainTextAskForTheColumn) {
  EXPECT_EQ(error_of("rr_s\n"), "rr.txt:1: 'rr_s' is not a number");
  EXPECT_EQ(error_of("0.0,0.8\n"),
            "rr.txt:1: '0.0,0.8' has commas: for a CSV file name the column of the intervals "
            "(--rr-column NAME, rhythm.rr_column)");
  EXPECT_EQ(error_of("0.0, 0.8\n"),
            "rr.txt:1: '0.0, 0.8' has commas: for a CSV file name the column of the intervals "
            "(--rr-column NAME, rhythm.rr_column)");
}

TEST(RrFile, MixedLayouts) {
  EXPECT_EQ(error_of("# c\n0.8\n0.9\n12.3 0.8\n"),
            "rr.txt:4: 2 fields, but line 2 has 1: every line must have the same layout");
  EXPECT_EQ(error_of("12.3 0.8\n0.9\n"),
            "rr.txt:2: 1 field, but line 1 has 2: every line must have the same layout");
}

TEST(RrFile, StartTimesMustIncrease) {
  EXPECT_EQ(error_of("12.344\t0.812\n12.344\t0.790\n"),
            "rr.txt:2: start time 12.344 is not after the previous line's 12.344 (two fields "
            "are ann2rr -V's start time and RR interval)");
  EXPECT_EQ(error_of("0:12.344\t0.812\n"), "rr.txt:1: start time '0:12.344' is not a number");
}

TEST(RrFile, NoIntervals) {
  EXPECT_EQ(error_of(""), "rr.txt: no RR intervals (only blank lines and # comments)");
  EXPECT_EQ(error_of("# nothing\n\n  \r\n"),
            "rr.txt: no RR intervals (only blank lines and # comments)");
  EXPECT_EQ(error_of("# header next\nt,rr\n", csv("rr")),
            "rr.txt: no RR intervals after the CSV header (line 2)");
}

TEST(RrFile, CsvErrors) {
  EXPECT_EQ(error_of("t,RR_ms\n0,812\n", csv("rr")),
            "rr.txt:1: no column 'rr' in the CSV header (columns: t, RR_ms)");
  EXPECT_EQ(error_of("rr,t,rr\n", csv("rr")),
            "rr.txt:1: column 'rr' appears twice in the CSV header");
  EXPECT_EQ(error_of("t,rr\n0,0.8\n1,0.9,x\n", csv("rr")),
            "rr.txt:3: 3 fields, but the CSV header (line 1) has 2");
  EXPECT_EQ(error_of("t,rr\n0.8\n", csv("rr")),
            "rr.txt:2: 1 field, but the CSV header (line 1) has 2");
  EXPECT_EQ(error_of("t,rr\n0, \n", csv("rr")), "rr.txt:2: column 'rr' is empty");
  EXPECT_EQ(error_of("t,rr\n0,abc\n", csv("rr")), "rr.txt:2: column 'rr': 'abc' is not a number");
  EXPECT_EQ(error_of("t,rr\n0,812\n", csv("rr")),
            "rr.txt:2: column 'rr': RR interval 812 s is implausible: expected 0.2 to 3 s (20 to "
            "300 bpm); it looks like milliseconds: use --rr-unit ms (rhythm.rr_unit = \"ms\")");
  EXPECT_EQ(error_of("t,\"rr\n", csv("rr")), "rr.txt:1: unterminated quoted field");
  EXPECT_EQ(error_of("t,\"rr\"x\n", csv("rr")),
            "rr.txt:1: text after the closing quote of a field");
}

TEST(RrFile, MessagesShowUnprintableBytesAndShortenLongFields) {
  EXPECT_EQ(error_of(std::string("0.8\x01\xff\n")), "rr.txt:1: '0.8\\x01\\xFF' is not a number");
  EXPECT_EQ(error_of(std::string("0.8\0\n", 5)), "rr.txt:1: '0.8\\x00' is not a number");
  EXPECT_EQ(error_of(std::string(60, '7')), "rr.txt:1: RR interval " + std::string(40, '7') +
                                                "... s is implausible: expected 0.2 to 3 s (20 "
                                                "to 300 bpm)");
  EXPECT_EQ(error_of(std::string(400, '7')),  // 7.8e399 does not fit a double
            "rr.txt:1: '" + std::string(40, '7') + "...' is not a finite number");
  const std::string msg = error_of("0.8\vx\n");
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  EXPECT_EQ(msg, "rr.txt:1: '0.8\\x0Bx' is not a number");
}

TEST(RrFile, RrFileErrorIsAConfigError) {
  EXPECT_THROW(parse("abc"), ConfigError);  // so that the CLI exits with 2 for it
}

TEST(RrFile, SeriesStatisticsChecksumAndSize) {
  // mean 0.8, sample SD sqrt((0.2^2 + 0 + 0.2^2) / 2) = 0.2, cv 0.25.
  const std::string text = "0.6\n0.8\n1.0\n";
  const RrSeries s = make_rr_series(text, "rr.txt", kSeconds);
  EXPECT_EQ(s.source, "rr.txt");
  EXPECT_EQ(s.intervals_s, (std::vector<double>{0.6, 0.8, 1.0}));
  EXPECT_EQ(s.size_bytes, text.size());
  EXPECT_EQ(s.statistics.count, 3);
  EXPECT_NEAR(s.statistics.mean_s, 0.8, 1e-15);
  EXPECT_NEAR(s.statistics.sd_s, 0.2, 1e-15);
  EXPECT_NEAR(s.statistics.cv, 0.25, 1e-15);
  EXPECT_EQ(s.statistics.min_s, 0.6);
  EXPECT_EQ(s.statistics.max_s, 1.0);
  // `printf '0.6\n0.8\n1.0\n' | sha256sum`
  EXPECT_EQ(s.sha256, "33ab089163f360bba8d62bd49a7d6f26713a69cee75de810dc600af4078aed1c");
  // FIPS 180-2 test vectors.
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(RrFile, OneIntervalHasNoSd) {
  const RrSeries s = make_rr_series("0.8\n", "rr.txt", kSeconds);
  EXPECT_EQ(s.statistics.count, 1);
  EXPECT_EQ(s.statistics.mean_s, 0.8);
  EXPECT_TRUE(std::isnan(s.statistics.sd_s));
  EXPECT_TRUE(std::isnan(s.statistics.cv));
}

// Intervals held in memory (the Python module's arrays) are checked as the lines of a file.
TEST(RrSeriesFromIntervals, ChecksEveryIntervalAndChecksumsTheirBytes) {
  const std::vector<double> rr = {0.6, 0.8, 1.0};
  const RrSeries s = rr_series_from_intervals(rr, "rr", "<rr array>");
  EXPECT_EQ(s.source, "<rr array>");
  EXPECT_EQ(s.intervals_s, rr);
  EXPECT_EQ(s.size_bytes, 3 * sizeof(double));
  EXPECT_EQ(s.sha256, sha256_hex(std::string_view(reinterpret_cast<const char*>(rr.data()),
                                                  3 * sizeof(double))));
  EXPECT_EQ(s.statistics.count, 3);
  EXPECT_NEAR(s.statistics.mean_s, 0.8, 1e-15);
  EXPECT_NEAR(s.statistics.sd_s, 0.2, 1e-15);
  const auto message = [](std::vector<double> v) {
    try {
      rr_series_from_intervals(std::move(v), "rr", "x");
    } catch (const RrFileError& e) {
      return std::string(e.what());
    }
    return std::string("no RrFileError");
  };
  EXPECT_EQ(message({}), "rr: no RR intervals (at least one is needed)");
  EXPECT_EQ(message({0.8, 800.0}),
            "rr[1] = 800 s is implausible: expected 0.2 to 3 s; it looks like milliseconds: "
            "divide by 1000");
  EXPECT_EQ(message({0.8, 0.1}), "rr[1] = 0.1 s is implausible: expected 0.2 to 3 s");
  EXPECT_EQ(message({std::nan("")}), "rr[0] = nan s is implausible: expected 0.2 to 3 s");
}

class RrFileOnDisk : public testing_support::TempDirFixture {};

TEST_F(RrFileOnDisk, ReadsTheBytesOrSaysWhyNot) {
  const auto path = root_ / "rr.txt";
  {
    std::ofstream out(path, std::ios::binary);
    out << "0.8\r\n0.9\n";
  }
  EXPECT_EQ(read_rr_file_bytes(path), "0.8\r\n0.9\n");
  try {
    read_rr_file_bytes(root_ / "missing.txt");
    ADD_FAILURE() << "no RrFileError";
  } catch (const RrFileError& e) {
    EXPECT_EQ(std::string(e.what()),
              (root_ / "missing.txt").string() + ": cannot read RR file (no such file)");
  }
  try {
    read_rr_file_bytes(root_);
    ADD_FAILURE() << "no RrFileError";
  } catch (const RrFileError& e) {
    EXPECT_EQ(std::string(e.what()), root_.string() + ": cannot read RR file (not a regular file)");
  }
}

}  // namespace
}  // namespace afsim
