#pragma once
// Optimal SPIClops settings for one subject (SPEC §6, thesis section 4.4):
// minimise the landmark objective (subject_objective.h) over EY, EZ, LY, LZ
// with NLopt, from the geometric settings (true eye and lens) and a few
// deterministic offsets of them, within |E|, |L| < bound and EZ > LZ (the
// eye cannot be ahead of the lens). Nelder-Mead (LN_NELDERMEAD) is the
// thesis's fminsearch; Subplex (LN_SBPLX) is offered as a cross-check.

#include <string>

#include "optimise/subject_objective.h"
#include "projection/sweet_spot.h"

namespace dome {

enum class SubjectMethod { kNelderMead, kSubplex };

struct SubjectOptions {
  SubjectMethod method = SubjectMethod::kNelderMead;  // NLopt LN_NELDERMEAD (thesis: fminsearch)
  double bound = 0.95;                                // |E| and |L| stay below this (dome radii)
  int starts = 4;              // geometric settings + (starts - 1) fixed offsets of them
  double start_offset = 0.05;  // size of those offsets (dome radii)
  double initial_step = 0.02;  // first simplex size (dome radii)
  double xtol_abs = 1e-9;      // stop when a step moves every setting less than this
  int max_evaluations = 3000;  // per start
  bool polish = true;          // restart the method once from the best start's optimum

  // Throws InputError naming the field: bound in (0, 1), starts >= 1, steps,
  // tolerances and evaluations positive.
  void validate() const;
};

struct SubjectResult {
  SweetSpotSettings settings;   // full precision
  SweetSpotSettings rounded;    // to 2 decimals, as the SPIClops GUI allows
  Evaluation optimum;           // at `settings`
  Evaluation optimum_rounded;   // at `rounded`
  SweetSpotSettings geometric;  // the starting point: true eye and lens
  Evaluation at_geometric;
  int evaluations = 0;      // objective evaluations over all starts
  int best_start = 0;       // which start won (0 = geometric)
  std::string stop_reason;  // NLopt's result for the winning run
};

// Throws InputError if the geometric settings violate the bounds (an eye
// ahead of the lens, or either outside `bound`).
SubjectResult optimise_settings(const SubjectObjective& objective, const SweetSpotSettings& geometric,
                                const SubjectOptions& options = {});

// The offsets added to the geometric settings for start k >= 1 (fixed, so
// every run is the same), before clamping into the feasible set.
SweetSpotSettings start_settings(const SweetSpotSettings& geometric, int k, const SubjectOptions& options);

// Is s inside the search space?
bool feasible(const SweetSpotSettings& s, double bound);

}  // namespace dome
