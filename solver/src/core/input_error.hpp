// Errors in user input (scene files, geometry): the message names the file, the item and the value.
#pragma once

#include <stdexcept>
#include <string>

namespace sluice {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sluice
