#include "snell/io/scene_error.h"

#include <sstream>

namespace snell {

std::string SceneError::format(const std::string& file, int line, int column,
                               const std::string& message) {
    std::ostringstream s;
    s << file;
    if (line > 0) s << ':' << line;
    if (line > 0 && column > 0) s << ':' << column;
    s << ": error: " << message;
    return s.str();
}

}  // namespace snell
