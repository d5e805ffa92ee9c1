// Happens-before edges of a oneTBB parallel loop, told to ThreadSanitizer.
//
// Debian's oneTBB is not built with -fsanitize=thread, so TSan cannot see the
// synchronisation inside it: that the caller's writes precede the workers'
// reads (the fork) and that the workers' writes precede the caller's reads
// after the loop returns (the join). Without these annotations every result
// handed across a parallel loop would be reported as a race. They compile to
// nothing outside TSan builds.
#pragma once

#if defined(__SANITIZE_THREAD__)
#include <sanitizer/tsan_interface.h>
#endif

namespace bvkit::internal {

class TsanHandoff {
 public:
  void BeforeFork() { Release(&fork_); }  ///< caller, before starting the loop
  void TaskBegin() { Acquire(&fork_); }   ///< each task, before touching shared data
  void TaskEnd() { Release(&join_); }     ///< each task, after its last write
  void AfterJoin() { Acquire(&join_); }   ///< caller, after the loop returned

 private:
#if defined(__SANITIZE_THREAD__)
  static void Release(char* sync) { __tsan_release(sync); }
  static void Acquire(char* sync) { __tsan_acquire(sync); }
#else
  static void Release(char*) {}
  static void Acquire(char*) {}
#endif
  char fork_ = 0, join_ = 0;
};

}  // namespace bvkit::internal
