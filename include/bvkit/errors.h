// The one exception type of bvkit: bad input, with a message that says what.
#pragma once

#include <stdexcept>
#include <string>

namespace bvkit {

class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& what) : std::invalid_argument(what) {}
};

}  // namespace bvkit
