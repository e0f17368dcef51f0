#pragma once
/// @file
/// Internal to the io layer: readers of the case sections, one file each.

#include <string>
#include <vector>

#include "raildyn/io/toml_table.hpp"
#include "raildyn/simulation/case.hpp"
#include "raildyn/solver/frequency_response.hpp"

namespace raildyn::reader {

/// A Kelvin element from `stiffness` (required) and `damping` (default 0).
Kelvin read_kelvin(Table& t);
/// [track] (docs/input.md §4.1).
void read_track(Table& t, CaseSpec& c);
/// [vehicle]; returns the wheel rolling radius [m] (0 if not given).
double read_vehicle(Table& t, CaseSpec& c);
/// [contact]; `vehicle_wheel_where` locates messages about the wheel radius.
void read_contact(Table& t, CaseSpec& c, double wheel_radius, Table& vehicle_wheel_where);
/// [track], [vehicle] and [contact] of the document `top`, in this order (as
/// `raildyn run` and `raildyn freq` read them); returns the wheel radius.
double read_track_vehicle_contact(Table& top, CaseSpec& c);
/// [[irregularity]] (after [track], [vehicle] and [contact]): `wheel_radius`
/// from read_vehicle (0 if not given; wheel flats need it), located by
/// `vehicle_wheel_where`; data files are relative to `case_file`'s folder.
void read_irregularities(std::vector<Table>& list, CaseSpec& c, double wheel_radius, Table& vehicle_wheel_where,
                         const std::string& case_file);
/// [freq] in a `raildyn run` case (read_freq.cpp): checked as for `raildyn
/// freq` (a typo is still an error), then ignored with a note.
void check_freq_of_run(Table& t, CaseSpec& c);

/// [receptance] (read_receptance.cpp; docs/input.md §8) of the track `tr`
/// (rail points get mesh nodes: tr.extra_nodes); notes for the user are
/// appended to `notes`.
void read_receptance(Table& t, TrackSpec& tr, ReceptanceSpec& r, std::vector<std::string>& notes);
/// [receptance] in a `raildyn run` case: checked as for `raildyn receptance`
/// (a typo is still an error), then ignored with a note.
void check_receptance_of_run(Table& t, CaseSpec& c);

/// The TOML document of a case file's text with the overrides "a.b.c=value"
/// applied (case_reader.cpp; for loaders in other files). src.file names the
/// file in messages; overridden keys are recorded in src. @throws InputError.
toml::table parse_case_text(const std::string& text, Source& src, const std::vector<std::string>& overrides);
/// The text of a case file. @throws InputError (missing file, a folder).
std::string case_file_text(const std::string& path);

}  // namespace raildyn::reader
