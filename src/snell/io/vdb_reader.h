// OpenVDB density grids (Debian's libopenvdb-dev), for `media: {type: grid, file:
// smoke.vdb}`: the named float grid (or the one called "density", or the file's first
// float grid), its active voxels' bounding box sampled voxel by voxel into snell's
// DensityGrid, placed by the grid's transform. Built when CMake finds OpenVDB.
#pragma once

#include <string>

#include "snell/media/medium.h"

namespace snell {

// Whether this build reads VDB files.
bool vdb_supported();

// Fills *grid from the VDB file at `path`; "" on success, else why not. At most
// `max_voxels` voxels are read (the memory limit's share).
std::string read_vdb_density(const std::string& path, const std::string& grid_name,
                             uint64_t max_voxels, DensityGrid* grid);

// Writes `grid` as a float grid named `name`: point (i, j, k) of the DensityGrid at
// index (i, j, k), the index-to-world map from the grid's box and grid_from_world (for
// tests and tools; zero-density points stay inactive; a kVoxels grid is written as if
// its points were corners). "" on success, else why not.
std::string write_vdb_density(const std::string& path, const std::string& name,
                              const DensityGrid& grid);

}  // namespace snell
