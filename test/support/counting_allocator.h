#pragma once

namespace seactl::test {

/// Counts the heap allocations that the current thread makes while an instance lives. The
/// counting global operator new is in counting_allocator.cpp: link that file into the test
/// binary (it replaces operator new for the whole binary, so such a test has a binary of its own).
class CountAllocations {
 public:
  CountAllocations();
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
  long count() const;
};

}  // namespace seactl::test
