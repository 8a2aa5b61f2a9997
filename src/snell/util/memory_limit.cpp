#include "snell/util/memory_limit.h"

#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace snell {
namespace {

std::atomic<uint64_t> g_limit{0};  // 0: not set, the default applies

}  // namespace

uint64_t default_memory_limit() {
    long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || size <= 0) return uint64_t(8) << 30;
    return uint64_t(pages) * uint64_t(size) / 2;
}

uint64_t memory_limit() {
    uint64_t l = g_limit.load(std::memory_order_relaxed);
    return l ? l : default_memory_limit();
}

void set_memory_limit(uint64_t bytes) { g_limit.store(bytes, std::memory_order_relaxed); }

std::optional<uint64_t> parse_memory_size(const std::string& text) {
    size_t i = 0;
    while (i < text.size() &&
           (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.'))
        ++i;
    if (i == 0) return std::nullopt;
    double value;
    try {
        size_t used = 0;
        value = std::stod(text.substr(0, i), &used);
        if (used != i) return std::nullopt;
    } catch (...) {
        return std::nullopt;
    }
    std::string unit;
    for (size_t k = i; k < text.size(); ++k)
        if (!std::isspace(static_cast<unsigned char>(text[k])))
            unit += static_cast<char>(std::toupper(static_cast<unsigned char>(text[k])));
    double scale;
    if (unit.empty() || unit == "B")
        scale = 1;
    else if (unit == "K" || unit == "KB" || unit == "KIB")
        scale = 1024.0;
    else if (unit == "M" || unit == "MB" || unit == "MIB")
        scale = 1024.0 * 1024;
    else if (unit == "G" || unit == "GB" || unit == "GIB")
        scale = 1024.0 * 1024 * 1024;
    else if (unit == "T" || unit == "TB" || unit == "TIB")
        scale = 1024.0 * 1024 * 1024 * 1024;
    else
        return std::nullopt;
    double bytes = value * scale;
    if (!(bytes >= 1) || bytes > 1.8e19) return std::nullopt;
    return static_cast<uint64_t>(bytes);
}

std::string format_bytes(uint64_t bytes) {
    char buf[64];
    const double b = static_cast<double>(bytes);
    if (bytes >= (uint64_t(1) << 30))
        std::snprintf(buf, sizeof buf, "%.3g GiB", b / (1 << 30));
    else if (bytes >= (uint64_t(1) << 20))
        std::snprintf(buf, sizeof buf, "%.3g MiB", b / (1 << 20));
    else if (bytes >= 1024)
        std::snprintf(buf, sizeof buf, "%.3g KiB", b / 1024);
    else
        std::snprintf(buf, sizeof buf, "%llu bytes",
                      static_cast<unsigned long long>(bytes));
    return buf;
}

std::string over_memory_limit(uint64_t bytes, const std::string& what) {
    uint64_t limit = memory_limit();
    if (bytes <= limit) return {};
    return what + " needs " + format_bytes(bytes) + ", more than the memory limit of " +
           format_bytes(limit) + " (--memory-limit)";
}

void check_memory(uint64_t bytes, const std::string& what) {
    std::string m = over_memory_limit(bytes, what);
    if (!m.empty()) throw InputError("snell: error: " + m);
}

}  // namespace snell
