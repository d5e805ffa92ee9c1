// The k-DOP pass for double points (kdop_entry-inl.h), compiled once per target.
// float and double are two files so that they compile in parallel.
#define BVKIT_KDOP_T double
#define BVKIT_KDOP_IMPL KdopRaw_f64
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/kdop_kernels_f64.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "kernels/kdop_entry-inl.h"
