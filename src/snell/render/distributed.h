// One image rendered by the processes of an MPI job (`mpirun -np N snell render ...`),
// each with its threads. Every process loads the scene (or receives its text from rank
// 0); rank 0 hands out tiles one at a time, in scanline order, to whichever process
// asks (itself included, from a thread of its own), so a slow process or an expensive
// region only takes fewer tiles; each tile's sums come back to rank 0 and are added to
// its film. A tile is rendered once, whole, into zeroed sums, and the film's sums are
// exact, so the result is bit for bit the single-process film for any number of
// processes and any schedule.
//
// Built when CMake finds MPI (Debian's Open MPI: libopenmpi-dev); without it
// `active()` is always false and nothing here is called.
#pragma once

#include <string>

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

// Called by every rank with the same prepared scene and request: rank 0 gets the whole
// film (and the job's statistics summed), the others an empty film.
Film render(const Scene& scene, const RenderRequest& request, RenderStats* stats);

// Ends every process of the job with `status` (MPI_Abort): for a rank that failed
// while the others wait for it.
[[noreturn]] void abort_job(int status);

}  // namespace snell::distributed
