// Runs a cleanup when the scope ends, also when it ends by an exception: the one owner on top of
// the plain create/destroy resource structs (so an error path never leaks a Vulkan object).
#pragma once
#include <exception>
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

/// Runs a cleanup only when the scope ends by an exception: a create function releases what it
/// made so far before its error leaves it (and on success hands everything to its caller).
template <class F>
class OnFailure {
public:
    explicit OnFailure(F f) : f_(std::move(f)), exceptions_(std::uncaught_exceptions()) {}
    ~OnFailure() {
        if (std::uncaught_exceptions() > exceptions_) f_();
    }
    OnFailure(const OnFailure&) = delete;
    OnFailure& operator=(const OnFailure&) = delete;

private:
    F f_;
    int exceptions_;
};

} // namespace canopy
