#include "snell/accel/aggregate.h"

#include "snell/accel/bvh.h"
#include "snell/accel/exhaustive.h"

namespace snell {

std::span<const char* const> aggregate_names() {
    static constexpr const char* kNames[] = {"none", "bvh"};
    return kNames;
}

std::unique_ptr<Aggregate> make_aggregate(const std::string& name,
                                          const std::vector<const Shape*>& shapes) {
    if (name == "none") return std::make_unique<Exhaustive>(shapes);
    if (name == "bvh") return std::make_unique<Bvh>(shapes);
    return nullptr;
}

}  // namespace snell
