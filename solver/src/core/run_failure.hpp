// A failure during a run (PPE divergence, NaN, a particle leaving the domain): the run stops,
// keeping what it has written (exit status 3; InputError, the user's, is 2).
#pragma once

#include <stdexcept>

namespace sluice {

class RunFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sluice
