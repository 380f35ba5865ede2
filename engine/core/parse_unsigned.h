// A whole string read as an unsigned decimal number (generated scene names such as soup:N,
// measurement knobs in the environment): strtoull's reading, the whole text consumed, at most max.
#pragma once
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>

namespace canopy {

inline std::optional<uint64_t> parseUnsigned(const std::string& text, uint64_t max) {
    char* end = nullptr;
    unsigned long long n = std::strtoull(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || n > max) return std::nullopt;
    return uint64_t(n);
}

} // namespace canopy
