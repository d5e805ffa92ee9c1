// The k-DOP pass for float points (kdop_entry-inl.h), compiled once per target.
// float and double are two files so that they compile in parallel.
#define BVKIT_KDOP_T float
#define BVKIT_KDOP_IMPL KdopRaw_f32
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels/kdop_kernels_f32.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "kernels/kdop_entry-inl.h"
