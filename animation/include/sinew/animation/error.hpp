#pragma once
#include <stdexcept>
#include <string>

namespace sinew {

// Thrown at load or creation time; the message says where and what,
// e.g. "import: models/hero.fbx: bone 'joint3' has no node in the hierarchy".
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace sinew
