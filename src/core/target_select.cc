#include "core/target_select.h"

#include "bvkit/errors.h"
#include "kernels/kdop_kernels.h"

namespace bvkit::internal {

std::vector<std::string> AvailableTargetNames() {
  std::vector<std::string> names = {"scalar"};
  for (int64_t t : kernels::SupportedTargets()) names.push_back(kernels::TargetName(t));
  return names;
}

ResolvedTarget ResolveTarget(const std::string& name) {
  static const std::vector<int64_t> simd = kernels::SupportedTargets();
  if (name == "scalar") return ResolvedTarget{};
  if (name.empty()) return simd.empty() ? ResolvedTarget{} : ResolvedTarget{false, simd.back()};
  for (int64_t t : simd) {
    if (name == kernels::TargetName(t)) return ResolvedTarget{false, t};
  }
  std::string valid;
  for (const auto& n : AvailableTargetNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError("unknown or unsupported target '" + name + "'; available here: " + valid);
}

}  // namespace bvkit::internal
