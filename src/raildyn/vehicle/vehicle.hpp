#pragma once
/// @file
/// The vehicle as a small linear mechanical system: dense M, C, K over its
/// DOFs, a constant load vector (gravity and prescribed static loads), and the
/// wheels through which it touches the rail.
///
/// Signs: DOF displacements positive downwards [m], pitch rotations β [rad]
/// positive nose-down (a point at lever arm x, positive forward, moves down by
/// x·β), forces positive downwards [N]. Gravity g = 9.81 m/s².
/// A wheel's contact point moves vertically as z_c = bᵀ q (b: contact
/// vector), which covers a contact DOF of a rigid or spring-coupled wheel
/// today and modal wheelsets later. The contact force P ≥ 0 acts upwards on
/// the vehicle (−P b) and downwards on the rail.
///
/// Zhai's 10-DOF half car of seed 001 (assemble_half_car) is built from rigid
/// bodies and lever-arm suspension elements with the same VehicleBuilder.
///
/// Built-in wheel models of seed 002 §3.2: A (rigid wheel mass), B (wheel
/// mass Mw + contact mass mw joined by kw ‖ cw) and C (flexible wheelset from
/// modal data: rigid-body mass m_r plus modal coordinates η_k with unit modal
/// mass, z_c = z_r + Σ φ_k η_k, optionally with B's contact spring and mass);
/// model D is two such wheelsets at a wheelbase. For a wheel with static load
/// W the load carried through the primary suspension, W − (Mw + mw) g, is
/// applied to the wheel (rigid-body) mass, so that the static contact force
/// is exactly W.

#include <Eigen/Dense>
#include <complex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace raildyn {

inline constexpr double kGravity = 9.81;  ///< [m/s^2]

/// One wheel as it touches the rail.
struct VehicleWheel {
  std::string name;         ///< used in output column names, e.g. "w1"
  double offset = 0;        ///< x of the wheel relative to the leading wheel [m] (≤ 0: behind)
  Eigen::VectorXd contact;  ///< z_contact = contactᵀ q
  int body_dof = -1;        ///< DOF reported as the wheel displacement
  /// The wheel's displacement on its wheelset, z_w = body_pointᵀ q: e_body_dof
  /// on one rail; z ∓ (s/2) φ of a two-rail wheelset (the side of this wheel).
  Eigen::VectorXd body_point;
  /// The rail the wheel runs on: 0 = the left rail (or the only rail of a
  /// one-rail track), 1 = the right rail (TrackSpec::rails = 2).
  int rail = 0;
};

/// Assembled vehicle (constant once built).
struct Vehicle {
  Eigen::MatrixXd mass, damping, stiffness;  ///< n × n
  Eigen::VectorXd load;                      ///< constant external load [N], downwards
  std::vector<std::string> dof_names;
  std::vector<VehicleWheel> wheels;
  int dofs() const { return static_cast<int>(load.size()); }
};

/// DOFs of a rigid body with bounce z [m] and pitch β [rad].
struct BodyDofs {
  int bounce = -1;
  int pitch = -1;  ///< −1: no pitch DOF (point mass)
};

/// A point of a body where a suspension element is attached: the point at
/// lever arm x [m] (positive forward, +x) from the body's reference point.
/// Pitch sign convention: β > 0 turns the body nose-down, i.e. the point at
/// lever x moves downwards by x·β, so its displacement is z + x·β (z down,
/// x forward). bounce = −1 is the ground (fixed).
///
/// On two rails a body may also roll (φ [rad], about the track centre line,
/// the sign of track.hpp's SleeperSpec: y positive to the right, a point at
/// lateral position y moves down by y·φ): the point then moves by
/// z + x·β + y·φ.
struct Attachment {
  int bounce = -1;
  int pitch = -1;
  double lever = 0;    ///< [m]
  int roll = -1;       ///< −1: no roll DOF
  double lateral = 0;  ///< y of the point [m] (used with roll)
};

/// Assembles a vehicle from point masses, rigid bodies (bounce + pitch),
/// Kelvin elements (also at lever arms) and wheels.
/// Masses, inertias, stiffnesses and damping out of range throw InputError;
/// an attachment to ground as first end, a DOF index outside the vehicle or a
/// non-finite coefficient (the calling code's mistake) std::logic_error.
class VehicleBuilder {
 public:
  /// Adds a translational DOF with mass m [kg] (> 0) under gravity plus an extra
  /// constant downward force [N]. Returns its index.
  int add_mass(const std::string& name, double mass, double extra_force = 0);
  /// Adds a rigid body with bounce (mass m [kg] > 0, under gravity plus
  /// `extra_force` [N] downwards at its reference point) and pitch (inertia
  /// J [kg m²] > 0 about the reference point, which is its centre of mass).
  /// DOF names: "<name>.z" and "<name>.beta".
  BodyDofs add_body(const std::string& name, double mass, double inertia, double extra_force = 0);
  /// Spring k [N/m] ‖ dashpot c [N s/m] between DOFs a and b (b = −1: ground).
  void add_kelvin(int a, int b, double stiffness, double damping);
  /// Spring k ‖ dashpot c between point a on one body and point b on another
  /// (b.bounce = −1: ground). Its deformation (compression when a lies above b
  /// and moves down towards it) is
  ///   d = z_a + x_a β_a + y_a φ_a − z_b − x_b β_b − y_b φ_b,
  /// potential energy ½ k d², i.e. K += k g gᵀ with g the coefficient vector of d.
  void add_kelvin(const Attachment& a, const Attachment& b, double stiffness, double damping);
  /// Spring k ‖ dashpot c whose deformation is the linear combination
  /// d = Σ coef·q[dof] of the given (dof, coef) terms: K += k g gᵀ, C += c g gᵀ.
  void add_kelvin(const std::vector<std::pair<int, double>>& deformation, double stiffness, double damping);
  /// Adds a rotational DOF "<name>" of inertia J [kg m²] > 0 (pitch or roll
  /// of a body, no gravity moment). Returns its index.
  int add_rotation(const std::string& name, double inertia, double extra_moment = 0);
  /// Adds a constant generalized load [N or N m] on an existing DOF.
  void add_load(int dof, double load);
  /// Adds a modal coordinate η [m √kg] of unit modal mass, natural angular
  /// frequency ω [rad/s] (> 0) and damping ratio ζ (≥ 0): M = 1, K = ω²,
  /// C = 2ζω, no gravity load (an elastic mode is mass-orthogonal to the
  /// rigid-body translation, so gravity does not load it). Returns its index.
  int add_modal_coordinate(const std::string& name, double omega, double damping_ratio);
  /// A wheel touching the rail at `offset` [m] behind/ahead of the leading wheel,
  /// with contact DOF `contact_dof` and reported body DOF `body_dof`.
  void add_wheel(const std::string& name, double offset, int contact_dof, int body_dof);
  /// A wheel whose contact point moves as z_c = Σ coef·q[dof] (e.g. a modal
  /// wheelset: z_r + Σ φ_k η_k) on rail `rail` (0 left or only, 1 right).
  void add_wheel(const std::string& name, double offset, const std::vector<std::pair<int, double>>& contact,
                 int body_dof, int rail = 0);
  /// Sets the body point (VehicleWheel::body_point) of the last wheel added
  /// (default: its body DOF).
  void set_wheel_body_point(const std::vector<std::pair<int, double>>& point);
  Vehicle build() const;

 private:
  struct Spring {
    std::vector<std::pair<int, double>> g;
    double k, c;
  };  // d = Σ coef·q[dof]
  struct Wheel {
    std::string name;
    double offset;
    std::vector<std::pair<int, double>> contact;
    int body;
    int rail = 0;
    std::vector<std::pair<int, double>> body_point;  ///< empty: {(body, 1)}
  };
  std::vector<std::string> names_;
  std::vector<double> mass_, force_;
  std::vector<Spring> springs_;
  std::vector<Wheel> wheels_;
};

/// Wheel model of seed 002 §3.2.
enum class WheelModel {
  rigid,           ///< model A: one rigid mass
  contact_spring,  ///< model B: wheel mass + contact mass joined by kw ‖ cw
  modal            ///< model C: flexible wheelset from modal data (+ optional contact spring)
};

/// One elastic mode of a flexible wheelset (model C), as seen from one rail.
struct WheelMode {
  double frequency = 0;      ///< f_k [Hz], > 0
  double damping_ratio = 0;  ///< ζ_k [-], ≥ 0
  double shape = 0;          ///< φ_k [1/√kg]: mass-normalised mode shape at this rail's contact point
  /// Two rails: `shape` is φ_k at the left contact point and this at the
  /// right one, both normalised to the whole wheelset. false: the one-rail
  /// form (normalised to half the wheelset; on two rails the mode is taken
  /// as symmetric, φ_L = φ_R = shape/√2, docs/theory.md §4.3).
  bool sided = false;
  double shape_right = 0;  ///< φ_k at the right contact point [1/√kg] (sided)
  /// Radiation of the mode (noise, docs/theory.md §14.7; optional columns of the
  /// modes file): its number of nodal diameters n (−1: the mode does not radiate)
  /// and the spatial rms normal velocity per unit modal velocity [1/√kg] of the
  /// web's axial motion (over both faces, 2πa²) and of the tread's radial motion
  /// (over the tread, 2πab).
  int nodal_diameters = -1;
  double axial_rms = 0, radial_rms = 0;
};

/// Parameters of one wheel (one rail, half a wheelset).
struct WheelSpec {
  std::string name;
  double offset = 0;  ///< [m] relative to the leading wheel, ≤ 0
  WheelModel model = WheelModel::rigid;
  double mass = 0;               ///< Mw [kg]
  double static_load = 0;        ///< W, static wheel–rail contact force [N]
  double contact_mass = 0;       ///< mw [kg] (model B)
  double contact_stiffness = 0;  ///< kw [N/m] (model B)
  double contact_damping = 0;    ///< cw [N s/m] (model B)
  /// Model C: `mass` is the rigid-body mass m_r; these are the elastic modes
  /// (docs/theory.md §4.1). A contact spring (contact_mass, contact_stiffness,
  /// contact_damping) between the wheelset's contact point and a contact mass
  /// is added when contact_stiffness > 0.
  std::vector<WheelMode> modes;
  int rail = 0;  ///< 0: the left (or only) rail, 1: the right rail
};

/// Zhai's 10-DOF half car (seed 001, Tao & Zhang 2022 Fig. 1 / Table 1):
/// car body (bounce z_c, pitch β_c), two bogies (z_t1, β_t1, z_t2, β_t2; 1 =
/// front), four wheels (bounce z_w1…z_w4; w1 leading). One primary Kelvin
/// element per wheel (wheel → bogie at ±wheelbase/2 about the bogie centre),
/// one secondary per bogie (bogie centre → car body at ±bogie_centre_distance/2
/// about the car centre). Gravity acts on every mass; the car body weight acts
/// at its centre (no extra moment), so a symmetric car loads all wheels equally
/// with (Mc/4 + Mt/2 + Mw) g.
struct HalfCarSpec {
  double car_mass = 0;                  ///< Mc [kg]
  double car_inertia = 0;               ///< Jc [kg m²] (pitch)
  double bogie_mass = 0;                ///< Mt [kg], each bogie
  double bogie_inertia = 0;             ///< Jt [kg m²], each bogie
  double wheel_mass = 0;                ///< Mw [kg], each wheel(set) on this rail
  double primary_stiffness = 0;         ///< Ks1 [N/m], per wheel
  double primary_damping = 0;           ///< Cs1 [N s/m], per wheel
  double secondary_stiffness = 0;       ///< Ks2 [N/m], per bogie
  double secondary_damping = 0;         ///< Cs2 [N s/m], per bogie
  double bogie_centre_distance = 18.0;  ///< 2 l_c: distance between the bogie centres [m]
  double wheelbase = 2.4;               ///< 2 l_t: distance between the wheels of a bogie [m]
  // Two rails (half_car_model with rails = 2; docs/theory.md §4.3): the masses
  // and inertias are the whole bodies', wheel_mass the whole wheelset's, one
  // primary element per axle box and one secondary element per bogie side.
  double car_roll_inertia = 0;       ///< [kg m²] > 0 on two rails
  double bogie_roll_inertia = 0;     ///< [kg m²] > 0 on two rails, each bogie
  double wheelset_roll_inertia = 0;  ///< [kg m²] > 0 on two rails, each wheelset
  double primary_spacing = 0;        ///< lateral distance 2 b_p between the primary elements [m]
  double secondary_spacing = 0;      ///< lateral distance 2 b_s between the secondary elements [m]
};

/// A rigid body of a vehicle described body by body ([[vehicle.body]],
/// docs/input.md §4.3.2). DOFs "<name>.z" (bounce), "<name>.beta" (pitch, if
/// pitch_inertia > 0), "<name>.phi" (roll, if roll_inertia > 0; two rails).
/// Gravity acts at the reference point, which is the centre of mass.
struct BodySpec {
  std::string name;
  double mass = 0;           ///< [kg] > 0
  double pitch_inertia = 0;  ///< [kg m²] about the centre of mass; 0: no pitch DOF
  double roll_inertia = 0;   ///< [kg m²] about the track centre line; 0: no roll DOF
  double x = 0;              ///< position in the vehicle frame [m], + forward
};

/// A wheelset. One rail: one wheel (half a wheelset, as models A–D today).
/// Two rails: a rigid axle with bounce z ("<name>.wheel") and roll φ
/// ("<name>.roll") of the whole wheelset (mass, roll_inertia > 0) and a left
/// (rail 0, y = −s/2) and a right wheel (rail 1, y = +s/2) whose wheelset
/// points move by z ∓ (s/2) φ (+ Σ φ_k η_k for model C). Model B adds a
/// contact spring and mass per wheel.
struct WheelsetSpec {
  std::string name;
  double x = 0;  ///< position in the vehicle frame [m]; the leading wheelset has the largest x
  WheelModel model = WheelModel::rigid;
  double mass = 0;               ///< one rail: Mw of the wheel; two rails: the whole wheelset [kg]
  double roll_inertia = 0;       ///< two rails: about the track centre line [kg m²] > 0
  std::vector<WheelMode> modes;  ///< model C
  double contact_mass = 0, contact_stiffness = 0, contact_damping = 0;  ///< per wheel (model B, C)
  /// Prescribed static contact force per wheel [N] (one per rail, left
  /// first), the wheelset carrying W − its own weight as a constant load; empty:
  /// the wheelset is loaded only by gravity and its connections.
  std::vector<double> static_load;
};

/// A Kelvin element (spring k ‖ dashpot c) between two bodies, a body and a
/// wheelset, or a body and the ground (`to` empty). Deformation
/// d = z_from + lever_from β_from + y φ_from − (the same at `to`).
struct ConnectionSpec {
  std::string from, to;
  double lever_from = 0, lever_to = 0;  ///< x of the point relative to each end's reference point [m]
  double y = 0;                         ///< lateral position [m] (two rails)
  double stiffness = 0, damping = 0;    ///< [N/m], [N s/m]
};

/// A vehicle as bodies, wheelsets and connections; models A–D and the half
/// car are presets of it (preset_model, half_car_model).
struct VehicleModelSpec {
  int rails = 1;
  double rail_seat_spacing = 0;  ///< s [m], two rails
  std::vector<BodySpec> bodies;
  std::vector<WheelsetSpec> wheelsets;
  std::vector<ConnectionSpec> connections;
  /// x from which the wheel offsets are measured; unset: the leading
  /// wheelset's x (the presets set 0, their leading wheel's offset).
  std::optional<double> reference_x;
};

/// The four wheels of a half car (names w1…w4, offsets 0, −2l_t, −2l_c,
/// −2l_c − 2l_t relative to the leading wheel; mass = Mw; static_load = the
/// statically determined (Mc/4 + Mt/2 + Mw) g).
std::vector<WheelSpec> half_car_wheels(const HalfCarSpec& car);

/// Vehicle: a set of independent wheels moving together at constant speed,
/// or (half_car set) Zhai's half car.
struct VehicleSpec {
  double speed = 0;               ///< [m/s], > 0, in +x
  double position = 0;            ///< x of the leading wheel at t = 0 [m]
  std::vector<WheelSpec> wheels;  ///< with half_car: must be half_car_wheels(*half_car)
  std::optional<HalfCarSpec> half_car;
  /// A vehicle given body by body, or a preset on two rails: assembled by
  /// build_vehicle; `wheels` then lists its wheels (model_wheels).
  std::optional<VehicleModelSpec> model;
};

/// Assembles bodies, wheelsets and connections. DOF order: the bodies (z,
/// β, φ each), then each wheelset (z, φ, modes, contact masses), springs in
/// the order wheelsets' own, connections. Wheel offsets x − x_lead.
/// @throws InputError for non-physical values, unknown connection ends, a
/// two-rail wheelset without roll inertia.
Vehicle build_vehicle(const VehicleModelSpec& m);
/// Models A–D (one rail; `wheels` as read) as wheelsets: the same DOFs,
/// matrices and loads as the direct assembly of one independent wheel each.
/// On two rails (rails = 2) each WheelSpec is a wheelset with two wheels of
/// its parameters, `mass` the whole wheelset's and `roll_inertia` J.
VehicleModelSpec preset_model(const std::vector<WheelSpec>& wheels, int rails = 1, double rail_seat_spacing = 0,
                              double roll_inertia = 0);
/// The wheels of m as WheelSpec (names "<ws>" or "<ws>_left"/"<ws>_right",
/// offsets, rails, masses, modes) with the static contact forces `loads`.
std::vector<WheelSpec> model_wheels(const VehicleModelSpec& m, const std::vector<double>& loads);
/// The static contact forces P_j [N] of the vehicle standing on rigid rails:
/// K q + B P = f, Bᵀ q = 0. @throws InputError if the vehicle is not
/// supported (a singular system: a body without a path to a wheel or ground)
/// or a wheel would lift (P_j ≤ 0).
std::vector<double> static_contact_forces(const Vehicle& v);

/// Zhai's half car as bodies, wheelsets and connections (one rail: the DOFs
/// and matrices of assemble_half_car; two rails: car body and bogies with
/// bounce, pitch and roll, four rigid-axle wheelsets, the primary and
/// secondary elements at y = ∓b_p, ∓b_s). Does not check the values.
VehicleModelSpec half_car_model(const HalfCarSpec& car, int rails = 1, double rail_seat_spacing = 0);

/// Builds Zhai's half car from rigid bodies and suspension elements (DOFs:
/// car.z, car.beta, bogie1.z, bogie1.beta, bogie2.z, bogie2.beta, w1…w4.wheel).
/// Throws InputError for non-positive masses/inertias/stiffnesses or geometry.
Vehicle assemble_half_car(const HalfCarSpec& car);

/// Builds the vehicle of independent A/B/C wheels. Throws InputError
/// for non-physical values (non-positive masses or stiffness, W < (Mw + mw) g,
/// non-positive modal frequency, negative damping ratio, non-finite values).
/// Model C DOFs: "<wheel>.wheel" (z_r), "<wheel>.mode<k>" (η_k, k = 1…n) and,
/// with a contact spring, "<wheel>.contact".
Vehicle assemble_vehicle(const VehicleSpec& spec);

/// Receptance matrix of the vehicle at its wheels' contact points [m/N],
///     G_w(ω) = Bᵀ (K − ω² M + iω C)⁻¹ B,     B = [b_1 … b_nw],
/// G_w(i, j) = complex amplitude of the downward displacement of contact
/// point i per unit downward harmonic force F e^{iωt} at contact point j
/// (convention e^{iωt}). For a rigid mass m: −1/(m ω²). Symmetric.
/// @throws InputError if ω is not > 0 and finite (the rigid-body
///         modes make the vehicle singular at ω = 0), or if the dynamic
///         stiffness is singular at ω (an undamped resonance).
Eigen::MatrixXcd wheel_receptance(const Vehicle& vehicle, double omega);

}  // namespace raildyn
