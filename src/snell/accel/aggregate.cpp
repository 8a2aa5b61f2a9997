#include "snell/accel/aggregate.h"

#include "snell/accel/bvh.h"
#include "snell/accel/exhaustive.h"
#include "snell/accel/grid.h"
#include "snell/accel/octree.h"

namespace snell {

std::span<const char* const> aggregate_names() {
    static constexpr const char* kNames[] = {"none", "bvh", "grid", "octree"};
    return kNames;
}

std::unique_ptr<Aggregate> make_aggregate(const std::string& name,
                                          const std::vector<const Shape*>& shapes) {
    if (name == "none") return std::make_unique<Exhaustive>(shapes);
    if (name == "bvh") return std::make_unique<Bvh>(shapes);
    if (name == "grid") return std::make_unique<Grid>(shapes);
    if (name == "octree") return std::make_unique<Octree>(shapes);
    return nullptr;
}

}  // namespace snell
