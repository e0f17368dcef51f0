#pragma once
/// @file
/// Reading signals from CSV files — raildyn's own time series or measured
/// data (axle-box, rail accelerometers, instrumented wheelsets), measured rail
/// profiles and roughness spectra — as named columns, with the one CSV
/// reader of io/csv.hpp.
///
/// Format: one header row of column names, then rows of numbers separated by
/// commas (or semicolons, or tabs: the separator of the header row is used),
/// optional surrounding whitespace, '#' comment lines allowed before the
/// header. Every cell of a selected column must be a finite number: an empty
/// cell, "NaN" or text is an InputError naming file, line and column.

#include <string>
#include <vector>

namespace raildyn {

struct SignalTable {
  std::vector<std::string> names;            ///< header
  std::vector<std::vector<double>> columns;  ///< columns[k][row]
  std::vector<long> lines;                   ///< line number (1-based) in the file of each data row
  /// Index of the column `name`. @throws InputError listing the available names.
  std::size_t index(const std::string& name) const;
  const std::vector<double>& column(const std::string& name) const { return columns[index(name)]; }
  std::string file;
};

/// Reads the named columns (all columns if `wanted` is empty). @throws InputError.
SignalTable read_signal_csv(const std::string& path, const std::vector<std::string>& wanted = {});
/// Same, from the text of a CSV file; `name` is used as the file name in messages.
SignalTable parse_signal_csv(const std::string& text, const std::string& name,
                             const std::vector<std::string>& wanted = {});

/// Sample rate [Hz] from a time column: 1/Δt of uniformly spaced, increasing
/// times. @throws InputError if the spacing varies by more than 1e-6 relative
/// (naming the first offending row) or there are fewer than 2 samples.
double sample_rate_from_time(const std::vector<double>& t, const std::string& what);

}  // namespace raildyn
