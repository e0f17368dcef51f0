#pragma once
/// @file
/// The `[noise]` table of a case as plain data (docs/input.md §17, theory
/// §14): where the receivers stand, which sources radiate, how pressures are
/// summed, the rail section, the bands, and (for `raildyn freq`) the
/// roughness that drives rolling noise, (for `raildyn run`) the rail velocity
/// probes of impact noise. Read by io/read_noise.cpp; computed by
/// simulation/noise.hpp (freq) and simulation/impact_noise.hpp (run).
///
/// Receiver coordinates: x along the track [m] (the rail's x), `distance` the
/// horizontal distance from the rail's vertical centre plane (y of the
/// section, docs/theory.md §14.2) [m], `height` above the ground plane z = 0
/// [m]; the rail's foot underside lies at z = rail_height (default 0: the
/// rail stands on the ground/sleeper plane).

#include <optional>
#include <string>
#include <vector>

#include "raildyn/analysis/line_source.hpp"
#include "raildyn/analysis/section_bem.hpp"
#include "raildyn/analysis/weighting.hpp"

namespace raildyn {

/// How the pressure at a receiver is computed.
enum class NoiseField {
  automatic,  ///< "auto": section if distance < kNoiseSectionFieldDistance, else line
  section,    ///< "section": the 2D field of the vibrating section (near field, theory §14.2)
  line,       ///< "line": the rail as a line source (theory §14.3)
};

/// Receivers nearer than this to the rail's centre plane use the 2D section field [m].
inline constexpr double kNoiseSectionFieldDistance = 0.5;

/// One `[[noise.receiver]]`.
struct NoiseReceiverSpec {
  std::string name;
  double x = 0;         ///< [m] along the track
  double distance = 0;  ///< [m] from the rail's centre plane, > 0
  double height = 0;    ///< [m] above the ground plane
  NoiseField field = NoiseField::automatic;
};

/// One band of a (combined) roughness level spectrum [m, dB re 1 µm].
struct NoiseRoughnessBand {
  double wavelength = 0;
  double level = 0;
};

struct NoiseSpec {
  std::vector<NoiseReceiverSpec> receivers;
  bool rail = true, sleeper = true, wheel = true;  ///< sources on/off
  bool coherent = false;                           ///< line sum with phase (true) or energetic
  analysis::Ground ground = analysis::Ground::none;
  double high_pass = 0;  ///< [Hz] f_c of a 4th-order Butterworth high-pass magnitude on every mean square; 0 = off
  analysis::Weighting weighting = analysis::Weighting::A;
  std::string section_name = "UIC60";      ///< "UIC60", "UIC54" or the polygon CSV file as given
  analysis::SectionPolygon section;        ///< the rail cross-section polygon [m]
  double rail_height = 0;                  ///< [m] of the foot underside above the ground plane
  double band_min = 100, band_max = 5000;  ///< [Hz] nominal one-third-octave centres of the first and last band
  int per_band = 5;                        ///< frequencies averaged per band (freq)
  // Rolling noise (raildyn freq): combined wheel + rail roughness, contact filter.
  std::vector<NoiseRoughnessBand> roughness;  ///< combined spectrum (rail and wheel summed energetically)
  std::string roughness_source;               ///< how it was given, for the summary
  bool contact_filter = true;                 ///< multiply ⟨r²⟩ by the band mean of sinc²(π b/λ)
  double contact_length = 0;                  ///< b [m] (0: 2a of the static Hertz contact)
  // Geometry of the sources.
  double wheel_radius = 0.46;   ///< a [m] of the wheel's tread and web
  double wheel_width = 0.135;   ///< b [m] of the tread (the radiating cylinder segment)
  double wheel_volume = 0.045;  ///< V [m³] of the wheel (its dipole strength moving in its plane)
  /// The radiating modes of modal wheelsets (vehicle model C with the modes
  /// file's radiation columns; docs/theory.md §14.7): the vehicle DOF name of
  /// the modal coordinate ("<wheel>.mode<k>"), n, and the rms velocities per
  /// unit modal velocity [1/√kg] (WheelMode).
  struct WheelModeRadiation {
    std::string dof;
    int nodal_diameters = 0;
    double axial_rms = 0, radial_rms = 0;
  };
  std::vector<WheelModeRadiation> wheel_modes;
  double sleeper_length = 1.25;  ///< [m] per rail seat (half a 2.5 m sleeper)
  double sleeper_width = 0.25;   ///< [m]
  // Impact noise (raildyn run): the rail velocity probes along x.
  double rail_span = 10;                 ///< [m] the rail within ± rail_span of a receiver radiates
  double rail_spacing = 0.1;             ///< [m] between the added probes (rail_probes = "auto")
  std::vector<std::size_t> rail_probes;  ///< indices into CaseSpec::output.probes of the rail velocity probes
  /// indices into CaseSpec::output.probes of the sleeper velocity probes (sources "sleeper"; one per
  /// sleeper within rail_span of a receiver, added by the reader)
  std::vector<std::size_t> sleeper_probes;
};

}  // namespace raildyn
