// Files of numbers as pbrt-v4 writes them (its ReadFloatFile: spectra, lens
// prescriptions): numbers separated by white space, `#` to the end of a line a comment.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace snell {

// Appends the file's numbers to *numbers, at most max_count of them. "" on success, else
// why not, with *line the line it is about (0: the file as a whole).
std::string read_float_file(const std::string& path, size_t max_count,
                            std::vector<double>* numbers, int* line);

}  // namespace snell
