// node::CsvLine, the per-step CSV lines of the plant, the controller and the estimator, against printf.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "ntvarm/node/csv_line.hpp"

namespace ntvarm::node {
namespace {

std::string printf_g(double v, int precision) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

// Every floating-point cell is what printf's %.<precision>g writes, for the two precisions the logs use and
// for values at the edges of the format (exponent switch, subnormals, the largest double, infinities).
TEST(CsvLine, NumbersAreWhatPrintfWrites) {
  const double values[] = {0.0,
                           -0.0,
                           1.0,
                           0.1,
                           -2.5,
                           M_PI,
                           1e-5,
                           1.23456789012345e-4,
                           123456789012.0,
                           1234567890123.0,
                           1e15,
                           1e16,
                           1e17,
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::max(),
                           -std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           0.30000000000000004,
                           2.0 / 3.0};
  for (const int precision : {12, 17}) {
    for (const double v : values) {
      CsvLine line(precision);
      line.cell(v);
      EXPECT_EQ(line.text(), printf_g(v, precision)) << "precision " << precision;
    }
  }
}

// Cells are comma-separated from the first on, an empty cell keeps its column, a line ends with '\n', and
// clear() starts the next line (no comma carried over).
TEST(CsvLine, CellsColumnsAndLines) {
  CsvLine line(12);
  const std::string controller = "adaptive";  // as the controller's log passes its name
  line.cell(std::uint64_t{18446744073709551615u});
  line.cell(controller);
  line.empty_cell();
  line.cell(0.5);
  line.end_line();
  EXPECT_EQ(line.text(), "18446744073709551615,adaptive,,0.5\n");
  line.clear();
  line.empty_cell();
  // From a string, not a constant: GCC 12 folds a constant cell after clear() into a bogus -Wrestrict.
  line.cell(static_cast<std::uint64_t>(std::stoull("7")));
  EXPECT_EQ(line.text(), ",7");
}

}  // namespace
}  // namespace ntvarm::node
