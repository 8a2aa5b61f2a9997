// One image rendered by the processes of an MPI job (`mpirun -np N snell render ...`),
// each with its threads. Every process loads the scene (or receives its text from rank
// 0); rank 0 hands out work one item at a time (a tile, or in passes a sample range of
// a tile) to whichever process asks (itself included, from a thread of its own), so a
// slow process or an expensive region only takes fewer items; each item's sums come
// back to rank 0 and are added to its film, which it checkpoints when asked. Items are
// rendered into zeroed sums and the film's sums are exact, so the result is bit for
// bit the single-process film for any number of processes and any schedule.
//
// Built when CMake finds MPI (Debian's Open MPI: libopenmpi-dev); without it
// `active()` is always false and nothing here is called.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "snell/camera/camera.h"
#include "snell/render/renderer.h"

namespace snell::distributed {

// Starts MPI when this process is one of several an MPI launcher started (mpirun,
// srun), and finalizes it on destruction; otherwise does nothing.
class Session {
  public:
    Session(int* argc, char*** argv);
    ~Session();
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;
};

// Whether this process is one of several in an MPI job; its rank and the job's size.
bool active();
int rank();
int size();

// Rank 0's `text` on every rank.
std::string broadcast(const std::string& text);

// Called by every rank with the same prepared scene: rank 0 gets the whole film (and
// the job's statistics summed), the others an empty film. Only rank 0's request counts
// beyond its AOVs: its samples, time limit, stop flag, checkpoints (on_pass, with the
// per-tile progress when tiles differ) and film to resume.
Film render(const Scene& scene, const RenderRequest& request, RenderStats* stats);

// An animation's frames, one frame through each camera (the scene as it stands
// otherwise: its motion is by time), rendered by every rank from one queue of whole
// tiles, frame after frame, so that no rank waits at the end of a frame for its last
// tiles. Rank 0 calls on_frame(k, film, stats) from its main thread as frame k
// completes (frames complete nearly in order; at most two are in flight), and gets the
// job's statistics summed. Only for the integrators renders_frames_together() names:
// their paths use no camera but the one they start from.
using FrameFn =
    std::function<void(int frame, const Film& film, const RenderStats& stats)>;
bool renders_frames_together(const std::string& integrator);
void render_frames(const Scene& scene, const std::vector<Camera>& cameras,
                   const RenderRequest& request, const FrameFn& on_frame,
                   RenderStats* stats);

// Ends every process of the job with `status` (MPI_Abort): for a rank that failed
// while the others wait for it.
[[noreturn]] void abort_job(int status);

}  // namespace snell::distributed
