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
        // Voxel centres: index i sits at indexToWorld(i), an affine map (checked above),
        // read off as its images of the origin and the unit steps. The grid's space is
        // index space, its box through the first and last centres.
        openvdb::Vec3d o = grid->indexToWorld(openvdb::Vec3d(0, 0, 0));
        Matrix4 world_from_index = Matrix4::identity();
        for (int c = 0; c < 3; ++c) {
            openvdb::Vec3d step(0, 0, 0);
            step[c] = 1;
            openvdb::Vec3d e = grid->indexToWorld(step) - o;
            for (int r = 0; r < 3; ++r) world_from_index.m[r][c] = e[r];
        }
        for (int r = 0; r < 3; ++r) world_from_index.m[r][3] = o[r];
        std::optional<Transform> xf = Transform::from_matrix(world_from_index);
        if (!xf) return "the grid's transform is singular";
        out->grid_from_world = xf->inverse();
        out->nx = dim[0], out->ny = dim[1], out->nz = dim[2];
        Point3 a(bb.min()[0], bb.min()[1], bb.min()[2]);
        Point3 b(bb.max()[0], bb.max()[1], bb.max()[2]);
        for (int k = 0; k < 3; ++k)
            if (dim[k] == 1) a[k] -= 0.5, b[k] += 0.5;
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
        // Index to the grid's space (a voxel's size, the box's corner), then to the
        // world's; OpenVDB's matrices act on row vectors, the transpose of snell's.
        Matrix4 grid_from_index = Matrix4::identity();
        for (int a = 0; a < 3; ++a) {
            grid_from_index.m[a][a] = voxel[a];
            grid_from_index.m[a][3] = g.box.lo[a];
        }
        Matrix4 w = g.grid_from_world.inverse_matrix() * grid_from_index;
        openvdb::math::Mat4d m;
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) m(c, r) = w.m[r][c];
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
