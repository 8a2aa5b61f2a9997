// A mistake in what the user gave (a scene, an option), found by the core library. The
// message is complete, `file:line:column: error: ...` where a place is known; the
// command line prints it and exits with status 2. The loader's SceneError is one.
#pragma once

#include <stdexcept>
#include <string>

namespace snell {

class InputError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

}  // namespace snell
