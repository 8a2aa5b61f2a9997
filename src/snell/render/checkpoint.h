// Checkpoints: a render's film (its exact sums, render/../image/film.h) and how far it
// got, so that a render stopped at any pass resumes into bit for bit the image an
// uninterrupted render makes. A checkpoint names what it belongs to by a hash of the
// scene file's text and of every option that changes the image, and by snell's version;
// resuming anything else is refused.
//
// The file: "SNELLCKP", the format's version, a byte-order marker, snell's version,
// the state below, the film's size and AOVs, the film's sums (native byte order), the
// per-tile progress when the state has one, the integrator's state, and an FNV-1a hash of
// every byte before it, so that a truncated or damaged file is refused, never half read;
// its size is checked against the film it declares before the rest is read. Written to a
// temporary name and renamed when complete.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "snell/image/film.h"
#include "snell/scene/render_options.h"

namespace snell {

// Where a render stands.
struct CheckpointState {
    uint64_t scene_hash = 0;
    uint64_t next_sample = 0;  // the film holds samples [0, next_sample) of every pixel
    uint64_t end_sample = 0;   // the render asked for [0, end_sample)
    uint64_t sampler_samples = 0;  // render.samples when it began (stratified samplers
                                   // lay out their strata by it)
    bool open_ended = false;       // a --time-limit render without --samples: end_sample
                                   // is only the cap
    // Empty, or per tile (integrators/integrator.h's numbering) the end of the samples
    // the film holds of it: a distributed render's rank 0 merges tiles as they come, so
    // its periodic checkpoints may hold more samples of some tiles than of others.
    // next_sample is then the least of them.
    std::vector<uint64_t> tile_next;
    // What the integrator holds beyond the film (Integrator::state: sppm's radii and
    // flux); empty for most.
    std::string integrator_state;
};

struct Checkpoint {
    CheckpointState state;
    Film film;
};

// The hash of what decides the image: the scene's text, the options (all but those
// that cannot change it: threads, accelerator, the sample count, the display
// transform) and the AOVs kept.
uint64_t checkpoint_hash(const std::string& scene_text, const RenderOptions& options,
                         uint32_t aovs);

// Throws ImageError (cannot write) on failure; the old file, if any, is untouched.
void write_checkpoint(const std::string& path, const CheckpointState& state,
                      const Film& film);
// Throws InputError naming the file and what is wrong: unreadable, not a checkpoint,
// another version of snell, another byte order, truncated or damaged.
Checkpoint read_checkpoint(const std::string& path);

}  // namespace snell
