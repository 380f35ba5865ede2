// Runs a cleanup when the scope ends, also when it ends by an exception: the one owner on top of
// the plain create/destroy resource structs (so an error path never leaks a Vulkan object).
#pragma once
#include <utility>

namespace canopy {

template <class F>
class ScopeExit {
public:
    explicit ScopeExit(F f) : f_(std::move(f)) {}
    ~ScopeExit() { f_(); }
    ScopeExit(const ScopeExit&) = delete;
    ScopeExit& operator=(const ScopeExit&) = delete;

private:
    F f_;
};

} // namespace canopy
