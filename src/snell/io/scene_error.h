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
        : InputError(format(file, line, column, message)),
          file_(file),
          line_(line),
          column_(column),
          message_(message) {}

    static std::string format(const std::string& file, int line, int column,
                              const std::string& message);

    // The parts of what(), for a front end that moves the place to its own file.
    const std::string& file() const { return file_; }
    int line() const { return line_; }
    int column() const { return column_; }
    const std::string& message() const { return message_; }

  private:
    std::string file_;
    int line_, column_;
    std::string message_;
};

}  // namespace snell
