#include "snell/io/vdb_reader.h"

#ifdef SNELL_HAVE_OPENVDB
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
#endif
#include <openvdb/openvdb.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
#endif

#include <algorithm>
#include <cmath>
#include <mutex>

namespace snell {

#ifdef SNELL_HAVE_OPENVDB

bool vdb_supported() { return true; }

std::string read_vdb_density(const std::string& path, const std::string& grid_name,
                             uint64_t max_voxels, DensityGrid* out) {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
    try {
        openvdb::io::File file(path);
        file.open(/*delayLoad=*/false);
        openvdb::GridBase::Ptr base;
        std::string names;
        openvdb::GridPtrVecPtr grids = file.getGrids();
        for (const auto& g : *grids) {
            names += (names.empty() ? "" : ", ") + g->getName() + " (" + g->type() + ")";
            if (!g->isType<openvdb::FloatGrid>()) continue;
            if (!grid_name.empty() ? g->getName() == grid_name
                                   : (!base || g->getName() == "density"))
                base = g;
        }
        file.close();
        if (!base)
            return grid_name.empty()
                       ? "the file has no float grid (its grids: " + names + ")"
                       : "the file has no float grid named '" + grid_name +
                             "' (its grids: " + names + ")";
        auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
        if (!grid->transform().isLinear())
            return "the grid's transform is not linear (frustum grids are not read)";
        openvdb::CoordBBox bb = grid->evalActiveVoxelBoundingBox();
        if (bb.empty()) return "the grid has no active voxels";
        openvdb::Coord dim = bb.dim();
        for (int a = 0; a < 3; ++a)
            if (dim[a] < 1 || dim[a] > 4096)
                return "the grid's active voxels span " + std::to_string(dim[a]) +
                       " voxels along an axis (snell reads up to 4096)";
        uint64_t count = uint64_t(dim[0]) * dim[1] * dim[2];
        if (count > max_voxels)
            return "the grid's " + std::to_string(count) +
                   " voxels are more than the memory limit allows";
        // Voxel centres: index i sits at indexToWorld(i). The world box through the first
        // and last centres (axis-aligned grids; a rotated grid's box bounds it).
        openvdb::Vec3d lo = grid->indexToWorld(bb.min().asVec3d());
        openvdb::Vec3d hi = grid->indexToWorld(bb.max().asVec3d());
        openvdb::Vec3d voxel = grid->voxelSize();
        out->nx = dim[0], out->ny = dim[1], out->nz = dim[2];
        Point3 a(std::min(lo[0], hi[0]), std::min(lo[1], hi[1]), std::min(lo[2], hi[2]));
        Point3 b(std::max(lo[0], hi[0]), std::max(lo[1], hi[1]), std::max(lo[2], hi[2]));
        for (int k = 0; k < 3; ++k)
            if (dim[k] == 1) a[k] -= voxel[k] / 2, b[k] += voxel[k] / 2;
        out->box = Bounds3(a, b);
        out->values.clear();
        out->values.reserve(count);
        auto acc = grid->getConstAccessor();
        for (int z = bb.min()[2]; z <= bb.max()[2]; ++z)
            for (int y = bb.min()[1]; y <= bb.max()[1]; ++y)
                for (int x = bb.min()[0]; x <= bb.max()[0]; ++x) {
                    float v = acc.getValue(openvdb::Coord(x, y, z));
                    if (!(v >= 0) || !std::isfinite(v)) v = 0;  // negative: no medium
                    out->values.push_back(v);
                }
        out->max_value = *std::max_element(out->values.begin(), out->values.end());
        return "";
    } catch (const std::exception& e) {
        return std::string("cannot read it as OpenVDB: ") + e.what();
    }
}

std::string write_vdb_density(const std::string& path, const std::string& name,
                              const DensityGrid& g) {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
    try {
        auto grid = openvdb::FloatGrid::create(0.0f);
        grid->setName(name);
        const int n[3] = {g.nx, g.ny, g.nz};
        double voxel[3];
        for (int a = 0; a < 3; ++a)
            voxel[a] = n[a] > 1 ? (g.box.hi[a] - g.box.lo[a]) / (n[a] - 1) : 1;
        openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
        m.preScale(openvdb::Vec3d(voxel[0], voxel[1], voxel[2]));
        m.postTranslate(openvdb::Vec3d(g.box.lo.x, g.box.lo.y, g.box.lo.z));
        grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
        auto acc = grid->getAccessor();
        for (int z = 0; z < g.nz; ++z)
            for (int y = 0; y < g.ny; ++y)
                for (int x = 0; x < g.nx; ++x) {
                    float v = g.values[(size_t(z) * g.ny + y) * g.nx + x];
                    if (v != 0) acc.setValue(openvdb::Coord(x, y, z), v);
                }
        openvdb::io::File file(path);
        openvdb::GridPtrVec grids{grid};
        file.write(grids);
        file.close();
        return "";
    } catch (const std::exception& e) {
        return e.what();
    }
}

#else

bool vdb_supported() { return false; }

std::string write_vdb_density(const std::string&, const std::string&,
                              const DensityGrid&) {
    return "this snell was built without OpenVDB";
}

std::string read_vdb_density(const std::string&, const std::string&, uint64_t,
                             DensityGrid*) {
    return "this snell was built without OpenVDB (install libopenvdb-dev and rebuild)";
}

#endif

}  // namespace snell
