#include "snell/util/float_file.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace snell {

std::string read_float_file(const std::string& path, size_t max_count,
                            std::vector<double>* numbers, int* line_no) {
    *line_no = 0;
    std::ifstream in(path);
    if (!in) return "cannot read it";
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        if (size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
        std::istringstream words(line);
        std::string w;
        while (words >> w) {
            char* end = nullptr;
            double v = std::strtod(w.c_str(), &end);
            if (end == w.c_str() || *end || !std::isfinite(v)) {
                *line_no = n;
                return "expected a number, found '" + w + "'";
            }
            if (numbers->size() >= max_count) {
                *line_no = n;
                return "more than " + std::to_string(max_count) + " numbers";
            }
            numbers->push_back(v);
        }
    }
    return "";
}

}  // namespace snell
