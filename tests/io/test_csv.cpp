// The one CSV reader (io/csv.hpp): the text rules shared by signals,
// profiles, roughness spectra and modal data, and the line numbers of the
// data rows that the readers' messages name.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "raildyn/core/error.hpp"
#include "raildyn/io/csv.hpp"
#include "raildyn/io/signal_csv.hpp"

namespace raildyn {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(Csv, TrimAndSplit) {
  EXPECT_EQ(csv_trim(" \t a b \r"), "a b");
  EXPECT_EQ(csv_trim(" \t\r"), "");
  EXPECT_EQ(csv_split("a, b ,,c", ','), (std::vector<std::string>{"a", "b", "", "c"}));
  EXPECT_EQ(csv_split("", ','), (std::vector<std::string>{""}));
  EXPECT_EQ(csv_split("x\ty", '\t'), (std::vector<std::string>{"x", "y"}));
}

TEST(Csv, SeparatorOfTheHeader) {
  EXPECT_EQ(csv_separator("t,a;b"), ',');
  EXPECT_EQ(csv_separator("t;a\tb"), ';');
  EXPECT_EQ(csv_separator("t\ta"), '\t');
  EXPECT_EQ(csv_separator("t"), ',');
}

TEST(Csv, NumbersAreWholeCells) {
  double v = 0;
  EXPECT_EQ(csv_number("-1.5e3", v), CsvNumber::ok);
  EXPECT_EQ(v, -1500);
  EXPECT_EQ(csv_number("", v), CsvNumber::not_a_number);
  EXPECT_EQ(csv_number("1.5 mm", v), CsvNumber::not_a_number);
  EXPECT_EQ(csv_number("1,5", v), CsvNumber::not_a_number);
  EXPECT_EQ(csv_number("1e999", v), CsvNumber::not_a_number);  // out of range for from_chars
  EXPECT_EQ(csv_number("nan", v), CsvNumber::not_finite);
  EXPECT_EQ(csv_number("inf", v), CsvNumber::not_finite);
}

TEST(Csv, SignalTableRecordsTheLineOfEachDataRow) {
  const SignalTable t = parse_signal_csv("# comment\n\nx_m,height_m\n0,1\n\n0.5,2\n  \n1,3\n", "p.csv");
  EXPECT_EQ(t.lines, (std::vector<long>{4, 6, 8}));
  EXPECT_EQ(t.column("height_m"), (std::vector<double>{1, 2, 3}));
}

TEST(Csv, DataFilesNameWhatIsExpected) {
  EXPECT_EQ(
      error_of([] { (void)read_data_file(RAILDYN_SOURCE_DIR, "a modal data file (CSV)", "the modal data file"); }),
      std::string(RAILDYN_SOURCE_DIR) + ": is a folder; expected a modal data file (CSV)");
  EXPECT_EQ(error_of([] { (void)read_modal_wheelset("/nonexistent/m.csv"); }),
            "/nonexistent/m.csv: cannot open the modal data file");
  EXPECT_EQ(error_of([] { (void)read_signal_csv("/nonexistent/s.csv"); }),
            "/nonexistent/s.csv: cannot open the signal file");
}

TEST(Csv, ModalDataMessagesNameFileLineAndColumn) {
  const std::string head = "rigid_mass_kg, 500\nmode, frequency_Hz, damping_ratio, shape_per_sqrt_kg\n";
  EXPECT_EQ(error_of([&] { (void)parse_modal_wheelset(head + "1, abc, 0.01, 0.02\n", "m.csv"); }),
            "m.csv:3: frequency_Hz = 'abc': expected a number");
  EXPECT_EQ(error_of([&] { (void)parse_modal_wheelset(head + "# c\n1, 100, inf, 0.02\n", "m.csv"); }),
            "m.csv:4: damping_ratio = inf: must be a finite number");
  const ModalWheelset m = parse_modal_wheelset(head + "a, 100, 0.01, 0.02\nb, 200, 0.02, -0.03\n", "m.csv");
  ASSERT_EQ(m.modes.size(), 2u);
  EXPECT_EQ(m.labels, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(m.modes[1].shape, -0.03);
}

}  // namespace
}  // namespace raildyn
