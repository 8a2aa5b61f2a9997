// snell-bench: ray casting against one triangle mesh, snell's accelerators beside Embree.
//
//   snell-bench MESH [--accel bvh,none] [--size 1024] [--threads 1,2] [--seed 1]
//               [--camera px,py,pz,lx,ly,lz,fov] [--none-rays 2000] [--no-embree]
//               [--write-rays FILE]
//   snell-bench MESH --rays IN --out OUT [--accel bvh]
//
// Shoots primary rays (size x size through the camera; by default one framing the mesh)
// and incoherent rays (one per primary hit, cosine-distributed about the surface normal,
// fixed seed), closest-hit and any-hit, on each thread count; prints JSON with build
// time, memory, Mrays/s and hit counts for each accelerator and for Embree's high-quality
// and medium builds (rtcIntersect1 / rtcOccluded1 on the same rays and threads), and the
// ratio snell / Embree of every figure. With --rays, traces a RAYS.md file and writes the
// answers.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "rayfile.h"
#include "snell/camera/camera.h"
#include "snell/geometry/triangle_mesh.h"
#include "snell/io/mesh_io.h"
#include "snell/math/random.h"
#include "snell/scene/scene.h"

#ifdef SNELL_HAVE_EMBREE
#include <embree3/rtcore.h>
#endif

namespace {

using namespace snell;
using bench::RayRecord;

double now() {
    return std::chrono::duration<double>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, sep))
        if (!item.empty()) out.push_back(item);
    return out;
}

struct Options {
    std::string mesh, rays_in, rays_out, write_rays;
    std::vector<std::string> accels = {"bvh"};
    std::vector<int> threads = {1, 2};
    int size = 1024;
    uint64_t seed = 1;
    std::vector<double> camera;
    int none_rays = 2000;
    bool embree = true;
};

// One query kind over one ray set: answers written into the records.
using Tracer = std::function<void(RayRecord&, bool any)>;

// Traces every ray on `threads` threads; returns seconds.
double run(std::vector<RayRecord>& rays, size_t count, int threads, bool any,
           const Tracer& trace) {
    tbb::task_arena arena(threads);
    double t0 = now();
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, count, 1024),
                          [&](const tbb::blocked_range<size_t>& r) {
                              for (size_t i = r.begin(); i != r.end(); ++i)
                                  trace(rays[i], any);
                          });
    });
    return now() - t0;
}

Tracer snell_tracer(const Aggregate& accel) {
    return [&accel](RayRecord& r, bool any) {
        Ray ray(Point3(r.org[0], r.org[1], r.org[2]),
                Vector3(r.dir[0], r.dir[1], r.dir[2]));
        if (any) {
            r.occluded = accel.occluded(ray, r.tnear, r.tfar) ? 1 : 0;
            return;
        }
        ShapeHit h;
        if (accel.intersect(ray, r.tnear, r.tfar, &h)) {
            r.t = static_cast<float>(h.t);
            r.u = static_cast<float>(h.u);
            r.v = static_cast<float>(h.v);
            r.prim = h.prim;
        } else {
            r.t = INFINITY;
            r.u = r.v = 0;
            r.prim = 0xFFFFFFFFu;
        }
    };
}

#ifdef SNELL_HAVE_EMBREE
std::atomic<int64_t> g_embree_bytes{0};
bool embree_monitor(void*, ssize_t bytes, bool) {
    g_embree_bytes += bytes;
    return true;
}

struct Embree {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    double build_ms = 0;
    int64_t bytes = 0;
    Embree(const TriangleMesh& mesh, RTCBuildQuality quality, int threads) {
        std::string config = "threads=" + std::to_string(threads);
        device = rtcNewDevice(config.c_str());
        rtcSetDeviceMemoryMonitorFunction(device, embree_monitor, nullptr);
        int64_t before = g_embree_bytes;
        scene = rtcNewScene(device);
        rtcSetSceneBuildQuality(scene, quality);
        RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetGeometryBuildQuality(geom, quality);
        const auto& p = mesh.positions();
        const auto& idx = mesh.indices();
        float* v = static_cast<float*>(
            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                    3 * sizeof(float), p.size()));
        for (size_t i = 0; i < p.size(); ++i)
            for (int a = 0; a < 3; ++a) v[i * 3 + a] = static_cast<float>(p[i][a]);
        unsigned* ib = static_cast<unsigned*>(
            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                    3 * sizeof(unsigned), idx.size()));
        for (size_t i = 0; i < idx.size(); ++i)
            for (int a = 0; a < 3; ++a) ib[i * 3 + a] = idx[i][a];
        rtcCommitGeometry(geom);
        rtcAttachGeometry(scene, geom);
        rtcReleaseGeometry(geom);
        int64_t geometry_bytes = g_embree_bytes - before;
        double t0 = now();
        rtcCommitScene(scene);
        build_ms = (now() - t0) * 1e3;
        // The acceleration structure only: what the commit allocated.
        bytes = g_embree_bytes - before - geometry_bytes;
    }
    ~Embree() {
        rtcReleaseScene(scene);
        rtcReleaseDevice(device);
    }
    Tracer tracer() const {
        return [this](RayRecord& r, bool any) {
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            if (any) {
                RTCRay ray{};
                ray.org_x = r.org[0], ray.org_y = r.org[1], ray.org_z = r.org[2];
                ray.dir_x = r.dir[0], ray.dir_y = r.dir[1], ray.dir_z = r.dir[2];
                ray.tnear = r.tnear, ray.tfar = r.tfar, ray.mask = 0xFFFFFFFF;
                rtcOccluded1(scene, &ctx, &ray);
                r.occluded = ray.tfar < 0 ? 1 : 0;
                return;
            }
            RTCRayHit rh{};
            rh.ray.org_x = r.org[0], rh.ray.org_y = r.org[1], rh.ray.org_z = r.org[2];
            rh.ray.dir_x = r.dir[0], rh.ray.dir_y = r.dir[1], rh.ray.dir_z = r.dir[2];
            rh.ray.tnear = r.tnear, rh.ray.tfar = r.tfar, rh.ray.mask = 0xFFFFFFFF;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(scene, &ctx, &rh);
            if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
                r.t = rh.ray.tfar, r.u = rh.hit.u, r.v = rh.hit.v, r.prim = rh.hit.primID;
            } else {
                r.t = INFINITY, r.u = r.v = 0, r.prim = 0xFFFFFFFFu;
            }
        };
    }
};
#endif

MeshData load_mesh(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    if (ext == ".ply") return read_ply(path, path);
    if (ext == ".obj") {
        std::vector<MtlMaterial> mats;
        MeshData m = read_obj(path, path, &mats);
        m.materials.clear();
        m.face_material.clear();
        return m;
    }
    throw std::runtime_error(path + ": expected a .ply or .obj mesh");
}

// Primary rays through a camera, then one incoherent ray per primary hit.
void make_rays(const Options& o, const TriangleMesh& mesh, const Aggregate& accel,
               bench::RayFile* f) {
    Bounds3 b;
    for (const Point3& p : mesh.positions()) b.extend(p);
    CameraDesc cd;
    if (o.camera.size() == 7) {
        cd.position = {o.camera[0], o.camera[1], o.camera[2]};
        cd.look_at = {o.camera[3], o.camera[4], o.camera[5]};
        cd.fov = o.camera[6];
    } else {
        // Framing: from the +z side, a little above, the whole box in view.
        Point3 c = b.centroid();
        double r = length(b.diagonal()) / 2;
        cd.position = c + Vector3(0.3, 0.4, 1) * (r * 1.6);
        cd.look_at = c;
        cd.fov = 45;
    }
    Camera cam(cd, o.size, o.size);
    f->width = f->height = o.size;
    f->num_triangles = mesh.primitive_count();
    f->rays.clear();
    for (int y = 0; y < o.size; ++y)
        for (int x = 0; x < o.size; ++x) {
            Ray r = cam.generate(x + 0.5, y + 0.5);
            RayRecord rec{};
            for (int a = 0; a < 3; ++a) {
                rec.org[a] = static_cast<float>(r.origin[a]);
                rec.dir[a] = static_cast<float>(r.direction[a]);
            }
            rec.tnear = 0;
            rec.tfar = INFINITY;
            rec.source = static_cast<uint32_t>(y * o.size + x);
            f->rays.push_back(rec);
        }
    f->n_primary = f->rays.size();
    Tracer tr = snell_tracer(accel);
    double eps = 1e-5 * length(b.diagonal());
    for (size_t i = 0; i < f->n_primary; ++i) {
        RayRecord p = f->rays[i];
        tr(p, false);
        if (p.prim == 0xFFFFFFFFu) continue;
        const auto& idx = mesh.indices()[p.prim];
        const auto& P = mesh.positions();
        Vector3 n = normalize(cross(P[idx[1]] - P[idx[0]], P[idx[2]] - P[idx[0]]));
        Vector3 d(p.dir[0], p.dir[1], p.dir[2]);
        if (dot(n, d) > 0) n = -n;
        Rng rng(o.seed, i);
        double u1 = rng.uniform(), u2 = rng.uniform();
        double rr = std::sqrt(u1), phi = 2 * kPi * u2;
        Vector3 t, bt;
        coordinate_system(n, &t, &bt);
        Vector3 w = normalize(t * (rr * std::cos(phi)) + bt * (rr * std::sin(phi)) +
                              n * std::sqrt(std::max(0.0, 1 - u1)));
        Point3 hp = Point3(p.org[0], p.org[1], p.org[2]) + d * p.t + n * eps;
        RayRecord s{};
        for (int a = 0; a < 3; ++a) {
            s.org[a] = static_cast<float>(hp[a]);
            s.dir[a] = static_cast<float>(w[a]);
        }
        s.tnear = 0;
        s.tfar = INFINITY;
        s.source = static_cast<uint32_t>(i);
        f->rays.push_back(s);
    }
    f->n_secondary = f->rays.size() - f->n_primary;
}

struct Figures {
    std::map<std::string, double> mrays;  // "primary_closest_t2" -> Mrays/s
    std::map<std::string, uint64_t> hits;
};

// Every query kind on every thread count; the answers of the last run stay in `rays`.
Figures measure(const Options& o, bench::RayFile& f, const Tracer& tr, size_t limit = 0) {
    Figures fig;
    struct Set {
        const char* name;
        size_t begin, count;
    };
    std::vector<Set> sets = {{"primary", 0, f.n_primary},
                             {"incoherent", f.n_primary, f.n_secondary}};
    for (const Set& s : sets) {
        size_t count = limit ? std::min(limit, s.count) : s.count;
        std::vector<RayRecord> rays(f.rays.begin() + s.begin,
                                    f.rays.begin() + s.begin + count);
        for (bool any : {false, true})
            for (int th : o.threads) {
                double best = INFINITY;
                int reps = limit ? 1 : 2;
                for (int k = 0; k < reps; ++k)
                    best = std::min(best, run(rays, count, th, any, tr));
                std::string key = std::string(s.name) + (any ? "_any" : "_closest") +
                                  "_t" + std::to_string(th);
                fig.mrays[key] = count / best / 1e6;
                uint64_t h = 0;
                for (const auto& r : rays)
                    h += any ? r.occluded : (r.prim != 0xFFFFFFFFu);
                fig.hits[std::string(s.name) + (any ? "_any" : "_closest")] = h;
            }
        if (!limit) std::copy(rays.begin(), rays.end(), f.rays.begin() + s.begin);
    }
    return fig;
}

void print_figures(const Figures& f, const Figures* peer, const char* indent) {
    std::printf("%s\"mrays_per_s\": {", indent);
    const char* sep = "";
    for (const auto& [k, v] : f.mrays) {
        std::printf("%s\"%s\": %.4g", sep, k.c_str(), v);
        sep = ", ";
    }
    std::printf("},\n%s\"hits\": {", indent);
    sep = "";
    for (const auto& [k, v] : f.hits) {
        std::printf("%s\"%s\": %llu", sep, k.c_str(), (unsigned long long)v);
        sep = ", ";
    }
    std::printf("}");
    if (peer) {
        std::printf(",\n%s\"ratio_to_embree_high\": {", indent);
        sep = "";
        for (const auto& [k, v] : f.mrays) {
            auto it = peer->mrays.find(k);
            if (it != peer->mrays.end())
                std::printf("%s\"%s\": %.3f", sep, k.c_str(), v / it->second);
            sep = ", ";
        }
        std::printf("}");
    }
}

int main_impl(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
            return argv[++i];
        };
        if (a == "--accel")
            o.accels = split(next(), ',');
        else if (a == "--threads") {
            o.threads.clear();
            for (const auto& t : split(next(), ',')) o.threads.push_back(std::stoi(t));
        } else if (a == "--size")
            o.size = std::stoi(next());
        else if (a == "--seed")
            o.seed = std::stoull(next());
        else if (a == "--none-rays")
            o.none_rays = std::stoi(next());
        else if (a == "--camera") {
            for (const auto& v : split(next(), ',')) o.camera.push_back(std::stod(v));
            if (o.camera.size() != 7)
                throw std::runtime_error("--camera takes px,py,pz,lx,ly,lz,fov");
        } else if (a == "--rays")
            o.rays_in = next();
        else if (a == "--out")
            o.rays_out = next();
        else if (a == "--write-rays")
            o.write_rays = next();
        else if (a == "--no-embree")
            o.embree = false;
        else if (a == "--help" || a == "-h") {
            std::puts(
                "usage: snell-bench MESH [--accel bvh,none] [--size N] [--threads 1,2] "
                "[--seed N] [--camera px,py,pz,lx,ly,lz,fov] [--none-rays N] "
                "[--no-embree] "
                "[--write-rays FILE] | MESH --rays IN --out OUT");
            return 0;
        } else if (!a.empty() && a[0] == '-')
            throw std::runtime_error("unknown option " + a);
        else
            o.mesh = a;
    }
    if (o.mesh.empty()) throw std::runtime_error("give a mesh file (.ply or .obj)");
    int max_threads = *std::max_element(o.threads.begin(), o.threads.end());
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, max_threads);

    double t0 = now();
    Scene scene;
    auto* mesh = static_cast<TriangleMesh*>(
        scene.add_shape(std::make_unique<TriangleMesh>(Transform(), load_mesh(o.mesh))));
    double load_s = now() - t0;
    std::vector<const Shape*> shapes = scene.shapes();

    if (!o.rays_in.empty()) {
        if (o.rays_out.empty()) throw std::runtime_error("--rays needs --out");
        bench::RayFile f = bench::read_ray_file(o.rays_in);
        auto accel = make_aggregate(o.accels[0], shapes);
        if (!accel) throw std::runtime_error("unknown accelerator " + o.accels[0]);
        Tracer tr = snell_tracer(*accel);
        run(f.rays, f.rays.size(), max_threads, false, tr);
        run(f.rays, f.rays.size(), max_threads, true, tr);
        f.num_triangles = mesh->primitive_count();
        bench::write_ray_file(o.rays_out, f);
        std::fprintf(stderr, "snell-bench: traced %zu rays into %s\n", f.rays.size(),
                     o.rays_out.c_str());
        return 0;
    }

    // The rays, made once with a BVH and shared by every tracer.
    bench::RayFile rays;
    {
        auto bvh = make_aggregate("bvh", shapes);
        make_rays(o, *mesh, *bvh, &rays);
    }
    std::printf("{\n  \"mesh\": \"%s\",\n  \"triangles\": %u,\n  \"load_s\": %.3f,\n",
                o.mesh.c_str(), mesh->primitive_count(), load_s);
    std::printf(
        "  \"rays\": {\"primary\": %llu, \"incoherent\": %llu, \"size\": %d, \"seed\": "
        "%llu},\n",
        (unsigned long long)rays.n_primary, (unsigned long long)rays.n_secondary, o.size,
        (unsigned long long)o.seed);
    std::unique_ptr<Figures> embree_high;
#ifdef SNELL_HAVE_EMBREE
    double embree_build_high = 0;
    int64_t embree_bytes_high = 0;
    if (o.embree) {
        std::printf("  \"embree\": {\n");
        const char* sep = "";
        for (auto [name, q] : {std::pair{"high", RTC_BUILD_QUALITY_HIGH},
                               std::pair{"medium", RTC_BUILD_QUALITY_MEDIUM}}) {
            Embree e(*mesh, q, max_threads);
            Figures f = measure(o, rays, e.tracer());
            std::printf(
                "%s    \"%s\": {\n      \"build_ms\": %.1f,\n      \"memory_bytes\": "
                "%lld,\n"
                "      \"bytes_per_triangle\": %.1f,\n",
                sep, name, e.build_ms, (long long)e.bytes,
                double(e.bytes) / mesh->primitive_count());
            print_figures(f, nullptr, "      ");
            std::printf("\n    }");
            sep = ",\n";
            if (std::string(name) == "high") {
                embree_high = std::make_unique<Figures>(f);
                embree_build_high = e.build_ms;
                embree_bytes_high = e.bytes;
            }
        }
        std::printf("\n  },\n");
    }
#endif
    std::printf("  \"snell\": {\n");
    const char* sep = "";
    for (const std::string& name : o.accels) {
        double b0 = now();
        auto accel = make_aggregate(name, shapes);
        double build_ms = (now() - b0) * 1e3;
        if (!accel) throw std::runtime_error("unknown accelerator " + name);
        size_t limit = name == "none" ? size_t(o.none_rays) : 0;
        bench::RayFile copy = rays;
        Figures f = measure(o, copy, snell_tracer(*accel), limit);
        std::printf(
            "%s    \"%s\": {\n      \"build_ms\": %.1f,\n      \"memory_bytes\": %zu,\n"
            "      \"bytes_per_triangle\": %.1f,\n",
            sep, name.c_str(), build_ms, accel->memory_bytes(),
            double(accel->memory_bytes()) / mesh->primitive_count());
        if (limit) std::printf("      \"rays_measured_per_set\": %zu,\n", limit);
#ifdef SNELL_HAVE_EMBREE
        if (embree_high)
            std::printf(
                "      \"build_ratio_to_embree_high\": %.3f,\n      "
                "\"memory_ratio_to_embree_high\": %.3f,\n",
                build_ms / embree_build_high,
                double(accel->memory_bytes()) / embree_bytes_high);
#endif
        print_figures(f, embree_high.get(), "      ");
        std::printf("\n    }");
        sep = ",\n";
        if (name == "bvh" && !o.write_rays.empty())
            bench::write_ray_file(o.write_rays, copy);
    }
    std::printf("\n  }\n}\n");
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return main_impl(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "snell-bench: error: %s\n", e.what());
        return 2;
    }
}
