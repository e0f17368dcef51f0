#include "raildyn/commands/crossing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>
#include <sstream>

#include "raildyn/core/version.hpp"
#include "raildyn/io/crossing_table_csv.hpp"
#include "raildyn/io/result_writer.hpp"

namespace raildyn {

namespace {

using json = nlohmann::ordered_json;

json impact_json(const CrossingImpact& i) {
  json o;
  o["impact"] = i.impact;
  o["distance_m"] = i.distance;
  o["time_s"] = i.time;
  o["drop_m"] = i.drop;
  o["vertical_velocity_m_per_s"] = i.vertical_velocity;
  o["angle_rad"] = i.angle;
  o["velocity_linear_m_per_s"] = i.velocity_linear;
  o["velocity_normal_m_per_s"] = i.velocity_normal;
  return o;
}

}  // namespace

CrossingResult compute_crossing(const LoadedCrossingCase& c) {
  CrossingResult r;
  r.features = crossing_features(c.table);
  if (c.method_b) {
    const FreeFlight flight(c.method_b->flight);
    r.omega = flight.omega();
    r.initial_acceleration = flight.initial_acceleration();
    r.table_impact = method_b_on_table(flight, c.table, c.method_b->takeoff_x.value_or(r.features.crest_x));
    if (c.method_b->ramp) r.ramp_impact = method_b_impact(flight, *c.method_b->ramp);
  }
  return r;
}

json crossing_summary(const LoadedCrossingCase& c, const std::string& case_file, const CrossingResult& r) {
  json o;
  o["raildyn_version"] = kVersion;
  o["command"] = "crossing";
  o["case_file"] = case_file;
  o["title"] = c.title;
  o["conventions"] =
      "x along the track from the crossing's theoretical intersection point, the wheel moving in +x from the wing "
      "rail onto the nose; depths and drops positive down (the wheel centre below its plain-track level)";
  json t;
  t["file"] = "contact_table.csv";
  t["generated"] = c.generated;
  t["rails"] = c.table.rails;
  t["samples"] = c.table.x.size();
  t["x_range_m"] = {c.table.x.front(), c.table.x.back()};
  o["table"] = t;
  json f;
  if (r.features.transfer_x)
    f["transfer_x_m"] = *r.features.transfer_x;
  else
    f["transfer_x_m"] = nullptr;
  f["transfer_slope_change"] = r.features.transfer_slope_change;
  f["lowest_x_m"] = r.features.lowest_x;
  f["lowest_depth_m"] = r.features.lowest_depth;
  f["crest_x_m"] = r.features.crest_x;
  f["crest_depth_m"] = r.features.crest_depth;
  f["fall_m"] = r.features.lowest_depth - r.features.crest_depth;
  o["features"] = f;
  if (c.method_b) {
    json m;
    m["reading"] = std::string(name_of(c.method_b->flight.reading));
    m["omega_rad_per_s"] = r.omega;
    m["initial_acceleration_m_per_s2"] = r.initial_acceleration;
    // A wheel following the rigid rails through the transfer (no flight).
    m["kinematic_velocity_m_per_s"] = c.method_b->flight.speed * r.features.transfer_slope_change;
    const TableImpact& ti = *r.table_impact;
    json tab = impact_json(ti.impact);
    tab["takeoff_x_m"] = ti.takeoff_x;
    if (ti.impact.impact) {
      tab["impact_x_m"] = ti.impact_x;
      tab["impact_rail"] = ti.impact_rail;
    }
    m["on_table"] = tab;
    if (r.ramp_impact) m["on_ramp"] = impact_json(*r.ramp_impact);
    o["method_b"] = m;
  }
  o["notes"] = c.notes;
  o["input"] = c.effective;
  return o;
}

CrossingResult crossing_command(const LoadedCrossingCase& c, const std::string& case_file, const std::string& out,
                                bool overwrite) {
  OutputFolder folder(out, overwrite);  // fails early if OUT exists
  const CrossingResult r = compute_crossing(c);
  std::ostringstream table;
  write_crossing_table(c.table, table);
  write_text_file(folder.file("contact_table.csv"), table.str());
  if (c.method_b) {
    const FreeFlight flight(c.method_b->flight);
    const TableImpact& ti = *r.table_impact;
    const double x0 = ti.takeoff_x, s0 = c.table.support_depth(x0);
    const double reach = ti.impact.impact ? 1.25 * ti.impact.distance : c.table.x.back() - x0;
    const double end = std::min(x0 + reach, c.table.x.back());
    const std::size_t n = 400;
    std::string text = "x_m,wheel_drop_m,support_depth_m\n";
    for (std::size_t k = 0; k <= n; ++k) {
      const double x = x0 + (end - x0) * static_cast<double>(k) / n;
      fmt::format_to(std::back_inserter(text), "{:.17g},{:.17g},{:.17g}\n", x, flight.drop_at(x - x0),
                     c.table.support_depth(std::min(x, c.table.x.back())) - s0);
    }
    write_text_file(folder.file("flight.csv"), text);
  }
  write_json(folder.file("summary.json"), crossing_summary(c, case_file, r));
  folder.commit();
  return r;
}

}  // namespace raildyn
