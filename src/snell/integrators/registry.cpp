// The table of integrators (one line each): the loader, the command line and the
// renderer read names, defaults and constructors from here.
#include "snell/integrators/bdpt.h"
#include "snell/integrators/distributed.h"
#include "snell/integrators/integrator.h"
#include "snell/integrators/path.h"
#include "snell/integrators/sppm.h"
#include "snell/integrators/volpath.h"
#include "snell/integrators/whitted.h"

namespace snell {
namespace {

template <class T>
std::unique_ptr<Integrator> create(const Scene& scene) {
    return std::make_unique<T>(scene, make_scene_sampler(scene),
                               make_scene_filter(scene));
}

const IntegratorInfo kIntegrators[] = {
    {"whitted", "the chapter's recursive ray tracer (Whitted 1980)", false, "jittered",
     true, false, create<WhittedIntegrator>},
    {"distributed", "distributed ray tracing (Cook, Porter and Carpenter 1984)", true,
     "stratified", true, true, create<DistributedIntegrator>},
    {"path", "unidirectional path tracing with next-event estimation and MIS", true,
     "sobol", true, true, create<PathIntegrator>},
    {"volpath", "path tracing through participating media (homogeneous, spectral MIS)",
     true, "sobol", true, true, create<VolPathIntegrator>},
    {"bdpt", "bidirectional path tracing with MIS (caustics from small lights)", true,
     "sobol", true, true, create<BdptIntegrator>},
    {"sppm", "stochastic progressive photon mapping (caustics seen through glass)", true,
     "sobol", true, true, create<SppmIntegrator>},
};

}  // namespace

std::span<const IntegratorInfo> integrators() { return kIntegrators; }

std::string resolve_spectral(RenderOptions& o, const Scene& scene) {
    const IntegratorInfo* info = find_integrator(o.integrator);
    bool can = info && info->spectral;
    if (!scene.spectral_asked) o.spectral = scene.spectral_used && can;
    if (!o.spectral || can) return "";
    std::string list;
    for (const IntegratorInfo& i : kIntegrators)
        if (i.spectral) list += (list.empty() ? "" : ", ") + std::string(i.name);
    return "render.spectral: the '" + o.integrator +
           "' integrator renders in RGB; spectral transport is in: " + list;
}

bool integrator_uses_light_transport(const std::string& name) {
    const IntegratorInfo* i = find_integrator(name);
    return i && i->physically_based;
}

}  // namespace snell
