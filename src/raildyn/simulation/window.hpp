#pragma once
/// @file
/// A track window that moves with the vehicle (docs/theory.md §6.2,
/// docs/input.md §4.7 `window`): kilometre-long runs at bounded cost and memory.
///
/// The user's [track] of N identical bays of length L is a window on an
/// endless periodic track. Each time the leading wheel has advanced k·L past
/// its start position on the window (k = `shift` bays), the window moves
/// forward by k bays: every track DOF takes the state (u, v, a) of the DOF k
/// bays ahead of it — the same physical point of the endless track — the k
/// bays leaving at the back are dropped and the k bays entering at the front
/// start at rest (the undisturbed track ahead; displacements from the
/// unloaded rest position). The wheels' window positions move back by k·L
/// (CoupledModel::origin += k·L) while the irregularities stay evaluated at the
/// global position. Vehicle state, contact forces and time are unchanged.

#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "raildyn/excitation/roughness.hpp"
#include "raildyn/solver/coupled_model.hpp"

namespace raildyn {

/// The DOF map of a window shift by `bays` bays on a periodic track.
class TrackWindow {
 public:
  /// Builds the map and checks that the track is periodic per bay: uniform
  /// supports (equal spacing, identical properties), an even
  /// elements_per_bay (so that the end half-bays are half a bay's mesh), no
  /// extra nodes (rail probes), no entry in spec.non_periodic (zones, joints,
  /// voids, explicit sleeper positions), and at least bays + 2 bays.
  /// @throws InputError naming what breaks the periodicity.
  TrackWindow(const Track& track, int bays);

  int bays() const { return bays_; }
  /// k·L [m]: how far the window moves per shift.
  double shift_length() const { return length_; }
  /// Per window DOF: the DOF it takes its state from (k bays ahead), −1 if it
  /// enters at rest. source()[i] > i for every mapped DOF.
  const std::vector<int>& source() const { return source_; }
  /// Number of DOFs that carry state across a shift.
  int carried_dofs() const { return carried_; }

  /// Shifts the track part (u, v, a) of `s` in place.
  /// @throws std::logic_error if the state does not belong to the track.
  void shift(CoupledState& s) const;

 private:
  int bays_ = 1;
  double length_ = 0;
  std::vector<int> source_;
  int carried_ = 0;
};

/// Random roughness (Roughness, docs/theory.md §3.4) on [start, end] tabulated
/// chunk by chunk along the stretch the wheels are on, so that the memory does
/// not grow with the length of the run: chunks of `chunk` metres, each a
/// Roughness tabulated over [start + i·chunk, start + (i+1)·chunk]. Outside the
/// tabulated chunks it sums the sinusoids directly (the same function, up to
/// the ≤ 6·10⁻⁵ relative interpolation error of the table).
class SlidingRoughness final : public Irregularity {
 public:
  /// Arguments as Roughness (components unfiltered; filter_length applied exactly
  /// to each sinusoid). @throws InputError as Roughness, or chunk ≤ 0.
  SlidingRoughness(std::vector<RoughnessComponent> components, double start, double end, double filter_length,
                   std::string label, double chunk = 2.0);
  double depth(double x) const override;
  std::string describe() const override;

  /// Tabulates the chunks that overlap [a, b] and drops the others. A cache:
  /// depth() is the same function whatever is tabulated (hence const). Not
  /// thread-safe: one model per run.
  void cover(double a, double b) const;
  /// Grid points tabulated now.
  std::size_t grid_points() const;
  double grid_spacing() const { return direct_.grid_spacing(); }

 private:
  std::vector<RoughnessComponent> raw_;
  double start_, end_, filter_, chunk_;
  std::string label_;
  Roughness direct_;        // no table: sums directly
  mutable long first_ = 0;  // index of chunks_.front()
  mutable std::deque<Roughness> chunks_;
};

/// Calls SlidingRoughness::cover(a, b) on every sliding roughness of the model's
/// rail excitation; returns the number of grid points tabulated now.
std::size_t cover_sliding_roughness(const CoupledModel& model, double a, double b);

}  // namespace raildyn
