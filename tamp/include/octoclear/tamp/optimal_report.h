#pragma once
/// The certificate summary of `--method optimal` (optimal.h): the bounds on the minimum number
/// of objects to move before the target can be grasped, as plan.json's "optimum" block writes it.
#include <string>

namespace octoclear::tamp {

/// Bounds on the optimum of one scene, relative to the motion level's answers and the
/// discretisation (docs/optimal.md). upper_bound < 0: no plan was found.
struct OptimumReport {
  int lower_bound = 0;         ///< no plan in the model moves fewer objects (proof: the exhausted search)
  int upper_bound = -1;        ///< objects the certificate plan moves (-1: no certificate plan)
  bool proven = false;         ///< lower == upper and the certificate plan passed the validator
  int closure_objects = 0;     ///< objects whose alternatives were asked (the blocking closure)
  int alternatives = 0;        ///< (object, base, grasp) alternatives probed
  long motion_calls = 0;       ///< motion-level calls of the whole run (graph + certificate)
  long search_nodes = 0;       ///< nodes of the exact search
  int certificate_attempts = 0;  ///< optimal sets the certificate plan was tried for
  std::string why_not_proven;  ///< empty when proven
};

}  // namespace octoclear::tamp
