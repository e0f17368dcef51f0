#include "raildyn/solver/time_integrator.hpp"

#include <fmt/format.h>

#include <array>
#include <stdexcept>
#include <string>

#include "raildyn/solver/generalized_alpha.hpp"
#include "raildyn/solver/modal_solver.hpp"
#include "raildyn/solver/newmark.hpp"

namespace raildyn {

namespace {

std::unique_ptr<TimeIntegrator> make_newmark(const CoupledModel& m, const IntegratorSettings& s) {
  return std::make_unique<NewmarkSolver>(m, s.time);
}

/// The modal solver computes only the track DOFs that the caller reads.
std::unique_ptr<TimeIntegrator> make_modal(const CoupledModel& m, const IntegratorSettings& s) {
  ModalSettings ms;
  ms.time = s.time;
  ms.cutoff = s.scheme.modal_cutoff;
  ms.count = s.scheme.modal_count;
  ms.residual = s.scheme.modal_residual;
  auto solver = std::make_unique<ModalSolver>(m, ms);
  std::vector<int> dofs = s.output_dofs;
  if (dofs.empty()) dofs.push_back(0);  // (an empty list would mean every DOF)
  solver->set_output_dofs(std::move(dofs));
  return solver;
}

std::unique_ptr<TimeIntegrator> make_generalized_alpha(const CoupledModel& m, const IntegratorSettings& s) {
  return std::make_unique<GeneralizedAlphaSolver>(m, s.time,
                                                  GeneralizedAlphaParameters::chung_hulbert(s.scheme.spectral_radius));
}

struct Entry {
  Scheme scheme;
  std::string_view name;
  std::unique_ptr<TimeIntegrator> (*make)(const CoupledModel&, const IntegratorSettings&);
};

/// The factory table: one line per scheme.
constexpr std::array kSchemes{
    Entry{Scheme::newmark, "newmark", make_newmark},
    Entry{Scheme::modal, "modal", make_modal},
    Entry{Scheme::generalized_alpha, "generalized_alpha", make_generalized_alpha},
};

const Entry& entry(Scheme s) {
  for (const Entry& e : kSchemes)
    if (e.scheme == s) return e;
  throw std::logic_error(fmt::format("time integrator: scheme {} is not in the factory table", static_cast<int>(s)));
}

}  // namespace

std::string_view scheme_name(Scheme s) { return entry(s).name; }

std::vector<std::string_view> scheme_names() {
  std::vector<std::string_view> names;
  for (const Entry& e : kSchemes) names.push_back(e.name);
  return names;
}

Scheme scheme_from_name(std::string_view name) {
  for (const Entry& e : kSchemes)
    if (e.name == name) return e.scheme;
  throw std::logic_error(fmt::format("time integrator: no scheme named '{}'", name));
}

std::unique_ptr<TimeIntegrator> make_integrator(const CoupledModel& model, const IntegratorSettings& settings) {
  return entry(settings.scheme.kind).make(model, settings);
}

}  // namespace raildyn
