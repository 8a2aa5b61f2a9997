// Mitsuba's grid volume files (.vol, Mitsuba 0.6 and 3's `gridvolume`), for
// `media: {type: grid, file: smoke.vol}`: "VOL", version 3, float32 encoding, the
// resolution, the channel count, a bounding box, then the values (x fastest, then y,
// then z, the channels of a voxel together), all little-endian. Mitsuba 3 reads the
// values at the voxels' centres (a DensityGrid with Layout::kVoxels), as the reader
// lays them; Mitsuba 0.6 read the same files at points spanning the box (kCorners).
#pragma once

#include <cstdint>
#include <string>

#include "snell/media/medium.h"

namespace snell {

// Fills *grid (its values, resolution, kVoxels layout, and box: the file's) from the
// one-channel .vol file at `path`; "" on success, else why not. At most `max_voxels`
// voxels are read (the memory limit's share); values must be finite and not negative.
std::string read_mitsuba_vol(const std::string& path, uint64_t max_voxels,
                             DensityGrid* grid);

// Writes grid's values as a one-channel .vol file with grid's box (for tests and tools);
// "" on success, else why not.
std::string write_mitsuba_vol(const std::string& path, const DensityGrid& grid);

}  // namespace snell
