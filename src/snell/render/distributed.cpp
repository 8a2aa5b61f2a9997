#include "snell/render/distributed.h"

#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <iostream>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "snell/scene/input_error.h"

namespace snell::distributed {
namespace {

enum Tag : int { kRequest = 1, kResult = 2, kWork = 3, kSplats = 4 };

bool g_started = false;
int g_rank = 0, g_size = 1;

bool launched_by_mpi() {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
        if (std::getenv(v)) return true;
    return false;
}

// Rank 0's side: hands tiles to the other ranks and adds what they send back to
// `remote`, until every rank has been told there are no more and every tile handed out
// has come back.
// `report` is called about five times a second with the tiles finished so far.
// `failed`: rank 0's own render thread failed, so the job ends now.
void serve(std::atomic<int>& next, int total, Film& remote, std::atomic<int>& finished,
           const std::function<void(int)>& report, const std::atomic<bool>& failed) {
    int finished_ranks = 0, outstanding = 0;
    std::vector<unsigned char> buf;
    auto last = std::chrono::steady_clock::now();
    while (finished_ranks < g_size - 1 || outstanding > 0) {
        if (failed.load()) return;
        if (report &&
            std::chrono::steady_clock::now() - last > std::chrono::milliseconds(200)) {
            report(finished.load());
            last = std::chrono::steady_clock::now();
        }
        MPI_Status st;
        int flag = 0;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (!flag) {
            std::this_thread::sleep_for(std::chrono::microseconds(200));
            continue;
        }
        if (st.MPI_TAG == kRequest) {
            MPI_Recv(nullptr, 0, MPI_BYTE, st.MPI_SOURCE, kRequest, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE);
            int t = next.fetch_add(1);
            if (t >= total) {
                t = -1;
                ++finished_ranks;
            } else {
                ++outstanding;
            }
            MPI_Send(&t, 1, MPI_INT, st.MPI_SOURCE, kWork, MPI_COMM_WORLD);
        } else if (st.MPI_TAG == kResult) {
            int n = 0;
            MPI_Get_count(&st, MPI_BYTE, &n);
            buf.resize(size_t(n));
            MPI_Recv(buf.data(), n, MPI_BYTE, st.MPI_SOURCE, kResult, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE);
            int t = -1;
            if (n >= int(sizeof t)) std::memcpy(&t, buf.data(), sizeof t);
            bool fits = t >= 0 && t < total;
            if (fits) {
                TileRect r = tile_rect(t, remote.width(), remote.height());
                fits = remote.add_packed(r.x0, r.y0, r.x1, r.y1, buf.data() + sizeof t,
                                         buf.size() - sizeof t);
            }
            if (!fits) {
                std::cerr << "snell: error: rank " << st.MPI_SOURCE
                          << " sent a tile that does not fit the image\n";
                MPI_Abort(MPI_COMM_WORLD, 1);
            }
            --outstanding;
            ++finished;
        } else {
            std::cerr << "snell: error: an unexpected message (tag " << st.MPI_TAG
                      << ") from rank " << st.MPI_SOURCE << "\n";
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
    }
}

}  // namespace

Session::Session(int* argc, char*** argv) {
    if (!launched_by_mpi()) return;
    int provided = 0;
    MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided);
    g_started = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &g_size);
    if (provided < MPI_THREAD_SERIALIZED && g_size > 1) {
        if (g_rank == 0)
            std::cerr << "snell: error: this MPI cannot be called from several threads "
                         "in turn (MPI_THREAD_SERIALIZED)\n";
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
}

Session::~Session() {
    if (g_started) MPI_Finalize();
}

bool active() { return g_started && g_size > 1; }
int rank() { return g_rank; }
int size() { return g_size; }

std::string broadcast(const std::string& text) {
    if (!active()) return text;
    unsigned long long n = text.size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    std::string out = g_rank == 0 ? text : std::string(n, '\0');
    for (unsigned long long at = 0; at < n;) {  // in pieces MPI's int counts can hold
        int piece = int(std::min<unsigned long long>(n - at, 1 << 30));
        MPI_Bcast(out.data() + at, piece, MPI_CHAR, 0, MPI_COMM_WORLD);
        at += unsigned(piece);
    }
    return out;
}

void abort_job(int status) {
    std::cerr.flush();
    MPI_Abort(MPI_COMM_WORLD, status);
    std::_Exit(status);  // MPI_Abort does not return; in case it does
}

Film render(const Scene& scene, const RenderRequest& request, RenderStats* stats) {
    const RenderOptions& o = scene.options;
    const int total = tile_count(o.width, o.height);
    auto start = std::chrono::steady_clock::now();
    RenderRequest req = request;
    req.progress = {};  // each rank's own share would mislead: rank 0 reports the job's
    RenderStats mine;
    Film film;
    try {
        if (g_rank == 0) {
            std::atomic<int> next{0};
            TileQueue local;
            local.next = [&] {
                int t = next.fetch_add(1);
                return t < total ? t : -1;
            };
            std::atomic<int> finished{0};
            local.finished = [&](int, const Film&) { ++finished; };
            req.tiles = &local;
            Film remote(o.width, o.height, req.aovs);
            std::function<void(int)> report;
            if (request.progress) {
                const uint64_t first = req.first_sample, end = req.end_sample
                                                                   ? req.end_sample
                                                                   : uint64_t(o.samples);
                report = [&, first, end](int tiles) {
                    Progress p;
                    p.elapsed = std::chrono::duration<double>(
                                    std::chrono::steady_clock::now() - start)
                                    .count();
                    p.fraction = double(tiles) / total;
                    double pixels = double(o.width) * o.height * p.fraction;
                    p.samples_per_second =
                        p.elapsed > 0 ? pixels * double(end - first) / p.elapsed : 0;
                    p.samples_per_pixel = end;
                    request.progress(p);
                };
            }
            std::exception_ptr error;
            std::atomic<bool> failed{false};
            std::thread renderer([&] {
                try {
                    film = render_film(scene, req, &mine);
                } catch (...) {
                    error = std::current_exception();
                    failed = true;
                }
            });
            try {
                serve(next, total, remote, finished, report, failed);
            } catch (...) {
                // The render thread cannot be joined in time: end the job from here.
                std::cerr << "snell: error: rank 0 failed while serving tiles\n";
                abort_job(1);
            }
            renderer.join();
            if (error) std::rethrow_exception(error);
            film.merge(remote);
            // Light paths (bdpt) splat anywhere: every other rank's splats come last.
            if (film.has_splats()) {
                std::vector<unsigned char> splats;
                for (int r = 1; r < g_size; ++r) {
                    MPI_Status st;
                    MPI_Probe(r, kSplats, MPI_COMM_WORLD, &st);
                    int n = 0;
                    MPI_Get_count(&st, MPI_BYTE, &n);
                    splats.resize(size_t(n));
                    MPI_Recv(splats.data(), n, MPI_BYTE, r, kSplats, MPI_COMM_WORLD,
                             MPI_STATUS_IGNORE);
                    if (!film.add_packed_splats(splats.data(), splats.size())) {
                        std::cerr << "snell: error: rank " << r
                                  << " sent splats that do not fit the image\n";
                        MPI_Abort(MPI_COMM_WORLD, 1);
                    }
                }
            }
            if (report) report(total);
        } else {
            std::mutex mpi;        // SERIALIZED: one thread in MPI at a time
            bool no_more = false;  // rank 0 said so: the other threads must not ask again
            TileQueue queue;
            queue.next = [&] {
                std::lock_guard lock(mpi);
                if (no_more) return -1;
                int t = -1;
                MPI_Send(nullptr, 0, MPI_BYTE, 0, kRequest, MPI_COMM_WORLD);
                MPI_Recv(&t, 1, MPI_INT, 0, kWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
                no_more = t < 0;
                return t;
            };
            queue.finished = [&](int t, const Film& f) {
                TileRect r = tile_rect(t, f.width(), f.height());
                std::vector<unsigned char> sums = f.pack(r.x0, r.y0, r.x1, r.y1);
                std::vector<unsigned char> msg(sizeof t + sums.size());
                std::memcpy(msg.data(), &t, sizeof t);
                std::memcpy(msg.data() + sizeof t, sums.data(), sums.size());
                std::lock_guard lock(mpi);
                MPI_Send(msg.data(), int(msg.size()), MPI_BYTE, 0, kResult,
                         MPI_COMM_WORLD);
            };
            req.tiles = &queue;
            // Its tiles went to rank 0 as they finished; its splats go now, at once.
            Film own = render_film(scene, req, &mine);
            if (own.has_splats()) {
                std::vector<unsigned char> splats = own.pack_splats();
                if (splats.size() > size_t(std::numeric_limits<int>::max()))
                    throw InputError(
                        "the image is too large to send its splats in one "
                        "message");
                MPI_Send(splats.data(), int(splats.size()), MPI_BYTE, 0, kSplats,
                         MPI_COMM_WORLD);
            }
        }
    } catch (const std::exception& e) {
        // The other ranks would wait for this one for ever: end the job.
        std::cerr << (std::string(e.what()).rfind("snell: ", 0) == 0 ? ""
                                                                     : "snell: error: ")
                  << e.what() << " (rank " << g_rank << ")\n";
        MPI_Abort(MPI_COMM_WORLD, 2);
    }
    // The job's statistics, summed on rank 0.
    unsigned long long local[6] = {mine.rays.primary,    mine.rays.reflection,
                                   mine.rays.refraction, mine.rays.shadow,
                                   mine.nonfinite,       mine.clamped},
                       sum[6] = {};
    MPI_Reduce(local, sum, 6, MPI_UNSIGNED_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
    if (stats && g_rank == 0) {
        *stats = mine;
        stats->rays.primary = sum[0], stats->rays.reflection = sum[1];
        stats->rays.refraction = sum[2], stats->rays.shadow = sum[3];
        stats->nonfinite = sum[4], stats->clamped = sum[5];
        stats->render_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                .count();
    }
    return film;
}

}  // namespace snell::distributed
