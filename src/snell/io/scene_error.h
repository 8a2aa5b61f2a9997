// A user mistake in a scene or mesh file, with the place it was found. The command line
// prints `what()` (already `file:line:column: error: ...`) and exits with status 2.
#pragma once

#include <stdexcept>
#include <string>

namespace snell {

class SceneError : public std::runtime_error {
  public:
    // line and column are 1-based; 0 leaves them out.
    SceneError(const std::string& file, int line, int column, const std::string& message)
        : std::runtime_error(format(file, line, column, message)) {}

    static std::string format(const std::string& file, int line, int column,
                              const std::string& message);
};

}  // namespace snell
