#pragma once
/// \file energy_drift.hpp
/// --contact, --drift-tolerance and --allow-drift: the contact rule of a rigid collider and what
/// a run does when its energy books (EnergyLedger) leave their tolerance. Run::energy_check
/// turns the books into the status.

#include "parameters.hpp"

#include <springs/colliders/contact_rule.hpp>
#include <springs/energy_ledger.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/io/format.hpp>
#include <springs/time_step.hpp>

#include <string>

namespace springs::app {

struct DriftOptions {
  double tolerance = default_drift_tolerance;  ///< --drift-tolerance [1]
  bool allow = false;                          ///< --allow-drift
};

/// Adds --contact (the names of contact_rule_names(); `rule` holds the name) to an app's options.
inline void add_contact_option(Parameters& p, std::string& rule, const std::string& what) {
  p.add("contact", rule,
        "how a contact with " + what +
            " is resolved: mirror (the exercise's, sections 3.9.4-3.9.5), time-of-impact, or split-step (keeps the "
            "energy; docs/contacts.md)",
        contact_rule_names());
}

/// Adds --drift-tolerance and --allow-drift.
inline void add_drift_options(Parameters& p, DriftOptions& o) {
  p.add("drift-tolerance", o.tolerance,
        "relative energy drift (|E(t) - E(0)|, with damping |E(t) + dissipated - E(0)|, over |E(0)|) beyond which "
        "the run stops with status \"energy drift\" (exit 3); the exercises' default runs stay below 2.2 %",
        "1", Range::positive(1));
  p.add_flag("allow-drift", o.allow, "run to the end when the energy drifts beyond --drift-tolerance (the summary still says so)");
}

/// The likely cause of a drift, for the message, from the step `plan` and the contact rule: a
/// step forced above the stability limit, an integrator that does not keep energy (not
/// symplectic: its own numerical damping or growth), the mirror or time-of-impact rule (first
/// order in dt per contact), or else a dt too large for the contacts.
inline std::string drift_cause(ContactRule rule, const TimeStepPlan& plan) {
  const std::string dt = io::format_number(plan.dt_used);
  if (plan.forced) {
    return "dt = " + dt + " is above the estimated stability limit " + io::format_number(plan.limit) +
           "; use a smaller --dt (or --dt auto)";
  }
  const bool symplectic = with_integrator(plan.integrator, [](auto i) { return decltype(i)::symplectic; });
  if (!symplectic) {
    return std::string("the integrator ") + integrator_name(plan.integrator) +
           " does not keep energy (its own numerical damping or growth at dt = " + dt +
           "); use a smaller --dt or a symplectic integrator (leapfrog)";
  }
  const std::string step = "dt = " + dt + " too large for the contacts (try a smaller --dt)";
  if (rule == ContactRule::split_step) return step;
  return std::string("the ") + contact_rule_name(rule) +
         " contact rule, whose energy error per contact is first order in dt (use --contact split-step), or " + step;
}

}  // namespace springs::app
