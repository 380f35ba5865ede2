// One error type for everything a user can get wrong: the message is a single line that names
// the file, option or object at fault. tools/ catches it, prints it and exits 1.
#pragma once
#include <stdexcept>
#include <string>

namespace canopy {

struct Error : std::runtime_error {
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

} // namespace canopy
