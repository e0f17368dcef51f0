#pragma once
/// @file
/// Modal data of a flexible wheelset (vehicle model C, seed 002 §3.2): the
/// rigid-body mass and the elastic modes as seen from one rail, read from a
/// small CSV file (format: docs/input.md §4.4.1; read by io/csv.hpp).
///
///     # comment lines start with '#'; blank lines are ignored
///     rigid_mass_kg, 567.5
///     mode, frequency_Hz, damping_ratio, shape_per_sqrt_kg
///     1, 76.1, 0.01, 0.0321
///     ...
///
/// One keyword row `rigid_mass_kg, m_r` [kg] (> 0), then a header naming the
/// columns (any order): frequency_Hz (f_k > 0), damping_ratio (ζ_k ≥ 0),
/// shape_per_sqrt_kg (φ_k, the mass-normalised mode shape at this rail's
/// contact point [1/√kg]) and optionally `mode` (a label, not used), then one
/// row per mode (zero rows allowed). raildyn is one-rail with symmetric
/// loading, so only the modes symmetric about the track centre line belong in
/// the file, normalised to the half wheelset (√2 × the value normalised to
/// the whole wheelset; docs/theory.md §4.1).
///
/// Two rails: the columns shape_left_per_sqrt_kg, shape_right_per_sqrt_kg
/// (instead of shape_per_sqrt_kg) give φ_k at the left and right contact
/// points of any mode, normalised to the whole wheelset; rigid_mass_kg is
/// then the whole wheelset's mass (docs/input.md §4.4.1, theory §4.3).

#include <string>
#include <vector>

#include "raildyn/vehicle/vehicle.hpp"

namespace raildyn {

struct ModalWheelset {
  double rigid_mass = 0;            ///< m_r [kg]
  std::vector<WheelMode> modes;     ///< elastic modes in file order
  std::vector<std::string> labels;  ///< the `mode` column (empty strings if absent)
  /// Columns shape_left_per_sqrt_kg and shape_right_per_sqrt_kg instead of
  /// shape_per_sqrt_kg: the whole wheelset on two rails (rigid_mass_kg its
  /// whole mass, the shapes at both contact points normalised to it).
  bool sided = false;
};

// The file is read by parse_modal_wheelset / read_modal_wheelset, with the
// one CSV reader of raildyn (io/csv.hpp).

}  // namespace raildyn
