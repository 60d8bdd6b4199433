#include "optimise/subject_optimiser.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "projection/core/checks.h"
#include "projection/core/error.h"

namespace dome {
namespace {

struct Context {
  const SubjectObjective* objective;
  double bound;
  int evaluations = 0;
};

SweetSpotSettings from_array(const double* x) { return {x[0], x[1], x[2], x[3]}; }

// Outside the search space: a cost above any feasible J that grows with the
// violation, so the simplex walks back in.
double violation(const SweetSpotSettings& s, double bound) {
  double v = 0.0;
  v += std::max(0.0, s.eye().norm() - bound);
  v += std::max(0.0, s.lens().norm() - bound);
  v += std::max(0.0, s.lz - s.ez + 1e-9);
  return v;
}

double nlopt_cost(unsigned /*n*/, const double* x, double* /*grad*/, void* data) {
  auto* c = static_cast<Context*>(data);
  ++c->evaluations;
  const SweetSpotSettings s = from_array(x);
  const double v = violation(s, c->bound);
  if (v > 0.0) {
    const double ceiling = c->objective->options().lost_penalty_rad * (c->objective->landmarks().size() + 1);
    return ceiling + 1e3 * v;
  }
  return c->objective->cost(s);
}

const char* result_name(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS:
      return "success";
    case NLOPT_STOPVAL_REACHED:
      return "stopval reached";
    case NLOPT_FTOL_REACHED:
      return "ftol reached";
    case NLOPT_XTOL_REACHED:
      return "xtol reached";
    case NLOPT_MAXEVAL_REACHED:
      return "maxeval reached";
    case NLOPT_MAXTIME_REACHED:
      return "maxtime reached";
    case NLOPT_ROUNDOFF_LIMITED:
      return "roundoff limited";
    default:
      return "failure";
  }
}

struct Run {
  SweetSpotSettings settings;
  double cost = std::numeric_limits<double>::infinity();
  nlopt_result result = NLOPT_FAILURE;
};

Run run_once(Context* c, const SweetSpotSettings& start, const SubjectOptions& o) {
  nlopt_opt opt = nlopt_create(o.method == SubjectMethod::kSubplex ? NLOPT_LN_SBPLX : NLOPT_LN_NELDERMEAD, 4);
  const double lo[4] = {-o.bound, -o.bound, -o.bound, -o.bound};
  const double hi[4] = {o.bound, o.bound, o.bound, o.bound};
  nlopt_set_lower_bounds(opt, lo);
  nlopt_set_upper_bounds(opt, hi);
  nlopt_set_min_objective(opt, nlopt_cost, c);
  nlopt_set_xtol_abs1(opt, o.xtol_abs);
  nlopt_set_maxeval(opt, o.max_evaluations);
  nlopt_set_initial_step1(opt, o.initial_step);
  double x[4] = {start.ey, start.ez, start.ly, start.lz};
  Run r;
  r.result = nlopt_optimize(opt, x, &r.cost);
  nlopt_destroy(opt);
  r.settings = from_array(x);
  return r;
}

double round2(double v) { return std::round(v * 100.0) / 100.0; }

}  // namespace

bool feasible(const SweetSpotSettings& s, double bound) { return violation(s, bound) == 0.0; }

SweetSpotSettings start_settings(const SweetSpotSettings& g, int k, const SubjectOptions& o) {
  // Fixed directions: along the two pairs that trade against each other most
  // (eye height against lens height, eye depth against lens depth).
  static const double kOffsets[][4] = {
      {1, 0, -1, 0}, {-1, 0, 1, 0},    {0, 1, 0, -1}, {0, -1, 0, 1},
      {1, 1, 1, 1},  {-1, -1, -1, -1}, {1, -1, 0, 0}, {0, 0, 1, -1},
  };
  const double* d = kOffsets[(k - 1) % 8];
  const double scale = o.start_offset * (1 + (k - 1) / 8);
  SweetSpotSettings s{g.ey + scale * d[0], g.ez + scale * d[1], g.ly + scale * d[2], g.lz + scale * d[3]};
  // Pull an infeasible start back towards the geometric settings.
  for (int i = 0; i < 30 && !feasible(s, o.bound); ++i) {
    s = {0.5 * (s.ey + g.ey), 0.5 * (s.ez + g.ez), 0.5 * (s.ly + g.ly), 0.5 * (s.lz + g.lz)};
  }
  return feasible(s, o.bound) ? s : g;
}

void SubjectOptions::validate() const {
  if (!(bound > 0 && bound < 1)) reject("bound", "must lie in (0, 1) dome radii");
  require_at_least(starts, 1, "starts");
  require_non_negative(start_offset, "start_offset");
  require_positive(initial_step, "initial_step");
  require_positive(xtol_abs, "xtol_abs");
  require_at_least(max_evaluations, 1, "max_evaluations");
}

SubjectResult optimise_settings(const SubjectObjective& objective, const SweetSpotSettings& geometric,
                                const SubjectOptions& o) {
  o.validate();
  if (!(geometric.ez > geometric.lz)) {
    throw InputError("", 0, "eye",
                     "the eye is ahead of the lens (EZ = " + std::to_string(geometric.ez) +
                         " <= LZ = " + std::to_string(geometric.lz) + "): the eye must sit behind the lens");
  }
  if (!feasible(geometric, o.bound)) {
    throw InputError("", 0, "eye",
                     "eye or lens too close to the screen: need |E| and |L| below " +
                         std::to_string(o.bound) +
                         " dome radii, got |E| = " + std::to_string(geometric.eye().norm()) +
                         ", |L| = " + std::to_string(geometric.lens().norm()));
  }
  Context c{&objective, o.bound};
  SubjectResult out;
  out.geometric = geometric;
  out.at_geometric = objective.evaluate(geometric);
  Run best;
  best.settings = geometric;
  best.cost = out.at_geometric.objective;
  best.result = NLOPT_SUCCESS;
  for (int k = 0; k < std::max(1, o.starts); ++k) {
    const SweetSpotSettings start = k == 0 ? geometric : start_settings(geometric, k, o);
    const Run r = run_once(&c, start, o);
    // Strictly better only: ties keep the earlier start (the geometric one).
    if (r.cost < best.cost) {
      best = r;
      out.best_start = k;
    }
  }
  if (o.polish) {
    const Run r = run_once(&c, best.settings, o);
    if (r.cost < best.cost) best = r;
  }
  out.settings = best.settings;
  out.stop_reason = result_name(best.result);
  out.evaluations = c.evaluations;
  out.optimum = objective.evaluate(out.settings);
  out.rounded = {round2(out.settings.ey), round2(out.settings.ez), round2(out.settings.ly),
                 round2(out.settings.lz)};
  out.optimum_rounded = objective.evaluate(out.rounded);
  return out;
}

}  // namespace dome
