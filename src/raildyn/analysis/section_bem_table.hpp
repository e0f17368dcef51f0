#pragma once
/// @file
/// Stored BEM solutions of the built-in rail sections (docs/theory.md §14.2):
/// the surface pressure [Pa] of the unit vertical translation V = (0, 1) m/s
/// of UIC60 and UIC54 (builtin_rail_section) in still air of the default
/// analysis::Air, at the exact one-third-octave centres f_m = 1000·10^{k/10}
/// Hz of the bands 10 Hz … 5 kHz (k = −20 … 7), as solve_section_translation
/// computes them with the default SectionBemOptions. The BEM is the fixed
/// part of a run's noise (one solve per band, ~80 M instructions each); the
/// table makes it a look-up. The mesh (element ends, normals, lengths) is
/// rebuilt by the same code as the solver's, so only the pressures are
/// stored (section_bem_table_data.cpp, written by
/// section_bem_table_source(); tests/analysis/test_section_bem_table.cpp
/// checks it against a fresh solve and rewrites it with
/// RAILDYN_WRITE_SECTION_BEM_TABLE=1).

#include <optional>
#include <string>

#include "raildyn/analysis/section_bem.hpp"

namespace raildyn::analysis {

/// The unit vertical translation (V = (0, 1) m/s) of `section` at `frequency`
/// [Hz]: the stored solution when one exists (a built-in section's polygon,
/// a tabled band centre exactly, the default air), else
/// solve_section_translation(section, frequency, {0, 1}, air).
/// @throws as solve_section_translation.
SectionRadiation section_vertical_translation(const SectionPolygon& section, double frequency, const Air& air = {});

/// The stored solution (as above), or nullopt when there is none.
std::optional<SectionRadiation> stored_section_vertical_translation(const SectionPolygon& section, double frequency,
                                                                    const Air& air = {});

/// The text of section_bem_table_data.cpp, solved afresh (every tabled band
/// of both sections).
std::string section_bem_table_source();

/// The boundary mesh of solve_section_radiation at `frequency` with v_n at the
/// element midpoints (pressure, power left empty). @throws as the solver.
SectionRadiation section_boundary_mesh(const SectionPolygon& section, double frequency, const NormalVelocity& v_n,
                                       const Air& air, const SectionBemOptions& options);
/// Fills power_per_length, perimeter and efficiency from pressure and normal_velocity.
void section_radiated_power(SectionRadiation& r);

namespace detail {
/// The first and last tabled band index k (f_m = 1000·10^{k/10} Hz).
inline constexpr int kStoredFirstBand = -20, kStoredLastBand = 7;
/// One section's table: for each band k in order, its element count, then
/// that many (Re p, Im p) pairs, all in `values`.
struct StoredSection {
  const char* name;
  const double* values;
  int size;
};
extern const StoredSection kStoredSections[2];
}  // namespace detail

}  // namespace raildyn::analysis
