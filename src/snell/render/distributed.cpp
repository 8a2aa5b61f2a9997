#include "snell/render/distributed.h"

#include <mpi.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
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

// Rank 0's plan: which samples of which tile go out next. A render without passes
// hands out each tile once, whole; a render in passes (a time limit, checkpoints, a
// stop on request) hands out pass after pass of every tile, as render_film's passes
// (1, 2, 4 ... 16 samples), and lets a free thread start a tile's next pass while the
// current one's last tiles are out. No tile is out twice at once, so a tile's pieces
// come back in order and each rank may render a tile's next piece into the same
// pixels; every tile's progress is therefore a whole range [0, n), as a checkpoint
// records it. Once it must stop, it brings every tile to the same end and hands out
// nothing more: the film is then uniform, as a single process's would be.
class Schedule {
  public:
    static constexpr int kWait = -2;  // no item now, but there may be later

    Schedule(std::vector<uint64_t> start, uint64_t last, bool passes)
        : merged_(std::move(start)),
          handed_(merged_),
          busy_(merged_.size(), 0),
          last_(last),
          passes_(passes) {
        uint64_t least = *std::min_element(merged_.begin(), merged_.end());
        goal_ = passes_ ? std::min(last_, least + 1) : last_;
        size_ = 1;
    }

    // The next item; tile -1 when nothing more will come, kWait when something may.
    // `stop`: the render must end after the pass in flight.
    WorkItem next(bool stop) {
        if (stop && !stopping_) {
            stopping_ = true;
            for (uint64_t h : handed_) goal_ = std::max(goal_, h);
        }
        for (;;) {
            if (WorkItem w = find(goal_); w.tile >= 0) return w;
            bool complete = true, all_out = true;
            for (size_t t = 0; t < merged_.size(); ++t) {
                complete = complete && merged_[t] >= goal_;
                all_out = all_out && handed_[t] >= goal_;
            }
            bool more = !stopping_ && goal_ < last_;
            if (complete && more) {
                goal_ = next_goal();
                size_ = std::min<uint64_t>(size_ * 2, 16);
                continue;
            }
            if (!more) return WorkItem{all_out ? -1 : kWait};
            // The pass's last tiles are out: start the next pass of a finished tile.
            if (WorkItem w = find(next_goal()); w.tile >= 0) return w;
            return WorkItem{kWait};
        }
    }

    // `w` came back and is in the film.
    void done(const WorkItem& w) {
        merged_[size_t(w.tile)] = w.end;
        busy_[size_t(w.tile)] = 0;
    }

    const std::vector<uint64_t>& progress() const { return merged_; }
    uint64_t least() const { return *std::min_element(merged_.begin(), merged_.end()); }
    uint64_t goal() const { return goal_; }

  private:
    uint64_t next_goal() const {
        return std::min(last_, goal_ + std::min<uint64_t>(size_ * 2, 16));
    }
    // A free tile short of `goal`, round robin from the last one handed out.
    WorkItem find(uint64_t goal) {
        const size_t n = merged_.size();
        for (size_t k = 0; k < n; ++k) {
            size_t t = (cursor_ + k) % n;
            if (busy_[t] || handed_[t] >= goal) continue;
            cursor_ = (t + 1) % n;
            busy_[t] = 1;
            WorkItem w{int(t), handed_[t], goal};
            handed_[t] = goal;
            return w;
        }
        return WorkItem{};
    }

    std::vector<uint64_t> merged_, handed_;  // per tile: ends of what is in, what is out
    std::vector<char> busy_;
    uint64_t last_, goal_ = 0, size_ = 1;
    size_t cursor_ = 0;
    bool passes_, stopping_ = false;
};

// What rank 0 shares between its serving loop and its own render thread.
struct Rank0 {
    std::mutex mu;
    Schedule schedule;
    Film film;  // every tile's sums as they come back, from every rank
    uint64_t merged_samples = 0;
    std::function<bool()> should_stop;

    WorkItem next() {
        std::lock_guard lock(mu);
        return schedule.next(should_stop());
    }
    // Adds the packed sums of `w`; false if they do not fit the image.
    bool add(const WorkItem& w, const unsigned char* data, size_t size) {
        std::lock_guard lock(mu);
        TileRect r = tile_rect(w.tile, film.width(), film.height());
        if (!film.add_packed(r.x0, r.y0, r.x1, r.y1, data, size)) return false;
        schedule.done(w);
        merged_samples += uint64_t(r.x1 - r.x0) * (r.y1 - r.y0) * (w.end - w.first);
        return true;
    }
};

// A work item on the wire: the tile and its sample range.
struct WireItem {
    int32_t tile;
    int32_t frame;
    uint64_t first, end;
};

// Rank 0's side: answers the other ranks' requests from the schedule and adds what
// they send back, until every rank has been told there is no more and every item
// handed out has come back. `tick` is called about five times a second (progress,
// checkpoints). `failed`: rank 0's own render thread failed, so the job ends now.
using NextFn = std::function<WorkItem()>;
using AddFn = std::function<bool(const WorkItem&, const unsigned char*, size_t)>;
void serve(const NextFn& next, const AddFn& add, int total, int frames,
           const std::function<void()>& tick, const std::atomic<bool>& failed) {
    int finished_ranks = 0, outstanding = 0;
    std::vector<unsigned char> buf;
    auto last = std::chrono::steady_clock::now();
    while (finished_ranks < g_size - 1 || outstanding > 0) {
        if (failed.load()) return;
        if (tick &&
            std::chrono::steady_clock::now() - last > std::chrono::milliseconds(200)) {
            tick();
            last = std::chrono::steady_clock::now();
        }
        // Requests and results only: a rank done with its items sends its splats (bdpt)
        // at once, and they wait for the receive after this loop.
        MPI_Status st;
        int flag = 0;
        MPI_Iprobe(MPI_ANY_SOURCE, kRequest, MPI_COMM_WORLD, &flag, &st);
        if (!flag) MPI_Iprobe(MPI_ANY_SOURCE, kResult, MPI_COMM_WORLD, &flag, &st);
        if (!flag) {
            std::this_thread::sleep_for(std::chrono::microseconds(200));
            continue;
        }
        if (st.MPI_TAG == kRequest) {
            MPI_Recv(nullptr, 0, MPI_BYTE, st.MPI_SOURCE, kRequest, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE);
            WorkItem w = next();
            if (w.tile == -1)
                ++finished_ranks;
            else if (w.tile >= 0)
                ++outstanding;
            WireItem msg{w.tile, w.frame, w.first, w.end};
            MPI_Send(&msg, sizeof msg, MPI_BYTE, st.MPI_SOURCE, kWork, MPI_COMM_WORLD);
        } else {  // kResult
            int n = 0;
            MPI_Get_count(&st, MPI_BYTE, &n);
            buf.resize(size_t(n));
            MPI_Recv(buf.data(), n, MPI_BYTE, st.MPI_SOURCE, kResult, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE);
            WireItem w{-1, 0, 0, 0};
            if (n >= int(sizeof w)) std::memcpy(&w, buf.data(), sizeof w);
            bool fits = w.tile >= 0 && w.tile < total && w.frame >= 0 &&
                        w.frame < frames && w.first < w.end &&
                        add(WorkItem{w.tile, w.first, w.end, nullptr, w.frame},
                            buf.data() + sizeof w, buf.size() - sizeof w);
            if (!fits) {
                std::cerr << "snell: error: rank " << st.MPI_SOURCE
                          << " sent a tile that does not fit the image\n";
                MPI_Abort(MPI_COMM_WORLD, 1);
            }
            --outstanding;
        }
    }
}

// An animation's whole tiles, frame after frame, at most two frames out at once, and,
// as in Schedule, no tile index out twice at once (a rank renders every item into the
// same pixels of one film, whatever its frame).
class FrameSchedule {
  public:
    FrameSchedule(int frames, int tiles, uint64_t end)
        : frames_(frames),
          tiles_(tiles),
          end_(end),
          busy_(size_t(tiles), 0),
          state_(size_t(frames)) {}

    // The next item; tile -1 when every frame's tiles are out, Schedule::kWait when
    // more will come.
    WorkItem next() {
        for (int f = lo_; f < std::min(frames_, lo_ + 2); ++f) {
            Frame& fr = frame(f);
            if (fr.handed == tiles_) continue;
            for (int k = 0; k < tiles_; ++k) {
                int t = (fr.cursor + k) % tiles_;
                if (fr.out[size_t(t)] || busy_[size_t(t)]) continue;
                fr.out[size_t(t)] = 1;
                busy_[size_t(t)] = 1;
                ++fr.handed;
                fr.cursor = (t + 1) % tiles_;
                WorkItem w{t, 0, end_};
                w.frame = f;
                return w;
            }
        }
        for (int f = lo_; f < frames_; ++f)
            if (f >= lo_ + 2 || frame(f).handed < tiles_)
                return WorkItem{Schedule::kWait};
        return WorkItem{};
    }

    // `w` came back; true when it completed its frame.
    bool done(const WorkItem& w) {
        busy_[size_t(w.tile)] = 0;
        Frame& fr = frame(w.frame);
        bool complete = ++fr.merged == tiles_;
        if (complete) fr.out = {};
        while (lo_ < frames_ && state_[size_t(lo_)].merged == tiles_) ++lo_;
        return complete;
    }

  private:
    struct Frame {
        std::vector<char> out;  // per tile: handed out (while the frame is in flight)
        int handed = 0, merged = 0, cursor = 0;
    };
    Frame& frame(int f) {
        Frame& fr = state_[size_t(f)];
        if (fr.out.empty() && fr.merged < tiles_) fr.out.assign(size_t(tiles_), 0);
        return fr;
    }
    int frames_, tiles_;
    uint64_t end_;
    std::vector<char> busy_;
    std::vector<Frame> state_;
    int lo_ = 0;  // the first frame not yet complete
};

// Rank 0's part of a job: its own render thread renders what `next` hands out (waiting
// while the schedule says so) and adds each finished item with `add`, while this thread
// serves the other ranks. Returns rank 0's own film (what is left in it: bdpt's splats),
// or rethrows its render thread's failure.
Film render_and_serve(const Scene& scene, RenderRequest req, const NextFn& next,
                      const AddFn& add, int total, int frames,
                      const std::function<void()>& tick, RenderStats* mine) {
    std::atomic<bool> local_failed{false};
    TileQueue local;
    local.next = [&] {
        for (;;) {
            if (local_failed.load()) return WorkItem{};
            WorkItem w = next();
            if (w.tile != Schedule::kWait) return w;
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
    };
    local.failed = [&] { local_failed = true; };
    local.finished = [&](const WorkItem& w, Film& f) {
        TileRect r = tile_rect(w.tile, f.width(), f.height());
        std::vector<unsigned char> sums = f.take(r.x0, r.y0, r.x1, r.y1);
        add(w, sums.data(), sums.size());
    };
    req.tiles = &local;
    Film film;
    std::exception_ptr error;
    std::atomic<bool> failed{false};
    std::thread renderer([&] {
        try {
            film = render_film(scene, req, mine);
        } catch (...) {
            error = std::current_exception();
            failed = true;
        }
    });
    try {
        serve(next, add, total, frames, tick, failed);
    } catch (...) {
        // The render thread cannot be joined in time: end the job from here.
        std::cerr << "snell: error: rank 0 failed while serving tiles\n";
        abort_job(1);
    }
    renderer.join();
    if (error) std::rethrow_exception(error);
    return film;
}

// A rank other than 0: renders what rank 0 hands out until it says there is no more,
// sending each item's sums back as it finishes, then its splats (bdpt) at once.
// `cameras` (an animation's) give each item its frame's camera.
void work_for_rank0(const Scene& scene, RenderRequest req,
                    const std::vector<Camera>* cameras, RenderStats* mine) {
    std::mutex mpi;        // SERIALIZED: one thread in MPI at a time
    bool no_more = false;  // rank 0 said so: the other threads must not ask again
    TileQueue queue;
    queue.next = [&] {
        for (;;) {
            WireItem w{-1, 0, 0, 0};
            {
                std::lock_guard lock(mpi);
                if (no_more) return WorkItem{};
                MPI_Send(nullptr, 0, MPI_BYTE, 0, kRequest, MPI_COMM_WORLD);
                MPI_Recv(&w, sizeof w, MPI_BYTE, 0, kWork, MPI_COMM_WORLD,
                         MPI_STATUS_IGNORE);
                no_more = w.tile == -1;
            }
            if (w.tile == Schedule::kWait) {
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
                continue;
            }
            WorkItem item{w.tile, w.first, w.end, nullptr, w.frame};
            if (cameras && w.tile >= 0) {
                if (w.frame < 0 || size_t(w.frame) >= cameras->size()) {
                    std::lock_guard lock(mpi);
                    no_more = true;
                    throw InputError("rank 0 handed out a frame this rank does not have");
                }
                item.camera = &(*cameras)[size_t(w.frame)];
            }
            return item;
        }
    };
    queue.finished = [&](const WorkItem& w, Film& f) {
        TileRect r = tile_rect(w.tile, f.width(), f.height());
        std::vector<unsigned char> sums = f.take(r.x0, r.y0, r.x1, r.y1);
        WireItem head{w.tile, w.frame, w.first, w.end};
        std::vector<unsigned char> msg(sizeof head + sums.size());
        std::memcpy(msg.data(), &head, sizeof head);
        std::memcpy(msg.data() + sizeof head, sums.data(), sums.size());
        std::lock_guard lock(mpi);
        MPI_Send(msg.data(), int(msg.size()), MPI_BYTE, 0, kResult, MPI_COMM_WORLD);
    };
    // A failed item: the rank's other threads stop asking, and the job ends (fail_job).
    queue.failed = [&] {
        std::lock_guard lock(mpi);
        no_more = true;
    };
    req.tiles = &queue;
    Film own = render_film(scene, req, mine);
    if (own.has_splats()) {
        std::vector<unsigned char> splats = own.pack_splats();
        if (splats.size() > size_t(std::numeric_limits<int>::max()))
            throw InputError("the image is too large to send its splats in one message");
        MPI_Send(splats.data(), int(splats.size()), MPI_BYTE, 0, kSplats, MPI_COMM_WORLD);
    }
}

// The job's statistics, summed on rank 0 (every rank calls it).
void sum_stats(const Scene& scene, const RenderStats& mine, double seconds,
               RenderStats* stats) {
    unsigned long long local[6] = {mine.rays.primary,    mine.rays.reflection,
                                   mine.rays.refraction, mine.rays.shadow,
                                   mine.nonfinite,       mine.clamped},
                       sum[6] = {};
    MPI_Reduce(local, sum, 6, MPI_UNSIGNED_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
    if (stats && g_rank == 0) {
        *stats = mine;
        stats->build_seconds = scene.build_seconds();
        stats->rays.primary = sum[0], stats->rays.reflection = sum[1];
        stats->rays.refraction = sum[2], stats->rays.shadow = sum[3];
        stats->nonfinite = sum[4], stats->clamped = sum[5];
        stats->render_seconds = seconds;
    }
}

// Ends the job from a rank that failed: the others would wait for it for ever.
[[noreturn]] void fail_job(const std::exception& e) {
    std::cerr << (std::string(e.what()).rfind("snell: ", 0) == 0 ? "" : "snell: error: ")
              << e.what() << " (rank " << g_rank << ")\n";
    MPI_Abort(MPI_COMM_WORLD, 2);
    std::_Exit(2);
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
    auto elapsed = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    };
    // Every rank renders what rank 0 hands out; only rank 0 knows the request's time
    // limit, checkpoints and film to resume.
    RenderRequest req;
    req.aovs = request.aovs;
    RenderStats mine;
    Film film;
    try {
        if (g_rank == 0) {
            const bool timed = request.time_limit > 0;
            const bool passes = timed || request.on_pass || request.stop;
            const uint64_t first = request.first_sample;
            const uint64_t end = request.end_sample
                                     ? request.end_sample
                                     : (timed ? uint64_t(1) << 22 : uint64_t(o.samples));
            if (first > end)
                throw InputError("snell: error: the first sample is past the last");
            if (passes || first != 0) {
                const IntegratorInfo* info = find_integrator(o.integrator);
                if (info && info->available) {
                    std::unique_ptr<Integrator> probe = info->create(scene);
                    if (!probe->splittable())
                        throw InputError("snell: error: " + probe->unsplittable_reason());
                }
                if (o.integrator == "bdpt")
                    throw InputError(
                        "snell: error: a distributed 'bdpt' render takes neither "
                        "--time-limit, --checkpoint nor --resume: each process keeps its "
                        "light paths' splats until the end");
            }
            std::vector<uint64_t> from(size_t(total), first);
            if (request.resume_tiles) {
                if (request.resume_tiles->size() != from.size())
                    throw InputError(
                        "snell: error: the tiles to resume do not match the "
                        "image");
                from = *request.resume_tiles;
                for (uint64_t& n : from) n = std::max(n, first);
            }
            Rank0 r0{{},
                     Schedule(from, end, passes),
                     Film(o.width, o.height, req.aovs),
                     0,
                     {}};
            if (request.resume) {
                if (request.resume->width() != o.width ||
                    request.resume->height() != o.height ||
                    request.resume->aovs() != req.aovs)
                    throw InputError(
                        "snell: error: the film to resume has another size or AOVs");
                r0.film = *request.resume;
            }
            r0.should_stop = [&] {
                return (request.stop && request.stop->load()) ||
                       (timed && elapsed() >= request.time_limit);
            };
            const uint64_t pixels = uint64_t(o.width) * o.height;
            uint64_t ticked = r0.merged_samples;
            auto tick = [&] {
                std::lock_guard lock(r0.mu);
                if (request.progress) {
                    Progress p;
                    p.elapsed = elapsed();
                    p.samples_per_second =
                        p.elapsed > 0 ? double(r0.merged_samples) / p.elapsed : 0;
                    p.samples_per_pixel = r0.schedule.least();
                    p.fraction = timed ? std::min(1.0, p.elapsed / request.time_limit)
                                       : double(r0.merged_samples + pixels * first) /
                                             double(std::max<uint64_t>(1, pixels * end));
                    request.progress(p);
                }
                // Checkpoints: rank 0's film and how far each tile has got.
                if (request.on_pass && r0.merged_samples != ticked) {
                    ticked = r0.merged_samples;
                    const std::vector<uint64_t>& at = r0.schedule.progress();
                    uint64_t least = r0.schedule.least();
                    bool uniform = std::all_of(at.begin(), at.end(),
                                               [&](uint64_t n) { return n == least; });
                    const std::vector<uint64_t> none;
                    request.on_pass(PassInfo{r0.film, least, uniform ? none : at,
                                             [] { return std::string(); }});
                }
            };
            film = render_and_serve(
                scene, req, [&] { return r0.next(); },
                [&](const WorkItem& w, const unsigned char* d, size_t n) {
                    return r0.add(w, d, n);
                },
                total, 1, tick, &mine);
            tick();  // the last progress and checkpoint, before the film moves out
            // Rank 0's own tiles went into r0.film as they finished; its splats did not.
            Film own = std::move(film);
            film = std::move(r0.film);
            if (own.has_splats()) {
                std::vector<unsigned char> splats = own.pack_splats();
                film.add_packed_splats(splats.data(), splats.size());
            }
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
            const uint64_t reached = r0.schedule.least();
            mine.samples_per_pixel = reached - first;
            mine.next_sample = reached;
            mine.interrupted = request.stop && request.stop->load() && reached < end;
        } else {
            work_for_rank0(scene, req, nullptr, &mine);
        }
    } catch (const std::exception& e) {
        fail_job(e);
    }
    sum_stats(scene, mine, elapsed(), stats);
    return film;
}

bool renders_frames_together(const std::string& integrator) {
    // Their paths use no camera but the one each starts from (bdpt's connect to it,
    // sppm's photons reach every pixel).
    return integrator == "whitted" || integrator == "distributed" ||
           integrator == "path" || integrator == "volpath";
}

void render_frames(const Scene& scene, const std::vector<Camera>& cameras,
                   const RenderRequest& request, const FrameFn& on_frame,
                   RenderStats* stats) {
    const RenderOptions& o = scene.options;
    const int total = tile_count(o.width, o.height), frames = int(cameras.size());
    auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    };
    RenderRequest req;
    req.aovs = request.aovs;
    RenderStats mine;
    try {
        if (!renders_frames_together(o.integrator))
            throw InputError("snell: error: the '" + o.integrator +
                             "' integrator renders an animation frame by frame");
        if (g_rank != 0) {
            work_for_rank0(scene, req, &cameras, &mine);
        } else {
            const uint64_t end =
                request.end_sample ? request.end_sample : uint64_t(o.samples);
            std::mutex mu;
            FrameSchedule schedule(frames, total, end);
            std::map<int, Film> films;                // frames in flight
            std::vector<std::pair<int, Film>> ready;  // complete, not yet handed over
            auto next = [&] {
                std::lock_guard lock(mu);
                WorkItem w = schedule.next();
                if (w.tile >= 0) w.camera = &cameras[size_t(w.frame)];
                return w;
            };
            auto add = [&](const WorkItem& w, const unsigned char* d, size_t n) {
                std::lock_guard lock(mu);
                auto it = films.try_emplace(w.frame, o.width, o.height, req.aovs).first;
                TileRect r = tile_rect(w.tile, o.width, o.height);
                if (!it->second.add_packed(r.x0, r.y0, r.x1, r.y1, d, n)) return false;
                if (schedule.done(w)) {
                    ready.emplace_back(w.frame, std::move(it->second));
                    films.erase(it);
                }
                return true;
            };
            const int threads =
                o.threads > 0 ? o.threads : tbb::this_task_arena::max_concurrency();
            // Complete frames go to on_frame from this (the main) thread; a frame that
            // cannot be written ends the job once the render threads are joined.
            int handed = 0;
            std::exception_ptr write_error;
            auto flush = [&] {
                std::vector<std::pair<int, Film>> now;
                {
                    std::lock_guard lock(mu);
                    now.swap(ready);
                }
                for (auto& [f, film] : now) {
                    if (write_error) break;
                    RenderStats st;
                    st.threads = threads;
                    st.samples_per_pixel = st.next_sample = end;
                    st.render_seconds = elapsed();
                    st.build_seconds = scene.build_seconds();
                    try {
                        on_frame(f, film, st);
                    } catch (...) {
                        write_error = std::current_exception();
                        break;
                    }
                    ++handed;
                }
                if (request.progress) {
                    Progress p;
                    p.elapsed = elapsed();
                    p.fraction = double(handed) / std::max(1, frames);
                    p.samples_per_pixel = end;
                    p.samples_per_second = p.elapsed > 0 ? double(handed) * o.width *
                                                               o.height * end / p.elapsed
                                                         : 0;
                    request.progress(p);
                }
            };
            render_and_serve(scene, req, next, add, total, frames, flush, &mine);
            flush();
            if (write_error) std::rethrow_exception(write_error);
            if (handed != frames)
                throw InputError("snell: error: " + std::to_string(frames - handed) +
                                 " frames did not complete");
            mine.samples_per_pixel = mine.next_sample = end;
        }
    } catch (const std::exception& e) {
        fail_job(e);
    }
    sum_stats(scene, mine, elapsed(), stats);
}

}  // namespace snell::distributed
