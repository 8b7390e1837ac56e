#pragma once

// Counts the calls of the global operator new (replaced in counting_allocator.cpp) made on
// the current thread while an AllocationCounter is alive.

#include <cstddef>

namespace engine::test {

class AllocationCounter {
public:
    AllocationCounter();
    ~AllocationCounter();
    AllocationCounter(const AllocationCounter&) = delete;
    AllocationCounter& operator=(const AllocationCounter&) = delete;

    std::size_t count() const;
};

}  // namespace engine::test
