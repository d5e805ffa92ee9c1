// The compute targets compiled in and supported here.
#include "bvkit/targets.h"

#include "core/target_select.h"

namespace bvkit {

std::vector<std::string> AvailableTargets() { return internal::AvailableTargetNames(); }

std::string BestTarget() { return AvailableTargets().back(); }

}  // namespace bvkit
