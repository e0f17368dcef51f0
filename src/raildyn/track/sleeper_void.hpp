#pragma once
/// @file
/// A void (hanging sleeper) under a beam sleeper on distributed ballast
/// (docs/theory.md §1.12, docs/input.md [[track.void]]).
///
/// Two rails, [track.sleeper] model = "beam" with [track.ballast] model =
/// "distributed": the Winkler layer k_f ‖ c_f [N/m², N s/m²] under the sleeper
/// is split at the sleeper's centre into the two rail seats' halves (as the
/// ballast blocks are). A void under rail seat r acts on the layer over its
/// span y ∈ [a, b] (y across the track, 0 at the centre, the left seat at
/// −s/2): the seat's whole half (from the sleeper's end to its centre) or, with
/// SupportModel::void_length ℓ_v, the part of that half within ±ℓ_v/2 of the
/// seat. Over the span the layer is unilateral with the clearance g:
///   p(y) = max(0, k_f (Δ(y) − g) + c_f Δ̇(y)) for Δ(y) > g, else 0 [N/m],
/// Δ(y) = w_sleeper(y) − z_b (z_b the seat's ballast block, or 0: the ground),
/// the point-ballast void's law (support_law.hpp) per unit length. Over the
/// span the layer is lumped onto the sleeper nodes (one one-sided spring per
/// node, k_f ℓ_j ‖ c_f ℓ_j with ℓ_j the node's share of the covered length,
/// each element part shared by the linear hat functions of its two nodes):
/// the track's K and C carry these springs as the reference linear part in
/// place of the consistent layer there, and the solvers correct each to its
/// law. (Samples of the consistent layer — 4 Gauss points per element — would
/// outnumber the sleeper's DOFs and make the solvers' element compliance
/// singular; one spring per node keeps it definite.) An open void (every
/// node Δ_j < g) is then the layer removed over the span exactly; a closed one
/// differs from the intact layer by the lumping over the span, which vanishes
/// for a rigid translation and with mesh refinement.
/// SupportModel::void_unsupported: the linear track with the layer over the
/// span removed (the unloaded linearisation of a void with g > 0).

#include <Eigen/Dense>
#include <vector>

#include "raildyn/track/track.hpp"

namespace raildyn {

/// Whether seat model `seat` of `spec` has a void on distributed ballast
/// (two rails, beam sleeper, distributed ballast, and a ballast_gap or
/// void_unsupported).
bool distributed_void(const TrackSpec& spec, const SupportModel& seat);

/// The span [from, to] [m] (from ≤ to; empty: from == to) of rail seat
/// `rail`'s void on the sleeper (see above).
struct VoidSpan {
  double from = 0, to = 0;
};
VoidSpan void_span(const TrackSpec& spec, const SupportModel& seat, int rail);

/// One sample of the layer over a void: sleeper element `element` (between
/// sleeper nodes element and element + 1), the displacement shape functions
/// N(y_q) on its DOFs [w1 θ1 w2 θ2], and the length it stands for, ω_q ℓ_q [m]
/// (its spring is k_f ω_q ℓ_q, its dashpot c_f ω_q ℓ_q).
struct LayerPoint {
  int element = 0;
  Eigen::Vector4d shape = Eigen::Vector4d::Zero();
  double length = 0;
};

/// The samples of the layer over `span` on the sleeper mesh `nodes` (in
/// element order, 4 per element the span reaches into; none for an empty span).
std::vector<LayerPoint> layer_points(const SleeperSpec& sleeper, const std::vector<double>& nodes, VoidSpan span);

/// One node of the lumped layer over a void: sleeper node `node` and its
/// share of the covered length [m] (> 0).
struct LayerNode {
  int node = 0;
  double length = 0;
};
/// The nodes of the lumped layer over `span` (node order; none for an empty span).
std::vector<LayerNode> layer_nodes(const std::vector<double>& nodes, VoidSpan span);

/// ∫ Nᵀ N dy [m] over the part [a, b] of sleeper element `element` (the
/// layer's matrix per unit k_f), from the samples above.
Eigen::Matrix4d layer_part(const SleeperSpec& sleeper, const std::vector<double>& nodes, int element, double a,
                           double b);

}  // namespace raildyn
