#pragma once
/// @file
/// The one CSV reader of raildyn: every CSV file it reads goes through these
/// functions — signals, measured rail profiles and roughness spectra (as
/// named columns, io/signal_csv.hpp) and the modal data of a flexible
/// wheelset (parse_modal_wheelset below).
///
/// Text rules common to all of them: lines are split at one separator
/// character, cells are trimmed of spaces, tabs and '\r'; a number is what
/// std::from_chars reads as a whole cell (no unit, no thousands separator).
/// Messages name the file and the line, `file:line: column ...`; every
/// function below throws InputError for bad data.

#include <string>
#include <vector>

#include "raildyn/vehicle/modal_wheelset.hpp"

namespace raildyn {

/// The whole content of a data file. @throws InputError "<path>: is a folder;
/// expected <expected>" for a folder, "<path>: cannot open <what>" if it
/// cannot be opened.
std::string read_data_file(const std::string& path, const std::string& expected, const std::string& what);

/// s without leading and trailing spaces, tabs and '\r'.
std::string csv_trim(const std::string& s);

/// The trimmed cells of one line split at `sep` (an empty line gives one empty cell).
std::vector<std::string> csv_split(const std::string& line, char sep);

/// The separator of a header row: ',' if it has one, else ';' if it has one,
/// else a tab if it has one, else ','.
char csv_separator(const std::string& header);

/// Result of reading a cell as a number.
enum class CsvNumber {
  ok,            ///< a finite number
  not_a_number,  ///< empty, text, or a number followed by other characters
  not_finite,    ///< "inf", "nan" or out of range for a double
};

/// Reads a whole cell as a double into `value`.
CsvNumber csv_number(const std::string& cell, double& value);

/// Parses the text of a modal data file (format: vehicle/modal_wheelset.hpp,
/// docs/input.md §4.4.1); `name` is used in messages.
/// @throws InputError "name:line: column = cell: what" for bad data: missing
///         or repeated rigid_mass_kg row, missing, unknown or repeated
///         columns, a row with the wrong number of cells, a cell that is not a
///         finite number, f ≤ 0, ζ < 0, m_r ≤ 0.
ModalWheelset parse_modal_wheelset(const std::string& text, const std::string& name);

/// Reads and parses a modal data file. @throws InputError (also if it cannot be opened).
ModalWheelset read_modal_wheelset(const std::string& path);

}  // namespace raildyn
