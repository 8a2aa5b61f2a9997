// A user mistake in a scene or mesh file, with the place it was found. The command line
// prints `what()` (already `file:line:column: error: ...`) and exits with status 2.
#pragma once

#include <stdexcept>
#include <string>

#include "snell/scene/input_error.h"

namespace snell {

class SceneError : public InputError {
  public:
    // line and column are 1-based; 0 leaves them out.
    SceneError(const std::string& file, int line, int column, const std::string& message)
        : InputError(format(file, line, column, message)) {}

    static std::string format(const std::string& file, int line, int column,
                              const std::string& message);
};

}  // namespace snell
